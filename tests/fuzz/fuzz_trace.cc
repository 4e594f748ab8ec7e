// An episode trace (camx-trace-1 JSON).
#include "fuzz_util.h"
#include "render/trace_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)camx::render::read_trace(camx::fuzz::input_file(data, size, ".json"));
  return 0;
}
