# C++ examples of the library API, built (and run as tests) in CI.
add_executable(example_predict_from_matrices predict_from_matrices.cpp)
target_link_libraries(example_predict_from_matrices PRIVATE lpvbox::lpvbox)
lpvbox_set_warnings(example_predict_from_matrices)
if(LPVBOX_BUILD_TESTS)
  add_test(NAME example_predict_from_matrices COMMAND example_predict_from_matrices)
endif()
