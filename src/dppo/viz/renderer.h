// Draws a play session with MuJoCo's renderer into the current OpenGL context: the scene, every
// robot tinted by its beta (magenta averse, red seeking, as in the paper's figures) with its beta
// above it, and the overlay: policy, command, betas, and the critic's value distribution as a
// CDF with the neutral mean and the risk-distorted value marked (the paper's Figure 1, bottom).
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "dppo/play/play_session.h"
#include "dppo/play/teleop.h"

namespace dppo::viz {

class Renderer {
 public:
  // An OpenGL context must be current; width x height is the largest offscreen image.
  Renderer(const mjModel* model, int width, int height);
  ~Renderer();

  // Draws into the offscreen buffer (offscreen = true) or the window's.
  void draw(PlaySession& session, const TeleopState& state, int width, int height, bool offscreen);
  // The last offscreen image, RGB, top row first.
  void read_rgb(int width, int height, std::vector<uint8_t>& rgb);
  mjvCamera& camera();
  // Turns, tilts or zooms the free camera by a mouse motion (fractions of the window).
  void move_camera(int action, double dx, double dy);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dppo::viz
