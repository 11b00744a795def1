#include "dppo/env/mujoco_handles.h"

#include <cstring>
#include <stdexcept>
#include <string>

namespace dppo {

MjModelPtr load_model_from_string(const std::string& xml, const std::string& name) {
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

}  // namespace dppo
