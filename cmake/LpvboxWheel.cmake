# Configuring for the Python wheel (LPVBOX_WHEEL=ON, set by setup.py; README, "Python"): every
# dependency is looked for first without REQUIRED, so that a machine without the Debian packages
# gets one message naming them all and scripts/setup-debian.sh, instead of CMake's first
# "Could not find a package configuration file". A missing package can be faked with CMake's
# CMAKE_DISABLE_FIND_PACKAGE_<Name>=ON (python/tools/test_missing_dependency.sh does).
set(lpvbox_wheel_missing)
macro(lpvbox_wheel_require name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    list(APPEND lpvbox_wheel_missing "${name} (Debian package ${debian_package})")
  endif()
endmacro()

lpvbox_wheel_require(Eigen3 libeigen3-dev 3.3 NO_MODULE)
lpvbox_wheel_require(nlohmann_json nlohmann-json3-dev 3.10)
lpvbox_wheel_require(CSDP "libsdp-dev, liblapack-dev")
lpvbox_wheel_require(PNG libpng-dev)
lpvbox_wheel_require(CLI11 libcli11-dev 2.1)
# Python (the interpreter setup.py runs, Python_EXECUTABLE) before pybind11, whose config file
# looks for it with REQUIRED (PYBIND11_FINDPYTHON, as in the top-level CMakeLists.txt).
lpvbox_wheel_require(Python python3-dev COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  lpvbox_wheel_require(pybind11 pybind11-dev 2.6 CONFIG)
endif()

if(lpvbox_wheel_missing)
  list(JOIN lpvbox_wheel_missing "\n  " lpvbox_wheel_missing_text)
  message(FATAL_ERROR
    "lpvbox: the Python wheel cannot be built: missing\n  ${lpvbox_wheel_missing_text}\n"
    "Install the build dependencies (Debian 12), then build the wheel again:\n"
    "  sudo bash scripts/setup-debian.sh\n")
endif()
# The wheel holds the module: LPVBOX_BUILD_PYTHON (an option defined further down) defaults to ON.
set(LPVBOX_BUILD_PYTHON ON CACHE BOOL "Build the Python bindings (needs pybind11)")
if(NOT LPVBOX_BUILD_APPS OR NOT LPVBOX_BUILD_PYTHON)
  message(FATAL_ERROR "lpvbox: LPVBOX_WHEEL=ON needs LPVBOX_BUILD_APPS=ON and LPVBOX_BUILD_PYTHON=ON "
                      "(the wheel holds the command line and the module)")
endif()
