// A sweep file: read and checked (the models are not loaded: their paths are relative to a
// directory the input does not live in).
#include "cli/run/sweep_file.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)camx::run::read_sweep(camx::fuzz::input_file(data, size, ".yaml"), false);
  return 0;
}
