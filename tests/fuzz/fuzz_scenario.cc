// An eval scenario file: read, merged with the env's defaults, checked, its model loaded.
#include "cli/run/eval_plan.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  camx::run::EvalRequest request;
  request.scenario = camx::fuzz::input_file(data, size, ".yaml");
  (void)camx::run::plan_eval(request);
  return 0;
}
