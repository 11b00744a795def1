// RAII owners of MuJoCo's model and data.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace dppo {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Compiles an MJCF document held in memory; throws std::runtime_error with MuJoCo's message,
// prefixed by `name`.
MjModelPtr load_model_from_string(const std::string& xml, const std::string& name);

// MuJoCo's warnings to stderr, each distinct one once per process and with what to do about it
// (the contact buffer: locomotion.physics.max_contacts), instead of MuJoCo's default of printing
// every one and appending it to MUJOCO_LOG.TXT in the working directory.
void route_mujoco_warnings();

// MuJoCo's fatal errors (a failed allocation in mj_makeData, say) as a MujocoError with MuJoCo's
// text, instead of MuJoCo's default handler, which prints "Press Enter to exit ...", blocks on
// standard input and then exits the process. Installed by load_model_from_string, so before
// any model or data of dppo's exists.
struct MujocoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
void route_mujoco_errors();

}  // namespace dppo
