#include "envs/registry.h"

#include <memory>

#include "envs/car.h"
#include "envs/drone.h"
#include "envs/dubins.h"
#include "envs/ur5.h"

namespace camx {

namespace {

const std::vector<std::unique_ptr<Env>>& table() {
  static const std::vector<std::unique_ptr<Env>> envs = [] {
    std::vector<std::unique_ptr<Env>> v;
    v.push_back(std::make_unique<CarEnv>());
    v.push_back(std::make_unique<DubinsEnv>());
    v.push_back(std::make_unique<DroneEnv>());
    v.push_back(std::make_unique<Ur5Env>());
    return v;
  }();
  return envs;
}

}  // namespace

const Env* find_env(const std::string& name) {
  for (const auto& e : table()) {
    if (e->spec().name == name) return e.get();
  }
  return nullptr;
}

std::vector<std::string> env_names() {
  std::vector<std::string> names;
  for (const auto& e : table()) names.push_back(e->spec().name);
  return names;
}

}  // namespace camx
