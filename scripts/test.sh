#!/usr/bin/env bash
# test.sh: install what the build needs, build Release into build/, run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test
jobs=$(nproc 2>/dev/null || echo 2)
echo "test: running the test suite (ctest, $jobs jobs)"
if [ ! -d ../shared/reference ]; then
  echo "test: ../shared/reference is not present; the tests that need the reference data will skip"
fi
ctest --test-dir build -j "$jobs" --output-on-failure
# the readers' fuzz targets, 10 s each (longer: scripts/fuzz.sh SECONDS)
echo "test: fuzzing the readers (scripts/fuzz.sh 10)"
bash scripts/fuzz.sh 10
