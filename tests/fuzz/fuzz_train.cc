// A training config: read, every key checked, the plan made (nothing trained).
#include "cli/run/train_run.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  camx::run::TrainRequest request;
  request.config = camx::fuzz::input_file(data, size, ".yaml");
  request.out = "/nonexistent/camx-fuzz-out";
  (void)camx::run::plan_train(request);
  return 0;
}
