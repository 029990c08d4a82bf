// Our humanoid as MuJoCo MJCF text, generated from a HumanoidModel so that MuJoCo simulates the
// same robot by construction (for benchmarks and cross-checks; the project does not depend on
// MuJoCo).
#pragma once

#include <string>
#include <string_view>

#include "sim/humanoid.h"

namespace ocean::sim {

// MuJoCo solver options of the generated model; the defaults are gym's humanoid.xml.
struct HumanoidMjcfOptions {
  std::string_view integrator = "RK4";  // MuJoCo integrator ("Euler" or "RK4")
  std::string_view solver = "PGS";      // MuJoCo constraint solver ("PGS", "CG", "Newton")
  int iterations = 50;                  // solver iterations per step
};

// The MJCF of `model`: the same bodies, frames, capsule and sphere geoms (masses from the geoms at
// the model's density, as MuJoCo computes them), hinges with range, stiffness, damping and
// armature, a free torso, motors with the same gears and ctrl range, gravity, timestep, gym's
// contact settings (body geoms condim 1, floor condim 3 with the model's friction, margin 0.001)
// and the given solver options. gym's two passive fixed tendons (no stiffness, no limit, no
// actuator: they exert nothing) are left out.
std::string humanoid_mjcf(const HumanoidModel& model, const HumanoidMjcfOptions& options = {});

}  // namespace ocean::sim
