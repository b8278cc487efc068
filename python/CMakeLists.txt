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
    certificate/theorem1_certificate.hpp)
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

# The pure-Python part, copied next to the module (configure_file re-runs when it changes).
configure_file(lpvbox/__init__.py ${lpvbox_python_package_dir}/__init__.py COPYONLY)

install(TARGETS lpvbox_python LIBRARY DESTINATION ${LPVBOX_PYTHON_INSTALL_DIR}/lpvbox
        COMPONENT python EXCLUDE_FROM_ALL)
install(FILES lpvbox/__init__.py DESTINATION ${LPVBOX_PYTHON_INSTALL_DIR}/lpvbox
        COMPONENT python EXCLUDE_FROM_ALL)

if(LPVBOX_BUILD_TESTS)
  # pytest on the build tree (CI also runs it on an installed copy: .ci/run). -p no:cacheprovider:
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

  # The motivating-example figure, written and checked non-empty.
  set(lpvbox_example_png ${CMAKE_CURRENT_BINARY_DIR}/example-work/motivating_example.png)
  add_test(NAME python_example_motivating_example
           COMMAND sh -c "rm -f \"$2\" && \"$0\" \"$1\" \"$2\" && test -s \"$2\""
                   ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/motivating_example.py
                   ${lpvbox_example_png})
  set_tests_properties(python_example_motivating_example PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MPLBACKEND=Agg")
endif()
