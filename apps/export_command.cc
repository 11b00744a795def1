#include <filesystem>
#include <iostream>

#include "commands.h"
#include "dppo/export/exported_policy.h"

namespace dppo::cli {

namespace {

struct ExportArgs {
  CheckpointOptions source;
  std::string format;
  std::string out;
  bool with_critic = false;
};

int run_export(const ExportArgs& args) {
  if (args.with_critic && args.format == "runtime") {
    throw std::runtime_error("--with-critic: the runtime format holds the actor only");
  }
  const std::filesystem::path path = args.source.path();
  std::error_code error;
  if (std::filesystem::equivalent(path, args.out, error)) {
    throw std::runtime_error("--out " + args.out + " is the checkpoint being exported (" +
                             path.string() + "): choose another file");
  }
  const ExportedPolicy policy = extract_policy(load_policy(path), args.with_critic);
  if (args.format == "torchscript") {
    write_torchscript(policy, args.out);
  } else if (args.format == "onnx") {
    write_onnx(policy, args.out);
  } else {
    write_runtime_file(policy, args.out);
  }
  std::cout << "wrote " << args.out << " (" << args.format << "): inputs obs [batch, "
            << policy.num_obs - 1 << "] and beta [batch, 1], output action [batch, "
            << policy.num_actions << "]" << (args.with_critic ? " and quantiles" : "") << "; "
            << policy.sign_convention << "\n";
  return 0;
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "export",
      "Export the deployable policy (observation normaliser + actor mean, beta as an input): "
      "TorchScript, ONNX, or the dependency-free runtime format (src/dppo/runtime).");
  auto args = std::make_shared<ExportArgs>();
  args->source.add_to(*command);
  command->add_option("--format", args->format, "torchscript | onnx | runtime")
      ->required()
      ->check(CLI::IsMember({"torchscript", "onnx", "runtime"}));
  command->add_option("--out", args->out, "output file")->required();
  command->add_flag("--with-critic", args->with_critic,
                    "also export the critic's quantiles (TorchScript method `quantiles`, ONNX "
                    "output `quantiles`)");
  command->callback([args] { run_command([&] { return run_export(*args); }); });
}

}  // namespace dppo::cli
