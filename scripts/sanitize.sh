#!/usr/bin/env bash
# sanitize.sh: build with a sanitizer and run the tests under it.
#   scripts/sanitize.sh address   ASan + UBSan, the whole suite (build-asan/)
#   scripts/sanitize.sh thread    TSan, the engine's parallel tests (build-tsan/)
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-address}
bash scripts/setup.sh --no-build --test
jobs=$(nproc 2>/dev/null || echo 2)
case "$kind" in
  address)
    dir=build-asan
    echo "sanitize: ASan + UBSan build in $dir"
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCAMX_SANITIZE=address,undefined >/dev/null
    cmake --build "$dir" -j "$jobs" >/dev/null
    # libLLVM (llvmpipe's shader JIT inside OSMesa) frees with free() what it allocated with
    # operator new(nothrow), and OSMesa keeps a few hundred bytes until exit: neither is camx's
    # code, so the mismatch check is off and OSMesa's leak is suppressed (scripts/lsan.supp)
    ASAN_OPTIONS=alloc_dealloc_mismatch=0 LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp" \
      UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ctest --test-dir "$dir" -j "$jobs" --output-on-failure
    ;;
  thread)
    dir=build-tsan
    echo "sanitize: TSan build in $dir (the engine runs on plain threads there, see core/engine/engine.cc)"
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCAMX_SANITIZE=thread >/dev/null
    cmake --build "$dir" -j "$jobs" >/dev/null
    TSAN_OPTIONS=halt_on_error=1 "$dir"/tests/camx_tests \
      --gtest_filter='Engine.*:VectorEnv.*:EvalCli.SameResults*:EvalCli.WritesEpisodes*:Policy.EarlyExitChoosesExactly*:Train.SameSeed*:Train.Restored*:SweepCli.Shards*:SweepCli.CtrlC*:SweepCli.Traces*'
    ;;
  *)
    echo "usage: scripts/sanitize.sh address|thread" >&2
    exit 2
    ;;
esac
