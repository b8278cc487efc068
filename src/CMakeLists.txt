# The library, layer by layer (docs/architecture.md):
# interval arithmetic -> model -> change of coordinates -> predictors -> integrators -> I/O.
add_library(lpvbox
  errors.cpp
  interval/interval_arithmetic.cpp
  model/uncertain_dynamics.cpp
  model/input_bounds.cpp
  model/lpv_system.cpp
  transform/metzler_split.cpp
  transform/metzler_transform.cpp
  predictor/input_term.cpp
  predictor/naive_predictor.cpp
  predictor/polytopic_predictor.cpp
  integrator/integrator.cpp
  integrator/euler_integrator.cpp
  integrator/metzler_exponential.cpp
  integrator/guaranteed_integrator.cpp
  subdivision.cpp
  prediction.cpp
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
  highway/road.cpp
  highway/vehicle_model.cpp
  highway/driver.cpp
  highway/neighbours.cpp
  highway/lane_change.cpp
  highway/ego_controller.cpp
  highway/scenario_reader.cpp
  highway/scenarios.cpp
  highway/simulation.cpp
  highway/containment.cpp
  highway/trajectories_writer.cpp
  highway/prediction_callback.cpp
  highway/lane_frames.cpp
  highway/run_model.cpp
  highway/longitudinal_model.cpp
  highway/lateral_lyapunov.cpp
  highway/lateral_model.cpp
  highway/vehicle_predictor.cpp
  highway/traffic_predictor.cpp
  highway/robust_planner.cpp
  highway/episode_metrics.cpp
  highway/scene_layout.cpp highway/scene_svg.cpp highway/scene_png.cpp highway/viewer_html.cpp
)
add_library(lpvbox::lpvbox ALIAS lpvbox)
target_include_directories(lpvbox PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(lpvbox PUBLIC cxx_std_20)
target_link_libraries(lpvbox PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
# Theorem 1's SDP (certificate/): CSDP stays private; its version is only reported.
target_link_libraries(lpvbox PRIVATE CSDP::CSDP)
# scene.png of `lpvbox highway` (libpng, private; lpvboxConfig.cmake finds it for a static lpvbox).
target_link_libraries(lpvbox PRIVATE PNG::PNG)
lpvbox_embed_text(lpvbox highway/viewer_template.html lpvbox::highway::detail kViewerTemplate)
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
