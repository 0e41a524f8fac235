"""Builds graspscore._graspscore with the project's CMake and packages it with the data.

`pip install .` (python/README.md) configures a build folder (GRASPSCORE_BUILD_DIR, default
build-python/), builds the `_graspscore` target there, and puts the extension, the package files
and the built-in data (share/graspscore → graspscore/data) into the wheel.
"""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("GRASPSCORE_BUILD_DIR", os.path.join(HERE, "build-python"))
        if not os.path.isfile(os.path.join(build, "CMakeCache.txt")):
            subprocess.check_call(["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                                   "-DGRASPSCORE_BUILD_TESTS=OFF", "-DGRASPSCORE_BUILD_BENCHMARKS=OFF",
                                   f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", build, "--target", "_graspscore", "-j", str(os.cpu_count() or 1)])
        package = os.path.join(build, "python", "graspscore")
        target = os.path.dirname(os.path.abspath(self.get_ext_fullpath(ext.name)))
        os.makedirs(target, exist_ok=True)
        for name in os.listdir(package):
            if name.startswith("_graspscore") and name.endswith(".so"):
                shutil.copy2(os.path.join(package, name), self.get_ext_fullpath(ext.name))
        data = os.path.join(target, "data")
        shutil.rmtree(data, ignore_errors=True)
        shutil.copytree(os.path.join(build, "share", "graspscore"), data)


setup(
    packages=["graspscore"],
    package_dir={"graspscore": "python/graspscore"},
    package_data={"graspscore": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("graspscore._graspscore", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
