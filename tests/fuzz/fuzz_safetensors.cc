// The safetensors reader and the CAM / baseline model checks over it.
#include "core/nn/cam_model.h"
#include "core/policy/baseline_model.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = camx::fuzz::input_file(data, size, ".safetensors");
  (void)camx::load_cam_model(path);
  (void)camx::load_baseline_model(path);
  return 0;
}
