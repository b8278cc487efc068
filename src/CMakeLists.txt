# The core library, layer by layer (docs/architecture.md):
# interval arithmetic -> model -> change of coordinates -> predictors -> integrators -> I/O.
# The highway application is its own target (highway/CMakeLists.txt), above the core.
add_library(lpvbox
  errors.cpp
  interval/interval_arithmetic.cpp
  model/uncertain_dynamics.cpp
  model/input_bounds.cpp
  model/lpv_system.cpp
  transform/metzler_split.cpp
  transform/metzler_transform.cpp
  transform/rotating_frame.cpp
  predictor/input_term.cpp
  predictor/naive_predictor.cpp
  predictor/polytopic_predictor.cpp
  predictor/subdivision.cpp
  predictor/rotating/rotating_predictor.cpp
  predictor/rotating/block_norm_bound.cpp
  integrator/integrator.cpp
  integrator/euler_integrator.cpp
  integrator/metzler_exponential.cpp
  integrator/guaranteed_integrator.cpp
  prediction.cpp
  prediction_subdivision.cpp
  prediction_rotating.cpp
  prediction_intersect.cpp
  two_state/coordinate_error_2.cpp
  two_state/fixed_basis_runner.cpp
  two_state/affine_model_runner.cpp
  numerical_checks.cpp
  numerics/step_memo.cpp
  examples.cpp
  io/json_messages.cpp
  io/model_reader.cpp
  io/prediction_writer.cpp
  io/transform_writer.cpp
  io/svg_plot.cpp
  io/atomic_file.cpp
  certificate/csdp_solver.cpp
  certificate/theorem1_lmi.cpp
  certificate/theorem1_certificate.cpp
  certificate/certification_diagnosis.cpp
  certificate/certification_writer.cpp
  validation/exact_trajectory.cpp
  validation/random_systems.cpp
  validation/validate.cpp
)
add_library(lpvbox::lpvbox ALIAS lpvbox)
target_include_directories(lpvbox PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(lpvbox PUBLIC cxx_std_20)
target_link_libraries(lpvbox PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
# Theorem 1's SDP (certificate/): CSDP stays private; its version is only reported.
target_link_libraries(lpvbox PRIVATE CSDP::CSDP)
set_source_files_properties(certificate/csdp_solver.cpp PROPERTIES
                            COMPILE_DEFINITIONS "LPVBOX_CSDP_VERSION=\"${CSDP_VERSION}\"")
# A static lpvbox needs CSDP at the consumer's link time: lpvboxConfig.cmake calls this module.
install(FILES ${PROJECT_SOURCE_DIR}/cmake/FindCSDP.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lpvbox)
set_target_properties(lpvbox PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# The static library is linked into the Python module (python/), a shared object.
set_target_properties(lpvbox PROPERTIES POSITION_INDEPENDENT_CODE ON)
lpvbox_set_warnings(lpvbox)
configure_file(${PROJECT_SOURCE_DIR}/include/lpvbox/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/lpvbox/version.hpp @ONLY)
target_include_directories(lpvbox PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)

add_subdirectory(highway)
