#!/usr/bin/env bash
# camx installed as a user installs it, then run from an unrelated directory:
#   prefix: cmake --install BUILD --prefix T/prefix; T/prefix/bin/camx eval with the default
#           model reads T/prefix/share/camx's copy; the module under T/prefix/lib/python3/
#           dist-packages finds the same files; camx --version and camx.__version__ agree
#   pip:    pip install --no-build-isolation . into a venv (--system-site-packages, Debian's
#           setuptools, wheel and numpy; --no-index: nothing downloaded); import camx anywhere,
#           camx.evaluate(...) with the venv's shipped model
#   deb:    cpack -G DEB => camx_VERSION_amd64.deb: its file list, its dependencies (runtime
#           packages, no -dev ones), and the binary run from an extracted copy
# usage: install_test.sh prefix|pip|deb SOURCE_DIR BUILD_DIR PYTHON
set -euo pipefail
mode=${1:?usage: install_test.sh prefix|pip|deb SOURCE_DIR BUILD_DIR PYTHON}
src=$(cd "${2:?}" && pwd)
build=$(cd "${3:?}" && pwd)
python=${4:-/usr/bin/python3}
tmp=$(mktemp -d /tmp/camx-install.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/elsewhere"
cd "$tmp/elsewhere"  # no scenarios/ here: shipped files must come from the install

fail() { echo "FAIL: $*"; exit 1; }
expect_in() {  # expect_in NEEDLE TEXT WHAT
  [[ "$2" == *"$1"* ]] || fail "$3: expected '$1' in: $2"
}
version=$(sed -n 's/^project(camx VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")

# an eval with the default model from here: the model the run names must be the install's
check_binary() {  # check_binary CAMX SHARE
  local out
  out=$("$1" --version)
  [ "$out" = "camx $version" ] || fail "$1 --version says '$out', expected 'camx $version'"
  out=$("$1" eval --agents 4 --cases 1 --max-steps 20 --out "$tmp/eval" 2>&1)
  expect_in "model $2/scenarios/models/car.safetensors" "$out" "camx eval from $PWD"
  [ -s "$tmp/eval/episodes.csv" ] || fail "no episodes.csv from the installed camx"
  # the built-in UR5 description is shipped too
  "$1" eval --env ur5 --agents 2 --cases 1 --max-steps 5 --method greedy --out "$tmp/ur5" \
    --quiet >/dev/null || fail "the installed camx has no UR5 description"
  rm -rf "$tmp/eval" "$tmp/ur5"
}

# the module from `where` (PYTHONPATH or a venv's interpreter): its file, version, shipped files
check_module() {  # check_module PYTHON SHARE MODULE_DIR
  "$1" - "$2" "$3" "$version" <<'PY'
import sys
import camx
share, module_dir, version = sys.argv[1:4]
assert camx.__file__.startswith(module_dir), (camx.__file__, module_dir)
assert camx.__version__ == version, (camx.__version__, version)
model = camx.shipped_file("scenarios/models/car.safetensors")
assert model == share + "/scenarios/models/car.safetensors", model
cols = camx.evaluate(env="car", agents=4, cases=1, max_steps=20)
assert len(cols["safety_rate"]) == 1, cols
print("module ok:", camx.__file__, model)
PY
}

case "$mode" in
  prefix)
    cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
    check_binary "$tmp/prefix/bin/camx" "$tmp/prefix/share/camx"
    if ls "$tmp"/prefix/lib/python3/dist-packages/camx*.so >/dev/null 2>&1; then
      PYTHONPATH="$tmp/prefix/lib/python3/dist-packages" \
        check_module "$python" "$tmp/prefix/share/camx" "$tmp/prefix/lib/python3/dist-packages"
    fi
    ;;
  pip)
    "$python" -c 'import setuptools, wheel, numpy' 2>/dev/null ||
      { echo "SKIP: setuptools, wheel or numpy missing (scripts/setup.sh --test installs them)"; exit 77; }
    "$python" -m venv --system-site-packages "$tmp/venv"
    CAMX_BUILD_DIR="$build" CAMX_PIP_BUILD="$tmp/pip-build" \
      "$tmp/venv/bin/pip" install --no-build-isolation --no-index --quiet "$src"
    site=$("$tmp/venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["platlib"])')
    check_module "$tmp/venv/bin/python" "$tmp/venv/share/camx" "$site"
    git -C "$src" status --porcelain --ignored 2>/dev/null | grep -q "egg-info" &&
      fail "pip left setuptools' files in the checkout"
    ;;
  deb)
    command -v dpkg-deb >/dev/null || { echo "SKIP: dpkg-deb not found"; exit 77; }
    (cd "$build" && cpack -G DEB -B "$tmp/deb" >/dev/null)
    deb="$tmp/deb/camx_${version}_amd64.deb"
    [ -f "$deb" ] || fail "cpack made no $deb: $(ls "$tmp/deb")"
    files=$(dpkg-deb -c "$deb" | awk '{print $6}')
    for f in ./usr/bin/camx ./usr/share/camx/scenarios/models/car.safetensors \
      ./usr/share/camx/scenarios/robots/ur5.urdf ./usr/share/camx/scenarios/eval/car_mixed_64.yaml; do
      grep -qx "$f" <<<"$files" || fail "$deb lacks $f"
    done
    depends=$(dpkg-deb -f "$deb" Depends)
    for d in libtbb12 libyaml-cpp0.7 libosmesa6 libfcl0.7 python3-numpy; do
      expect_in "$d" "$depends" "Depends of $deb"
    done
    [[ "$depends" != *-dev* ]] || fail "$deb depends on development packages: $depends"
    dpkg-deb -x "$deb" "$tmp/root"
    check_binary "$tmp/root/usr/bin/camx" "$tmp/root/usr/share/camx"
    if [ -n "$(ls "$tmp"/root/usr/lib/python3/dist-packages/camx*.so 2>/dev/null)" ]; then
      PYTHONPATH="$tmp/root/usr/lib/python3/dist-packages" \
        check_module "$python" "$tmp/root/usr/share/camx" "$tmp/root/usr/lib/python3/dist-packages"
    fi
    ;;
  *) fail "unknown mode $mode" ;;
esac
echo "install ($mode): ok"
