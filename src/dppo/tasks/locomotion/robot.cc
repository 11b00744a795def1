#include "dppo/tasks/locomotion/robot.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "dppo/tasks/locomotion/terrain_collider.h"

namespace dppo {

extern const char* const kAnymalCXml;  // generated from anymal_c.xml by CMake

const std::array<double, kNumJoints>& default_joint_angles() {
  static const std::array<double, kNumJoints> angles = {0.0, 0.4,  -0.8, 0.0, 0.4,  -0.8,
                                                        0.0, -0.4, 0.8,  0.0, -0.4, 0.8};
  return angles;
}

const std::string& robot_xml() {
  static const std::string xml = kAnymalCXml;
  return xml;
}

namespace {

void replace_once(std::string& text, const std::string& marker, const std::string& with) {
  const auto at = text.find(marker);
  if (at == std::string::npos) throw std::logic_error("robot model: marker missing: " + marker);
  text.replace(at, marker.size(), with);
}

// m between the height field's lowest and highest points (MuJoCo's elevation; at least 1 mm)
float elevation_of(const HeightField& f) {
  return std::max(1e-3f, f.max_height() - f.min_height());
}

// The floor line of the model file becomes a height field spanning the terrain.
// hfield_file: the height field's data from that file (export_scene_xml), not set after loading
std::string scene_xml(const Terrain* terrain, const ControlConfig& control,
                      const std::string& hfield_file = "") {
  std::string xml = robot_xml();
  std::ostringstream timestep;
  timestep << "timestep=\"" << control.sim_dt << "\"";
  replace_once(xml, "timestep=\"0.005\"", timestep.str());
  if (!terrain) return xml;
  const HeightField& f = terrain->field;
  const double half_x = 0.5 * (f.nx - 1) * f.resolution, half_y = 0.5 * (f.ny - 1) * f.resolution;
  const double elevation = elevation_of(f);
  std::ostringstream asset, geom;
  asset << "<hfield name=\"terrain\" ";
  if (hfield_file.empty()) {
    asset << "nrow=\"" << f.ny << "\" ncol=\"" << f.nx << "\"";
  } else {
    asset << "file=\"" << hfield_file << "\"";
  }
  asset << " size=\"" << half_x << " " << half_y << " " << elevation
        << " 1\"/>\n    <!-- terrain assets -->";
  geom << "<geom name=\"floor\" type=\"hfield\" hfield=\"terrain\" pos=\"" << f.x0 + half_x << " "
       << f.y0 + half_y << " " << f.min_height()
       << "\" contype=\"1\" conaffinity=\"0\" friction=\"1 0.005 0.0001\" material=\"grid\" "
          "rgba=\"1 1 1 1\"/>";
  replace_once(xml, "<!-- terrain assets -->", asset.str());
  const auto floor = xml.find("<geom name=\"floor\"");
  xml.replace(floor, xml.find("/>", floor) + 2 - floor, geom.str());
  return xml;
}

}  // namespace

std::string export_scene_xml(const Terrain* terrain, const ControlConfig& control,
                             const std::array<double, 4>& base, const std::string& hfield_file) {
  std::string xml = scene_xml(terrain, control, hfield_file);
  const double x = base[0], y = base[1], z = base[2] + 0.6;
  const double qw = std::cos(0.5 * base[3]), qz = std::sin(0.5 * base[3]);  // yaw about +z
  std::ostringstream body, key;
  body.precision(9), key.precision(9);
  body << "<body name=\"base\" pos=\"" << x << " " << y << " " << z << "\" quat=\"" << qw << " 0 0 "
       << qz << "\">";
  replace_once(xml, "<body name=\"base\" pos=\"0 0 0.6\">", body.str());
  key << "  <keyframe>\n    <key name=\"start\" qpos=\"" << x << " " << y << " " << z << " " << qw
      << " 0 0 " << qz;
  for (double angle : default_joint_angles()) key << " " << angle;
  key << "\"/>\n  </keyframe>\n</mujoco>";
  replace_once(xml, "</mujoco>", key.str());
  return xml;
}

std::string hfield_file_bytes(const HeightField& f) {
  std::string bytes(8 + 4 * f.heights.size(), '\0');
  const int32_t rows = f.ny, cols = f.nx;
  std::memcpy(bytes.data(), &rows, 4);
  std::memcpy(bytes.data() + 4, &cols, 4);
  const float low = f.min_height(), span = elevation_of(f);
  for (size_t k = 0; k < f.heights.size(); ++k) {
    const float h = (f.heights[k] - low) / span;
    std::memcpy(bytes.data() + 8 + 4 * k, &h, 4);
  }
  return bytes;
}

MjModelPtr build_scene(const Terrain* terrain, const ControlConfig& control) {
  MjModelPtr model = load_model_from_string(scene_xml(terrain, control), "anymal_c");
  if (terrain) {
    // MuJoCo's height field holds heights in [0, 1] times the elevation, above the geom's z
    const HeightField& f = terrain->field;
    const float low = f.min_height();
    const float span = static_cast<float>(model->hfield_size[2]);
    for (size_t k = 0; k < f.heights.size(); ++k) {
      model->hfield_data[k] = (f.heights[k] - low) / span;
    }
  }
  return model;
}

namespace {
int id_of(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("robot model: no element named '" + name + "'");
  return id;
}
}  // namespace

RobotIndex index_robot(const mjModel* m) {
  RobotIndex index;
  index.base_body = id_of(m, mjOBJ_BODY, "base");
  index.terrain_geom = id_of(m, mjOBJ_GEOM, "floor");
  index.kind.assign(m->ngeom, GeomKind::kOther);
  index.foot_of.assign(m->ngeom, -1);
  const char* legs[kNumFeet] = {"LF", "RF", "LH", "RH"};
  for (int leg = 0; leg < kNumFeet; ++leg) {
    const std::string name = legs[leg];
    const int foot = id_of(m, mjOBJ_GEOM, name + "_FOOT");
    index.kind[foot] = GeomKind::kFoot;
    index.foot_of[foot] = static_cast<int8_t>(leg);
    for (const char* part : {"_THIGH", "_SHANK"}) {
      const int g = id_of(m, mjOBJ_GEOM, name + part);
      index.kind[g] = GeomKind::kPenalized;
      index.penalized.push_back(g);
    }
  }
  for (const char* part : {"base", "base_front", "base_rear"}) {
    index.kind[id_of(m, mjOBJ_GEOM, part)] = GeomKind::kBase;
  }
  index.kind[index.terrain_geom] = GeomKind::kTerrain;
  return index;
}

void apply_physics(mjModel* m, const RobotIndex& index, const PhysicsConfig& physics) {
  m->opt.cone = physics.cone == "pyramidal" ? mjCONE_PYRAMIDAL : mjCONE_ELLIPTIC;
  m->opt.solver = physics.solver == "pgs"  ? mjSOL_PGS
                  : physics.solver == "cg" ? mjSOL_CG
                                           : mjSOL_NEWTON;
  m->opt.iterations = physics.iterations;
  m->opt.tolerance = physics.tolerance;
  m->opt.impratio = physics.impratio;
  // constraint rows: a pyramidal cone has 2 (condim - 1) per contact where the elliptic has
  // condim, so the same contacts need more room (MuJoCo sizes mjData from nconmax and njmax)
  m->nconmax = physics.max_contacts;
  const int rows_per_contact = m->opt.cone == mjCONE_PYRAMIDAL ? 4 : 3;
  m->njmax = std::max(m->njmax, rows_per_contact * m->nconmax + 24);
  route_mujoco_warnings();
  use_terrain_collider(m, index.terrain_geom, physics.collider == "dppo");
  if (physics.friction == "feet") {
    // a pair's condim is the larger of its geoms': condim 1 everywhere but the feet
    for (int g = 0; g < m->ngeom; ++g) {
      m->geom_condim[g] = index.kind[g] == GeomKind::kFoot ? 3 : 1;
    }
  }
}

}  // namespace dppo
