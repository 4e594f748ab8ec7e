#!/usr/bin/env bash
# fuzz.sh: build the readers' libFuzzer targets with clang (ASan + UBSan) into build-fuzz/ and
# run each for SECONDS (default 20) on its seed corpus, then replay nothing else.
#   scripts/fuzz.sh [SECONDS] [TARGET...]     (targets: safetensors scenario sweep train trace urdf)
# A crash stops the run: its input is kept in tests/fuzz/regressions/<target>/ (commit it with
# the fix; the normal test suite replays every file there) and the script exits 1. New inputs
# libFuzzer finds go to build-fuzz/corpus/<target>/ (kept across runs, not committed).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(safetensors scenario sweep train trace urdf)
if ! [[ "$seconds" =~ ^[0-9]+$ ]]; then echo "fuzz: SECONDS must be a number, got '$seconds'" >&2; exit 2; fi
command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (scripts/setup.sh installs clang)" >&2; exit 2; }

jobs=$(nproc 2>/dev/null || echo 2)
echo "fuzz: configuring build-fuzz/ (clang, libFuzzer, ASan + UBSan)"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCAMX_FUZZ=ON -DCAMX_NATIVE=OFF \
  -DCMAKE_BUILD_TYPE=FuzzO1 -DCMAKE_CXX_FLAGS_FUZZO1=-O1 >/dev/null
echo "fuzz: building the targets with $jobs jobs"
cmake --build build-fuzz -j "$jobs" --target "${targets[@]/#/fuzz_}" 2>&1 | grep -Ev '^\[ *[0-9]+%\]|^-- ' || true
cmake --build build-fuzz -j "$jobs" --target "${targets[@]/#/fuzz_}" >/dev/null

seeds() {  # the seed corpus directories of a target
  case "$1" in
    safetensors|trace) echo "tests/fuzz/corpus/$1" ;;
    scenario|sweep|train) echo "tests/fuzz/corpus/$1 scenarios" ;;
    urdf) echo "tests/fuzz/corpus/urdf scenarios/robots" ;;
  esac
}

status=0
for t in "${targets[@]}"; do
  [ -x "build-fuzz/fuzz/fuzz_$t" ] || { echo "fuzz: no target '$t'" >&2; exit 2; }
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/artifacts/$t"
  echo "fuzz: $t for ${seconds} s"
  # shellcheck disable=SC2046
  if ! "build-fuzz/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$t/" \
      "build-fuzz/corpus/$t" $(seeds "$t") > "build-fuzz/fuzz_$t.log" 2>&1; then
    mkdir -p "tests/fuzz/regressions/$t"
    for a in build-fuzz/artifacts/"$t"/*; do
      [ -f "$a" ] && cp "$a" "tests/fuzz/regressions/$t/" && echo "fuzz: $t: crash input kept as tests/fuzz/regressions/$t/$(basename "$a")"
    done
    grep -E "ERROR|SUMMARY|==[0-9]+==" "build-fuzz/fuzz_$t.log" | head -n 20
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "build-fuzz/fuzz_$t.log" |
      tr '\n' ' ' | sed "s/^/fuzz: $t: /"
    echo
  fi
done
[ $status -eq 0 ] && echo "fuzz: no crash in ${#targets[@]} targets" || echo "fuzz: crashes found (see above)"
exit $status
