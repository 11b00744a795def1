// `dppo export-scene`: a play scene or the training terrain, with the robot, as MuJoCo XML.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "dppo/config/config_file.h"
#include "dppo/tasks/locomotion/robot.h"
#include "dppo/tasks/locomotion/scenes.h"
#include "dppo/util/files.h"

namespace dppo::cli {

namespace {

struct SceneArgs {
  std::string scene = "course";
  std::string config_file;
  std::vector<std::string> overrides;
  uint64_t seed = 1;
  std::string out;
};

int run_export_scene(const SceneArgs& args) {
  const std::filesystem::path out = args.out;
  if (out.extension() != ".xml") {
    throw std::invalid_argument("--out " + args.out + ": expected a .xml file");
  }
  TrainConfig config;
  if (!args.config_file.empty()) apply_config_file(config, args.config_file);
  for (const auto& o : args.overrides) apply_override(config, o);
  PlayScene scene;
  if (args.scene == "training") {  // the robot on the first tile of the easiest level
    scene.name = "training";
    scene.terrain = generate_terrain(config.locomotion.terrain, args.seed);
    const auto& origin = scene.terrain->origin(0, 0);
    scene.start = {origin[0], origin[1], 0.0};
  } else {
    scene = make_play_scene(args.scene, config.locomotion.terrain, args.seed);
  }
  const Terrain* terrain = scene.terrain ? &*scene.terrain : nullptr;
  const double ground = terrain ? terrain->field.height_at(scene.start.x, scene.start.y) : 0.0;
  const std::string hfield = out.stem().string() + ".hfield.bin";
  const std::filesystem::path hfield_path = out.parent_path() / hfield;
  if (terrain) write_file_atomically(hfield_path, hfield_file_bytes(terrain->field));
  write_file_atomically(
      out, export_scene_xml(terrain, config.locomotion,
                            {scene.start.x, scene.start.y, ground, scene.start.yaw}, hfield));
  std::cout << "wrote " << out.string() << (terrain ? " and " + hfield_path.string() : "")
            << ": scene " << scene.name << ", the robot at its start (keyframe \"start\"); open "
            << "it with MuJoCo's simulate\n";
  return 0;
}

}  // namespace

void add_export_scene_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "export-scene",
      "Write a play scene (or the training terrain) with the robot as a MuJoCo XML file and its "
      "height field, for MuJoCo's own tools (simulate).");
  auto args = std::make_shared<SceneArgs>();
  command
      ->add_option("--scene", args->scene,
                   "scene: " + scene_help() + " | training (the training terrain of the config)")
      ->capture_default_str();
  command->add_option("--config", args->config_file,
                      "TOML config whose locomotion terrain and control settings are used");
  command->add_option("--set", args->overrides, "override one key of the config")->take_all();
  command->add_option("--seed", args->seed, "seed of random terrain")
      ->check(seed_value())
      ->capture_default_str();
  command->add_option("--out", args->out, "the XML file (its height field beside it)")->required();
  command->callback([args] { run_command([&] { return run_export_scene(*args); }); });
}

}  // namespace dppo::cli
