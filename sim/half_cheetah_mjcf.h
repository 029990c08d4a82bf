// Our cheetah as MuJoCo MJCF text, generated from a CheetahModel so that MuJoCo simulates the same
// robot by construction (for benchmarks and cross-checks; the project does not depend on MuJoCo).
#pragma once

#include <string>

#include "sim/half_cheetah.h"

namespace ocean::sim {

// The MJCF of `model`: the same capsules (collision only), each body's mass, centre of mass and
// y inertia as an explicit <inertial>, gym's joints (slides rootx, rootz, hinge rooty, six hinges
// with range, stiffness, damping and armature as joint-space terms), motors with the same gears and
// ctrl range, friction, gravity and timestep; the ground is a plane, links collide with it only.
// MuJoCo's own solver and contact softness are left at its defaults.
std::string cheetah_mjcf(const CheetahModel& model);

}  // namespace ocean::sim
