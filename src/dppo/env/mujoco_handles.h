// RAII owners of MuJoCo's model and data.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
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

}  // namespace dppo
