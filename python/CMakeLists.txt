# The Python module lpvbox (issue 7): python/lpvbox/__init__.py around the compiled _lpvbox,
# for Debian's /usr/bin/python3 (Python_EXECUTABLE, set in the top-level CMakeLists.txt).
#
# Build tree: ${CMAKE_CURRENT_BINARY_DIR}/lpvbox is an importable package (PYTHONPATH=that dir's
# parent). Install (README, "Python"): the component `python` only, into
# <prefix>/${LPVBOX_PYTHON_INSTALL_DIR}, a virtual environment's site-packages when the prefix is
# the environment:  cmake --install BUILD --component python --prefix VENV
find_package(pybind11 2.6 CONFIG REQUIRED)

set(LPVBOX_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `--component python` installs the package lpvbox (relative: to the prefix)")

set(lpvbox_python_package_dir ${CMAKE_CURRENT_BINARY_DIR}/lpvbox)

# Docstrings from the headers' /// comments, regenerated when a header changes.
set(lpvbox_documented_headers
    prediction.hpp model/lpv_system.hpp model/uncertain_dynamics.hpp model/input_bounds.hpp
    transform/metzler_transform.hpp io/model_reader.hpp examples.hpp errors.hpp
    predictor/polytopic_predictor.hpp predictor/naive_predictor.hpp
    certificate/theorem1_certificate.hpp
    # lpvbox._highway (python/src/highway_module.cpp, issue 21)
    highway/traffic/scenario.hpp highway/traffic/scenarios.hpp highway/episode/simulation.hpp
    highway/episode/episode_metrics.hpp highway/episode/containment.hpp
    highway/prediction/vehicle_predictor.hpp highway/traffic/traffic_snapshot.hpp
    highway/planning/robust_planner.hpp)
list(TRANSFORM lpvbox_documented_headers PREPEND ${PROJECT_SOURCE_DIR}/include/lpvbox/)
set(lpvbox_docstrings_header ${CMAKE_CURRENT_BINARY_DIR}/generated/docstrings.hpp)
add_custom_command(
  OUTPUT ${lpvbox_docstrings_header}
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/generate_docstrings.py
          ${PROJECT_SOURCE_DIR}/include ${lpvbox_docstrings_header}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/generate_docstrings.py ${lpvbox_documented_headers}
  COMMENT "Generating the Python docstrings from the C++ headers"
  VERBATIM)

pybind11_add_module(lpvbox_python MODULE src/module.cpp ${lpvbox_docstrings_header})
target_include_directories(lpvbox_python PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(lpvbox_python PRIVATE lpvbox::lpvbox)
# pybind11 links with -flto; =auto runs the LTRANS jobs in parallel (and silences GCC's note).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_link_options(lpvbox_python PRIVATE -flto=auto)
endif()
set_target_properties(lpvbox_python PROPERTIES
  OUTPUT_NAME _lpvbox
  LIBRARY_OUTPUT_DIRECTORY ${lpvbox_python_package_dir})
lpvbox_set_warnings(lpvbox_python)

# lpvbox._highway (issue 21): the highway application, a module of its own (python/lpvbox/
# highway.py wraps it), linked with lpvbox::highway; it imports lpvbox._lpvbox for the errors.
if(TARGET lpvbox::highway)
  pybind11_add_module(lpvbox_python_highway MODULE src/highway_module.cpp
                      ${lpvbox_docstrings_header})
  target_include_directories(lpvbox_python_highway PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(lpvbox_python_highway PRIVATE lpvbox::highway)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_link_options(lpvbox_python_highway PRIVATE -flto=auto)
  endif()
  set_target_properties(lpvbox_python_highway PROPERTIES
    OUTPUT_NAME _highway
    LIBRARY_OUTPUT_DIRECTORY ${lpvbox_python_package_dir})
  lpvbox_set_warnings(lpvbox_python_highway)
endif()

# The pure-Python part, every file of python/lpvbox/ (present and future), copied next to the
# module (configure_file re-runs when a file changes; CONFIGURE_DEPENDS notices a new file).
file(GLOB_RECURSE lpvbox_python_package_files CONFIGURE_DEPENDS
     RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/lpvbox ${CMAKE_CURRENT_SOURCE_DIR}/lpvbox/*)
list(FILTER lpvbox_python_package_files EXCLUDE REGEX "(^|/)__pycache__/|\\.py[co]$")
foreach(file IN LISTS lpvbox_python_package_files)
  configure_file(lpvbox/${file} ${lpvbox_python_package_dir}/${file} COPYONLY)
endforeach()

# The component `python`: the package (module and python/lpvbox/) and the command line in bin/,
# which is exactly what the wheel holds (setup.py installs this component, LPVBOX_WHEEL).
install(TARGETS lpvbox_python LIBRARY DESTINATION ${LPVBOX_PYTHON_INSTALL_DIR}/lpvbox
        COMPONENT python EXCLUDE_FROM_ALL)
if(TARGET lpvbox_python_highway)
  install(TARGETS lpvbox_python_highway LIBRARY DESTINATION ${LPVBOX_PYTHON_INSTALL_DIR}/lpvbox
          COMPONENT python EXCLUDE_FROM_ALL)
endif()
install(DIRECTORY lpvbox/ DESTINATION ${LPVBOX_PYTHON_INSTALL_DIR}/lpvbox
        COMPONENT python EXCLUDE_FROM_ALL
        PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE PATTERN "*.pyo" EXCLUDE)
if(TARGET lpvbox_cli)
  install(PROGRAMS $<TARGET_FILE:lpvbox_cli> DESTINATION ${CMAKE_INSTALL_BINDIR}
          COMPONENT python EXCLUDE_FROM_ALL)
endif()

if(LPVBOX_WHEEL)
  # scikit-build (setup.py) builds this target: `all` (here only the libraries, the command line
  # and the module), then the component `python` into its install directory, whose manifest
  # (install_manifest_python.txt) tells it what goes into the wheel.
  # The package directory is emptied first: a file removed from python/lpvbox/ must not linger
  # in scikit-build's install directory (CMAKE_INSTALL_PREFIX, set by setup.py) and the wheel.
  add_custom_target(lpvbox_wheel_install
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_INSTALL_PREFIX}/${LPVBOX_PYTHON_INSTALL_DIR}/lpvbox
    COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --component python
    DEPENDS lpvbox_python lpvbox_python_highway lpvbox_cli
    COMMENT "Installing the component python for the wheel"
    VERBATIM)
endif()

if(LPVBOX_BUILD_TESTS)
  # pytest on the build tree (CI also runs it on the installed wheel: scripts/check-wheel.sh).
  # -p no:cacheprovider:
  # nothing written to the source tree. pytest's exit code 5 (no tests collected) fails too.
  add_test(NAME python_pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set(lpvbox_pytest_environment
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET lpvbox_cli)  # the command line, to compare its messages with the module's
    list(APPEND lpvbox_pytest_environment "LPVBOX_CLI=$<TARGET_FILE:lpvbox_cli>")
  endif()
  set_tests_properties(python_pytest PROPERTIES ENVIRONMENT "${lpvbox_pytest_environment}")

  # The wheel's build refuses a machine without the Debian packages, naming
  # scripts/setup-debian.sh (configure only, the absence faked; the wheel itself is built and
  # checked by scripts/check-wheel.sh, in CI: too slow for ctest).
  add_test(NAME wheel_missing_dependency
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_missing_dependency.sh
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/wheel-missing-work)
  set_tests_properties(wheel_missing_dependency PROPERTIES TIMEOUT 300)

  # The motivating-example figure, written and checked non-empty.
  set(lpvbox_example_png ${CMAKE_CURRENT_BINARY_DIR}/example-work/motivating_example.png)
  add_test(NAME python_example_motivating_example
           COMMAND sh -c "rm -f \"$2\" && \"$0\" \"$1\" \"$2\" && test -s \"$2\""
                   ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/motivating_example.py
                   ${lpvbox_example_png})
  set_tests_properties(python_example_motivating_example PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MPLBACKEND=Agg")

  # An episode of the highway application drawn from Python (issue 21), checked non-empty.
  set(lpvbox_highway_example_png ${CMAKE_CURRENT_BINARY_DIR}/example-work/highway_episode.png)
  add_test(NAME python_example_highway_episode
           COMMAND sh -c "rm -f \"$2\" && \"$0\" \"$1\" \"$2\" && test -s \"$2\""
                   ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/highway_episode.py
                   ${lpvbox_highway_example_png})
  set_tests_properties(python_example_highway_episode PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MPLBACKEND=Agg")
endif()
