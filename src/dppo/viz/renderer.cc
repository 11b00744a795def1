#include "dppo/viz/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "dppo/env/mujoco_handles.h"

namespace dppo::viz {

struct Renderer::Impl {
  MjModelPtr model;  // a copy whose offscreen size fits the image
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  std::unique_ptr<mjvFigure> figure = std::make_unique<mjvFigure>();
};

namespace {

constexpr float kAverse[3] = {0.85f, 0.2f, 0.85f};   // magenta
constexpr float kSeeking[3] = {0.95f, 0.15f, 0.1f};  // red

void tint(mjvScene& scene, int from, double aversion) {
  const float* colour = aversion > 0 ? kAverse : kSeeking;
  const float mix = static_cast<float>(0.7 * std::abs(aversion));
  for (int g = from; g < scene.ngeom; ++g) {
    for (int k = 0; k < 3; ++k) {
      scene.geoms[g].rgba[k] = (1 - mix) * scene.geoms[g].rgba[k] + mix * colour[k];
    }
  }
}

// `row` stacks the labels of robots that stand at one spot (a route's robots start together).
void add_label(mjvScene& scene, const mjtNum* position, int row, const std::string& text) {
  if (scene.ngeom >= scene.maxgeom) return;
  mjvGeom& g = scene.geoms[scene.ngeom++];
  const mjtNum size[3] = {0.1, 0.1, 0.1};
  const mjtNum pos[3] = {position[0], position[1], position[2] + 0.6 + 0.15 * row};
  mjv_initGeom(&g, mjGEOM_LABEL, size, pos, nullptr, nullptr);
  std::snprintf(g.label, sizeof g.label, "%s", text.c_str());
}

// The robots' first geoms are not the floor's: robot 0 comes with the static scene.
int first_robot_geom(const mjModel* m, const mjvScene& scene) {
  for (int g = 0; g < scene.ngeom; ++g) {
    const auto& geom = scene.geoms[g];
    if (geom.objtype == mjOBJ_GEOM && m->geom_bodyid[geom.objid] != 0) return g;
  }
  return scene.ngeom;
}

std::string beta_text(double beta) {
  char text[32];
  std::snprintf(text, sizeof text, "beta %+.2f", beta);
  return text;
}

void fill_figure(mjvFigure& f, const ValueDistribution& d, const std::string& title) {
  mjv_defaultFigure(&f);
  f.flg_legend = 1;
  f.flg_extend = 0;
  f.figurergba[3] = 0.7f;
  std::snprintf(f.title, sizeof f.title, "%s", title.c_str());
  std::snprintf(f.xlabel, sizeof f.xlabel, "value (return to go)");
  std::snprintf(f.yformat, sizeof f.yformat, "%%.1f");
  const int n = std::min<int>(static_cast<int>(d.quantiles.size()), mjMAXLINEPNT / 2);
  for (int k = 0; k < n; ++k) {  // a step CDF through the quantile midpoints
    const double q = d.quantiles[k * d.quantiles.size() / n];
    f.linedata[0][4 * k + 0] = static_cast<float>(q);
    f.linedata[0][4 * k + 1] = static_cast<float>(k) / n;
    f.linedata[0][4 * k + 2] = static_cast<float>(q);
    f.linedata[0][4 * k + 3] = static_cast<float>(k + 1) / n;
  }
  f.linepnt[0] = 2 * n;
  const double marks[2] = {d.mean, d.risk_value};
  const float colours[3][3] = {{0.3f, 0.8f, 1.0f}, {1.0f, 1.0f, 1.0f}, {1.0f, 0.6f, 0.1f}};
  const char* names[3] = {"CDF of the quantiles", "mean (neutral)", "risk value at beta"};
  for (int line = 0; line < 3; ++line) {
    std::memcpy(f.linergb[line], colours[line], sizeof colours[line]);
    char name[100];
    if (line == 0) {
      std::snprintf(name, sizeof name, "%s", names[0]);
    } else {
      std::snprintf(name, sizeof name, "%s %.2f", names[line], marks[line - 1]);
      f.linedata[line][0] = f.linedata[line][2] = static_cast<float>(marks[line - 1]);
      f.linedata[line][1] = 0, f.linedata[line][3] = 1;
      f.linepnt[line] = 2;
    }
    std::snprintf(f.linename[line], sizeof f.linename[line], "%s", name);
  }
  const double low = std::min(d.quantiles.front(), d.risk_value);
  const double high = std::max(d.quantiles.back(), d.risk_value);
  const double pad = std::max(0.05 * (high - low), 0.05);
  f.range[0][0] = static_cast<float>(low - pad), f.range[0][1] = static_cast<float>(high + pad);
  f.range[1][0] = 0, f.range[1][1] = 1;
}

std::string status_text(const PlaySession& session, const TeleopState& state) {
  const auto& info = session.info();
  char line[256];
  std::string text = info.algorithm + " (" + info.task + ", iteration " +
                     std::to_string(info.iteration) + "), scene " + session.scene().name + "\n" +
                     sign_convention(info.metric) + "\n";
  std::snprintf(line, sizeof line, "command vx %+.2f m/s  vy %+.2f m/s  yaw %+.2f rad/s\n",
                state.vx, state.vy, state.yaw_rate);
  text += line;
  for (int r = 0; r < session.robots(); ++r) {
    const bool selected = state.selected == r || state.selected < 0;
    const std::string note = r < static_cast<int>(state.notes.size()) ? state.notes[r] : "";
    std::snprintf(line, sizeof line, "%s robot %d  %s  falls %d%s%s%s\n", selected ? ">" : " ",
                  r + 1, beta_text(state.betas[r]).c_str(), session.falls(r),
                  session.fallen(r) ? "  (fallen)" : "", note.empty() ? "" : "  ", note.c_str());
    text += line;
  }
  std::snprintf(line, sizeof line, "t %.1f s%s", session.time(), state.paused ? "  PAUSED" : "");
  return text + line;
}

}  // namespace

Renderer::Renderer(const mjModel* model, int width, int height) : impl_(std::make_unique<Impl>()) {
  auto& s = *impl_;
  s.model.reset(mj_copyModel(nullptr, model));
  s.model->vis.global.offwidth = std::max(width, 1);
  s.model->vis.global.offheight = std::max(height, 1);
  s.model->vis.quality.shadowsize = 2048;
  mjv_defaultCamera(&s.camera);
  mjv_defaultOption(&s.option);
  mjv_defaultScene(&s.scene);
  mjr_defaultContext(&s.context);
  mjv_makeScene(s.model.get(), &s.scene, 4000);
  mjr_makeContext(s.model.get(), &s.context, height < 600 ? mjFONTSCALE_100 : mjFONTSCALE_150);
  s.camera.type = mjCAMERA_FREE;
  s.camera.distance = 4.0, s.camera.azimuth = 135, s.camera.elevation = -20;
}

Renderer::~Renderer() {
  mjr_freeContext(&impl_->context);
  mjv_freeScene(&impl_->scene);
}

mjvCamera& Renderer::camera() { return impl_->camera; }

void Renderer::move_camera(int action, double dx, double dy) {
  mjv_moveCamera(impl_->model.get(), action, dx, dy, &impl_->scene, &impl_->camera);
}

void Renderer::draw(PlaySession& session, const TeleopState& state, int width, int height,
                    bool offscreen) {
  auto& s = *impl_;
  const mjModel* m = s.model.get();
  const int focus = std::max(state.selected, 0);
  if (state.follow) {  // the selected robot, or the middle of all of them
    const int from = state.selected < 0 ? 0 : focus;
    const int to = state.selected < 0 ? session.robots() : focus + 1;
    for (int k = 0; k < 3; ++k) {
      s.camera.lookat[k] = 0;
      for (int r = from; r < to; ++r) s.camera.lookat[k] += session.data(r)->qpos[k] / (to - from);
    }
  }
  mjv_updateScene(m, session.data(0), &s.option, nullptr, &s.camera, mjCAT_ALL, &s.scene);
  const auto& metric = session.info().metric;
  tint(s.scene, first_robot_geom(m, s.scene), risk_aversion(metric, state.betas[0]));
  for (int r = 1; r < session.robots(); ++r) {
    const int from = s.scene.ngeom;
    mjv_addGeoms(m, session.data(r), &s.option, nullptr, mjCAT_DYNAMIC, &s.scene);
    tint(s.scene, from, risk_aversion(metric, state.betas[r]));
  }
  for (int r = 0; r < session.robots(); ++r) {
    add_label(s.scene, session.data(r)->qpos, r,
              std::to_string(r + 1) + ": " + beta_text(state.betas[r]));
  }
  mjr_setBuffer(offscreen ? mjFB_OFFSCREEN : mjFB_WINDOW, &s.context);
  const mjrRect view{0, 0, width, height};
  mjr_render(view, &s.scene, &s.context);
  if (!state.overlay) return;
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, view, status_text(session, state).c_str(), nullptr,
              &s.context);
  const auto dist = session.value_distribution(focus, state.betas[focus]);
  const std::string title = "value distribution, robot " + std::to_string(focus + 1) + ", " +
                            beta_text(state.betas[focus]);
  fill_figure(*s.figure, dist, title);
  const int fw = width * 2 / 5, fh = height * 2 / 5;
  mjr_figure({width - fw, 0, fw, fh}, s.figure.get(), &s.context);
}

void Renderer::read_rgb(int width, int height, std::vector<uint8_t>& rgb) {
  rgb.resize(static_cast<size_t>(width) * height * 3);
  mjr_readPixels(rgb.data(), nullptr, {0, 0, width, height}, &impl_->context);
  const size_t row = static_cast<size_t>(width) * 3;  // OpenGL's first row is the bottom one
  std::vector<uint8_t> swap(row);
  for (int y = 0; y < height / 2; ++y) {
    uint8_t* a = rgb.data() + y * row;
    uint8_t* b = rgb.data() + (height - 1 - y) * row;
    std::memcpy(swap.data(), a, row), std::memcpy(a, b, row), std::memcpy(b, swap.data(), row);
  }
}

}  // namespace dppo::viz
