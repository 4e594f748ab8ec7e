// The check every YAML reader makes of a mapping before it reads it: each key once (yaml-cpp
// keeps whichever copy the lookup meets first, so a repeated key would silently lose a value).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "core/base/result.h"

namespace camx {

// "FILE:L:C: key 'cases' is given twice (first at line L0)"
Status check_unique_keys(const std::string& path, const YAML::Node& map);

}  // namespace camx
