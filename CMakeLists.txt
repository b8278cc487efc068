cmake_minimum_required(VERSION 3.25)
project(lpvbox VERSION 0.1.0 DESCRIPTION "Guaranteed interval prediction for uncertain LPV systems"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LPVBOX_BUILD_TESTS "Build the test suite" ON)
option(LPVBOX_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(LPVBOX_BUILD_APPS "Build the lpvbox command line" ON)
option(LPVBOX_BUILD_EXAMPLES "Build the C++ examples" ON)
option(LPVBOX_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(LPVBOX_WARNINGS_AS_ERRORS "Treat warnings as errors" OFF)
option(LPVBOX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Set by setup.py (the Python wheel): dependency check naming scripts/setup-debian.sh.
option(LPVBOX_WHEEL "Configure for the Python wheel (setup.py sets it)" OFF)

include(GNUInstallDirs)
include(cmake/LpvboxWarnings.cmake)
include(cmake/LpvboxEmbedText.cmake)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
if(LPVBOX_WHEEL)
  include(cmake/LpvboxWheel.cmake)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
# CSDP, the SDP solver of `certify` (issue 3): Debian's libsdp-dev has no CMake/pkg-config file
# (cmake/FindCSDP.cmake, on CMAKE_MODULE_PATH above).
find_package(CSDP REQUIRED)
# libpng (Debian: libpng-dev) for scene.png of `lpvbox highway`.
find_package(PNG REQUIRED)

if(LPVBOX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Before any add_subdirectory, so that examples and python register their tests too.
if(LPVBOX_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(src)

if(LPVBOX_BUILD_APPS)
  find_package(CLI11 2.1 REQUIRED)
  add_subdirectory(apps)
endif()

if(LPVBOX_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(LPVBOX_BUILD_TESTS)
  add_subdirectory(tests)
  # CITATION.cff (issue 22) in step with project()'s version.
  add_test(NAME citation_metadata
           COMMAND ${CMAKE_COMMAND} -DCITATION=${PROJECT_SOURCE_DIR}/CITATION.cff
                   -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/LpvboxCheckCitation.cmake)
endif()

if(LPVBOX_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(LPVBOX_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Python bindings (python/, issue 7), for Debian's /usr/bin/python3 only. ON by default when
# pybind11 is found; never under the sanitizers or libFuzzer (the module would need their runtime).
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the bindings are built for")
set(PYBIND11_FINDPYTHON ON)
set(lpvbox_python_default OFF)
if(NOT LPVBOX_SANITIZE AND NOT LPVBOX_BUILD_FUZZERS)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(lpvbox_python_default ON)
  endif()
endif()
option(LPVBOX_BUILD_PYTHON "Build the Python bindings (needs pybind11)" ${lpvbox_python_default})
if(LPVBOX_BUILD_PYTHON)
  add_subdirectory(python)
endif()

include(cmake/LpvboxInstall.cmake)
