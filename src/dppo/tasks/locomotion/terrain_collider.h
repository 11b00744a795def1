// dppo's own collision of the robot against the terrain's height field, installed in MuJoCo's
// table of pair-wise collision functions (mjCOLLISIONFUNC) and chosen per model.
//
// MuJoCo collides a geom with a height field by running MPR (libccd) against the prism under
// every triangle near it: a general convex test, and most of mj_step's collision time here.
// With `collider = dppo` (locomotion.physics.collider) a foot sphere is instead tested against
// the triangles themselves: the exact closest point of each triangle within reach, one contact
// per touched triangle as MuJoCo's prisms give. Every other pair keeps MuJoCo's function; a
// thigh, shank or base geom whose bounding sphere is above every height under it returns no
// contact before MuJoCo's test is called, which is what that test would return. Models that
// did not ask (`collider = mujoco`, the default) get MuJoCo's functions only.
#pragma once

#include <mujoco/mujoco.h>

namespace dppo {

// The terrain geom of `model` collides the spheres touching it with dppo's test (`dppo`) or
// MuJoCo's (`mujoco`). Installs the table entries once per process; models that did not ask
// keep MuJoCo's functions. The model needs a geom user field (nuser_geom >= 1: it holds the mark).
void use_terrain_collider(mjModel* model, int terrain_geom, bool dppo);

// Whether `terrain_geom` of `model` is marked for dppo's test.
bool uses_dppo_collider(const mjModel* model, int terrain_geom);

// MuJoCo's own function for a height field against a geom of `geom_type` (the table's entry
// before dppo's replaced it), to compare the two.
mjfCollision mujoco_terrain_function(int geom_type);

}  // namespace dppo
