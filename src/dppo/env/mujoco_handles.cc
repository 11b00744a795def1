#include "dppo/env/mujoco_handles.h"

#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

namespace dppo {

MjModelPtr load_model_from_string(const std::string& xml, const std::string& name) {
  route_mujoco_errors();
  auto vfs = std::make_unique<mjVFS>();  // large: keep it off the stack
  mj_defaultVFS(vfs.get());
  const std::string file = name + ".xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error(name + ": cannot create the in-memory model file");
  }
  const int index = mj_findFileVFS(vfs.get(), file.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* model = mj_loadXML(file.c_str(), vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!model) throw std::runtime_error(name + ": MuJoCo cannot load the model: " + error);
  return MjModelPtr(model);
}

namespace {

void on_mujoco_warning(const char* text) {
  static std::mutex mutex;
  static std::set<std::string> seen;
  // MuJoCo's text ends with the simulation time; the kind is what comes before it
  std::string message(text);
  const std::string kind = message.substr(0, message.find(" Time = "));
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!seen.insert(kind).second) return;
  }
  std::string hint;
  if (kind.find("nconmax") != std::string::npos) {
    hint =
        " (dppo: locomotion.physics.max_contacts sets the contacts per robot; the steps that "
        "dropped contacts are counted in the episode metric contact_overflow)";
  } else if (kind.find("njmax") != std::string::npos) {
    hint = " (dppo: the constraint rows grow with locomotion.physics.max_contacts)";
  }
  std::fprintf(stderr, "warning: MuJoCo: %s%s (shown once)\n", message.c_str(), hint.c_str());
}

}  // namespace

void route_mujoco_warnings() { mju_user_warning = on_mujoco_warning; }

namespace {
// MuJoCo calls its error handler where it cannot go on and expects it not to return; the
// exception unwinds through MuJoCo's frames (built with unwind tables) to dppo's caller
[[noreturn]] void on_mujoco_error(const char* text) {
  throw MujocoError(std::string("MuJoCo: ") + text);
}
}  // namespace

void route_mujoco_errors() { mju_user_error = on_mujoco_error; }

}  // namespace dppo
