// Inputs shared by the run library's tests.
#pragma once

#include <fstream>
#include <string>

namespace camx::run::test_inputs {

// a static sweep of the car (obstacles 0 and 4, cam and greedy, 3 cases, 60 steps): 12 episodes
inline std::string sweep_file(const std::string& dir) {
  const std::string path = dir + "/sweep.yaml";
  std::ofstream(path)
      << "env: car\nsetting: static\nmethods: [cam, greedy]\nmodel: " CAMX_SOURCE_DIR
         "/scenarios/models/car.safetensors\ngrid:\n  obstacles: [0, 4]\n"
         "cases: 3\nmax_steps: 60\n";
  return path;
}

// one mixed-setting case of 6 agents on 6 x 6, 12 steps, with a shipped model of the env
inline std::string scenario(const std::string& dir, const std::string& env,
                            const std::string& model) {
  const std::string path = dir + "/" + env + ".yaml";
  std::ofstream(path) << "env: " << env << "\nsetting: mixed\nagents: 6\nsize: 6\ncases: 1\n"
                      << "max_steps: 12\nmodel: " CAMX_SOURCE_DIR "/scenarios/models/" << model
                      << "\n";
  return path;
}

}  // namespace camx::run::test_inputs
