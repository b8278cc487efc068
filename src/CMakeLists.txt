# The library, layer by layer (docs/architecture.md):
# interval arithmetic -> model -> change of coordinates -> predictors -> integrators -> I/O.
add_library(lpvbox
  errors.cpp
  interval/interval_arithmetic.cpp
  model/uncertain_dynamics.cpp
  model/input_bounds.cpp
  model/lpv_system.cpp
  transform/metzler_transform.cpp
  predictor/input_term.cpp
  predictor/naive_predictor.cpp
  predictor/polytopic_predictor.cpp
  integrator/euler_integrator.cpp
  prediction.cpp
  examples.cpp
  io/model_reader.cpp
  io/prediction_writer.cpp
  io/transform_writer.cpp
  io/svg_plot.cpp
  io/atomic_file.cpp
)
add_library(lpvbox::lpvbox ALIAS lpvbox)
target_include_directories(lpvbox PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(lpvbox PUBLIC cxx_std_20)
target_link_libraries(lpvbox PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(lpvbox PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
lpvbox_set_warnings(lpvbox)
configure_file(${PROJECT_SOURCE_DIR}/include/lpvbox/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/lpvbox/version.hpp @ONLY)
target_include_directories(lpvbox PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
