// A task set file (a run's tasks.json): JSON text -> TaskSet -> the env of each of its first
// tasks, as a results tool reading a run's tasks back does.
#include <cstdint>

#include "tasks/registry.h"
#include "tasks/task.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    ocean::tasks::TaskSet set;
    from_json(j, set);
    for (size_t i = 0; i < set.train.size() && i < 2; ++i) ocean::tasks::make_env(set.train[i]);
    for (size_t i = 0; i < set.test.size() && i < 2; ++i) ocean::tasks::make_env(set.test[i]);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
