#include "tasks/physics.h"

#include <string>

namespace ocean::tasks {

std::string_view physics_name(Physics physics) {
  switch (physics) {
    case Physics::kBox2d:
      return "box2d";
    case Physics::kBullet:
      return "bullet";
    case Physics::kMujoco:
      return "mujoco";
  }
  return "unknown";
}

bool mujoco_available() {
#ifdef OCEAN_TASKS_WITH_MUJOCO
  return true;
#else
  return false;
#endif
}

Physics read_physics(ParamReader& reader, const nlohmann::json& params,
                     std::initializer_list<Physics> allowed) {
  const Physics fallback = *allowed.begin();
  std::vector<std::string> names;
  for (Physics p : allowed) names.emplace_back(physics_name(p));
  reader.offer("physics", std::move(names));
  // ParamReader records every key it reads: read this one only when given.
  if (!params.is_object() || !params.contains("physics")) return fallback;
  const nlohmann::json v = reader.value("physics", std::string(physics_name(fallback)));
  std::string choices;
  for (Physics p : allowed) {
    choices += (choices.empty() ? "\"" : " or \"") + std::string(physics_name(p)) + "\"";
    if (v.is_string() && v.get<std::string>() == physics_name(p)) {
      if (p == Physics::kMujoco && !mujoco_available()) {
        reader.fail("physics",
                    "\"mujoco\" needs MuJoCo, which this build lacks: install Debian's "
                    "libmujoco-dev (and libqhull-dev) and rebuild");
      }
      return p;
    }
  }
  reader.fail("physics", "must be " + choices + " for this robot, got " + v.dump());
}

}  // namespace ocean::tasks
