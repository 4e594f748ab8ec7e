"""pip install --no-build-isolation .  -- the camx Python module with its shipped files.

The module is built by CMake (the same build as `scripts/setup.sh`, from Debian's packages;
nothing is downloaded). CAMX_BUILD_DIR=DIR reuses an existing CMake build tree instead of
configuring one of its own. The shipped models, scenarios and robot descriptions go to
PREFIX/share/camx of the environment, where the module finds them (core/io/shipped.h).
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SRC = pathlib.Path(__file__).parent.resolve()
VERSION = re.search(r"project\(camx VERSION ([0-9.]+)", (SRC / "CMakeLists.txt").read_text())[1]
SHIPPED = ["scenarios/models", "scenarios/robots", "scenarios/eval", "scenarios/sweeps",
           "scenarios/train", "scenarios/calibration"]


class CMakeBuild(build_ext):
    """Builds the camx_python target with CMake and copies the module where setuptools wants it."""

    def build_extension(self, ext):
        build = pathlib.Path(os.environ.get("CAMX_BUILD_DIR") or
                             pathlib.Path(self.build_temp) / "cmake").resolve()
        if not (build / "CMakeCache.txt").exists():
            subprocess.check_call(["cmake", "-S", str(SRC), "-B", str(build),
                                   "-DCMAKE_BUILD_TYPE=Release", "-DCAMX_BUILD_TESTS=OFF",
                                   "-DPython3_EXECUTABLE=" + sys.executable])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "camx_python",
                               "-j", str(os.cpu_count() or 2)])
        built = sorted((build / "python").glob("camx*.so"))
        if not built:
            raise RuntimeError(f"{build}/python holds no camx module after the build")
        dest = pathlib.Path(self.get_ext_fullpath(ext.name))
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built[0], dest)


def shipped_files():
    """(install directory, files) of every shipped file, under share/camx."""
    out = []
    for top in SHIPPED:
        for d in sorted({p.parent for p in (SRC / top).rglob("*") if p.is_file()}):
            rel = d.relative_to(SRC)
            files = sorted(str(p.relative_to(SRC)) for p in d.iterdir() if p.is_file())
            out.append((f"share/camx/{rel}", files))
    out.append(("share/camx/cli/run/bench", ["cli/run/bench/bench_torch.py"]))
    return out


BUILD_BASE = os.environ.get("CAMX_PIP_BUILD", "build/pip")
os.makedirs(BUILD_BASE, exist_ok=True)

setup(
    name="camx",
    version=VERSION,
    description="Control Admissibility Models for multi-agent navigation: evaluate, train, render",
    ext_modules=[Extension("camx", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    data_files=shipped_files(),
    # setuptools' own files stay out of the checkout
    options={"build": {"build_base": BUILD_BASE}, "egg_info": {"egg_base": BUILD_BASE}},
    python_requires=">=3.9",
    zip_safe=False,
)
