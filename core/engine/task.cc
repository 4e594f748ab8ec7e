#include "core/engine/task.h"

#include "core/engine/chase_task.h"
#include "core/engine/navigation_task.h"

namespace camx {

const Task& navigation_task() {
  static const NavigationTask t;
  return t;
}

const Task& task_of_setting(const std::string& setting) {
  static const ChaseTask chase;
  if (setting == chase.name()) return chase;
  return navigation_task();
}

}  // namespace camx
