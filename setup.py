"""The Python wheel of lpvbox (issue 22), built offline with Debian 12's packages:

    sudo bash scripts/setup-debian.sh        # once: compilers, CMake, the libraries, scikit-build
    /usr/bin/python3 -m pip wheel --no-build-isolation --no-deps . -w dist/

scikit-build configures the project's CMake with only what the wheel needs (a release build of
the library, the command line and the module; no tests, benchmarks, examples or fuzzers), then
installs the CMake component `python` (python/CMakeLists.txt): the package lpvbox (python/lpvbox/
and the module _lpvbox) and the command line `lpvbox`, which the wheel installs into the
environment's bin/ as a script. The version and the summary are read from the project() call of
CMakeLists.txt, the one place that also feeds lpvbox --version and lpvbox.__version__.
"""

import os
import re
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
SETUP_HINT = "Install the build dependencies (Debian 12) with:  sudo bash scripts/setup-debian.sh"


def fail(message):
    sys.exit(f"lpvbox: the Python wheel cannot be built: {message}\n{SETUP_HINT}")


def project_metadata():
    """VERSION and DESCRIPTION of `project(lpvbox ...)` in CMakeLists.txt."""
    text = (HERE / "CMakeLists.txt").read_text(encoding="utf-8")
    call = re.search(r"^project\(\s*lpvbox\b(.*?)\)", text, re.MULTILINE | re.DOTALL)
    version = call and re.search(r"\bVERSION\s+([0-9]+(?:\.[0-9]+)*)", call.group(1))
    description = call and re.search(r'\bDESCRIPTION\s+"([^"]*)"', call.group(1))
    if not version or not description:
        sys.exit("lpvbox: setup.py found no `project(lpvbox VERSION X.Y.Z DESCRIPTION \"...\")` "
                 "in CMakeLists.txt")
    return version.group(1), description.group(1)


# Before importing scikit-build: a machine without the Debian packages gets the hint, not a
# traceback. (The libraries are checked by CMake itself: cmake/LpvboxWheel.cmake.)
missing = [tool for tool in ("cmake", "ninja", "c++") if shutil.which(tool) is None]
if missing:
    fail(f"{', '.join(missing)} not found on PATH")
try:
    from setuptools import find_packages
    from distutils.command.build_scripts import build_scripts  # setuptools provides distutils
    from skbuild import setup
    from skbuild.command.build_py import build_py
except ImportError as error:
    fail(f"{error} (Debian packages python3-skbuild, python3-setuptools, python3-wheel)")


class build_verbatim_scripts(build_scripts):
    """Copies the scripts as they are: `lpvbox` is an executable, not a Python script (setuptools
    would try to read its first line as text to adjust a #!python line, and fail)."""

    def copy_scripts(self):
        self.mkpath(self.build_dir)
        outfiles = []
        for script in self.scripts:
            outfile = os.path.join(self.build_dir, os.path.basename(script))
            self.copy_file(script, outfile)
            outfiles.append(outfile)
        self._change_modes(outfiles)
        return outfiles, outfiles


class build_fresh_py(build_py):
    """Empties setuptools' copy of the package first: a file removed from python/lpvbox/ must not
    linger there from an earlier build and end up in the wheel."""

    def run(self):
        for package in self.packages or []:
            if "." not in package:
                shutil.rmtree(os.path.join(self.build_lib, package), ignore_errors=True)
        super().run()


VERSION, DESCRIPTION = project_metadata()

setup(
    name="lpvbox",
    version=VERSION,
    description=DESCRIPTION,
    long_description=(HERE / "README.md").read_text(encoding="utf-8"),
    long_description_content_type="text/markdown",
    author="the lpvbox developers",
    license="BSD-3-Clause",
    license_files=["LICENSE", "THIRD-PARTY.md"],
    classifiers=[
        "License :: OSI Approved :: BSD License",
        "Programming Language :: C++",
        "Programming Language :: Python :: 3",
        "Operating System :: POSIX :: Linux",
        "Topic :: Scientific/Engineering :: Mathematics",
    ],
    python_requires=">=3.9",
    install_requires=["numpy"],
    packages=find_packages(where="python", include=["lpvbox", "lpvbox.*"]),
    package_dir={"": "python"},
    include_package_data=False,
    scripts=["bin/lpvbox"],  # installed there by CMake (component python), relative to its prefix
    cmdclass={"build_py": build_fresh_py, "build_scripts": build_verbatim_scripts},
    zip_safe=False,
    cmake_languages=("CXX",),
    cmake_install_target="lpvbox_wheel_install",
    cmake_args=[
        "-DLPVBOX_WHEEL=ON",
        "-DLPVBOX_BUILD_TESTS=OFF",
        "-DLPVBOX_BUILD_BENCHMARKS=OFF",
        "-DLPVBOX_BUILD_EXAMPLES=OFF",
        "-DLPVBOX_BUILD_FUZZERS=OFF",
        "-DLPVBOX_BUILD_APPS=ON",
        "-DLPVBOX_BUILD_PYTHON=ON",
        "-DLPVBOX_PYTHON_INSTALL_DIR=python",  # scikit-build finds the package at python/lpvbox
        f"-DPython_EXECUTABLE={sys.executable}",
    ],
)
