find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

# Unit and property tests, mirroring src/.
add_executable(lpvbox_tests
  interval/test_interval_arithmetic.cpp
  interval/test_rounding.cpp
  model/test_uncertain_dynamics.cpp
  model/test_input_bounds.cpp
  model/test_lpv_system.cpp
  transform/test_metzler_transform.cpp
  transform/test_rotating_frame.cpp
  predictor/test_input_term.cpp
  predictor/test_naive_predictor.cpp
  predictor/test_polytopic_predictor.cpp
  predictor/test_subdivision.cpp
  predictor/test_rotating_predictor.cpp
  integrator/test_euler_integrator.cpp
  integrator/test_metzler_exponential.cpp
  integrator/test_guaranteed_integrator.cpp
  numerics/test_format_number.cpp
  numerics/test_step_memo.cpp  # src/numerics/step_memo.hpp (internal)
  test_prediction.cpp
  test_prediction_subdivision.cpp
  test_prediction_rotating.cpp
  test_prediction_intersect.cpp
  test_extreme_models.cpp  # issue 24 (tests/support/extreme_models.hpp)
  test_shared_memo.cpp  # src/shared_memo.hpp (internal)
  test_message_names.cpp
  io/test_model_reader.cpp
  io/test_prediction_writer.cpp
  io/test_svg_plot.cpp
  io/test_atomic_file.cpp
  certificate/test_csdp_solver.cpp
  certificate/test_theorem1_lmi.cpp
  certificate/test_certify.cpp
  python_twins/test_python_twins.cpp  # twins of python/tests/test_twins.py
  validation/test_exact_trajectory.cpp
  validation/test_random_systems.cpp
  validation/test_validate.cpp
)
target_link_libraries(lpvbox_tests PRIVATE lpvbox::lpvbox GTest::gtest_main GTest::gmock
                                           rapidcheck rapidcheck_gtest nlohmann_json::nlohmann_json)
target_compile_definitions(lpvbox_tests PRIVATE LPVBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(lpvbox_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # internal headers under test
lpvbox_set_warnings(lpvbox_tests)
gtest_discover_tests(lpvbox_tests DISCOVERY_TIMEOUT 60)

# The highway application (src/highway/), its parts in the same sub-folders.
add_executable(lpvbox_highway_tests
  highway/traffic/test_vehicle_model.cpp
  highway/traffic/test_driver.cpp
  highway/traffic/test_lane_change.cpp
  highway/traffic/test_scenario_reader.cpp
  highway/traffic/test_traffic_families.cpp
  highway/prediction/test_lateral_lyapunov.cpp
  highway/prediction/test_model_run.cpp
  highway/prediction/test_prediction_workspace.cpp
  highway/prediction/test_vehicle_predictor.cpp
  highway/prediction/test_lane_modes.cpp
  highway/prediction/test_bicycle_remainder.cpp
  highway/prediction/test_highway_cache.cpp
  highway/prediction/test_rounded_intervals.cpp
  highway/prediction/test_traffic_setup.cpp
  highway/prediction/test_traffic_predictor.cpp
  highway/prediction/test_bicycle_period.cpp
  highway/planning/test_robust_planner.cpp
  highway/planning/test_planner_scenarios.cpp
  highway/episode/test_simulation.cpp
  highway/episode/test_containment.cpp
  highway/episode/test_prediction_callback.cpp
  highway/episode/test_bicycle_containment.cpp
  highway/episode/test_episode_metrics.cpp
  highway/output/test_scene_picture.cpp
  highway/output/test_trajectories_writer.cpp
  python_twins/test_highway_twins.cpp  # twins of python/tests/test_highway_twins.py (issue 21)
)
target_link_libraries(lpvbox_highway_tests PRIVATE lpvbox::highway GTest::gtest_main GTest::gmock
                                                   rapidcheck rapidcheck_gtest
                                                   nlohmann_json::nlohmann_json)
target_link_libraries(lpvbox_highway_tests PRIVATE PNG::PNG)  # decodes scene.png (test_scene_picture)
target_compile_definitions(lpvbox_highway_tests PRIVATE LPVBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(lpvbox_highway_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
lpvbox_set_warnings(lpvbox_highway_tests)
gtest_discover_tests(lpvbox_highway_tests DISCOVERY_TIMEOUT 60)

# The include arrows of docs/architecture.md (core never includes the highway; its parts point
# downwards only).
add_test(NAME highway_layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/highway/check_layering.sh
         ${PROJECT_SOURCE_DIR})

# viewer.html of `lpvbox highway` in headless Chromium (skipped only when /usr/bin/chromium is absent).
add_executable(lpvbox_render_scene highway/output/render_scene.cpp)
target_link_libraries(lpvbox_render_scene PRIVATE lpvbox::highway nlohmann_json::nlohmann_json)
lpvbox_set_warnings(lpvbox_render_scene)
add_test(NAME viewer_chromium COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/highway/output/test_viewer_chromium.sh
         $<TARGET_FILE:lpvbox_render_scene> ${CMAKE_CURRENT_SOURCE_DIR}/highway/data/scene_fixture.json
         ${CMAKE_CURRENT_BINARY_DIR}/viewer-chromium-work)
set_tests_properties(viewer_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)

# No allocation inside a step (interposes malloc, so not under sanitizers).
if(NOT LPVBOX_SANITIZE)
  add_executable(lpvbox_allocation_tests test_no_allocation.cpp)
  target_link_libraries(lpvbox_allocation_tests PRIVATE lpvbox::lpvbox GTest::gtest_main)
  target_include_directories(lpvbox_allocation_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the memos
  lpvbox_set_warnings(lpvbox_allocation_tests)
  gtest_discover_tests(lpvbox_allocation_tests DISCOVERY_TIMEOUT 60)
endif()

# The command line: exit codes, messages and outputs of spec/cli.md.
if(LPVBOX_BUILD_APPS)
  add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh
           $<TARGET_FILE:lpvbox_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-work)
  add_test(NAME cli_subdivision COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_subdivision_cli.sh
           $<TARGET_FILE:lpvbox_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-subdivision-work)
  add_test(NAME cli_validate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_validate_cli.sh
           $<TARGET_FILE:lpvbox_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-validate-work)
  add_test(NAME cli_highway COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_highway_cli.sh
           $<TARGET_FILE:lpvbox_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-highway-work)
endif()

# find_package(lpvbox) from an installed copy, by a consumer project configured, built and run.
if(NOT LPVBOX_SANITIZE)
  add_test(NAME packaging_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/test_consumer.sh
           ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/packaging
           ${CMAKE_CURRENT_BINARY_DIR}/packaging-work)
endif()
