// A URDF robot description (the 5 revolute joints of the UR5 asked for, meshes resolved beside
// the file).
#include "envs/robot.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> warnings;
  (void)camx::load_robot(camx::fuzz::input_file(data, size, ".urdf"), {}, 5, &warnings);
  return 0;
}
