#!/usr/bin/env bash
# setup.sh: install the Debian packages camx needs (idempotent), then build Release into build/.
# usage: scripts/setup.sh [--no-build] [--test] [extra cmake -D options...]
#   --test  also the references the test suite compares against (python3-torch for the
#           network's loss and gradients and the Python module's phi, python3-scipy for the LQR)
#           and what its install and docs tests run (python3-setuptools, -wheel, -venv: pip
#           install into a venv; dpkg-dev: the .deb; mkdocs: the docs site; strace)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libtbb-dev libcxxopts-dev libyaml-cpp-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libpng-dev libosmesa6-dev libassimp-dev liburdfdom-dev libtinyxml-dev libfcl-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  libfreetype-dev fonts-dejavu-core
  munge slurmctld slurmd slurm-client
  clang libclang-rt-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
)

build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) build=0 ;;
    --test) packages+=(python3-torch python3-scipy python3-setuptools python3-wheel python3-venv
      dpkg-dev mkdocs strace) ;;
    *) break ;;
  esac
  shift
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "setup: packages installed"
fi

if [ "$build" = 0 ]; then exit 0; fi

jobs=$(nproc 2>/dev/null || echo 2)
echo "setup: configuring Release build in build/"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
echo "setup: building with $jobs jobs"
cmake --build build -j "$jobs" 2>&1 | grep -Ev '^\[ *[0-9]+%\]|^-- ' || true
# a failed build must fail the script (the grep above hides progress only)
cmake --build build -j "$jobs" >/dev/null
echo "setup: build ready (build/camx)"
