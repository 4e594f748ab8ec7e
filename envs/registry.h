// The table of environments.
#pragma once

#include <string>
#include <vector>

#include "core/env.h"

namespace camx {

// the env of that name, or null
const Env* find_env(const std::string& name);
std::vector<std::string> env_names();

}  // namespace camx
