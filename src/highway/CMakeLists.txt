# The highway application (docs/architecture.md, "Highway application"), a library of its own on
# top of the core. Its parts, each using only the ones before it:
#   traffic -> prediction -> planning -> episode -> output
add_library(lpvbox_highway
  traffic/road.cpp
  traffic/vehicle_model.cpp
  traffic/driver.cpp
  traffic/neighbours.cpp
  traffic/lane_change.cpp
  traffic/ego_controller.cpp
  traffic/scenario_reader.cpp
  traffic/scenarios.cpp
  traffic/traffic_families.cpp
  prediction/lane_frames.cpp
  prediction/model_run.cpp
  prediction/lateral_piece_cache.cpp
  prediction/prediction_workspace.cpp
  prediction/longitudinal_model.cpp
  prediction/lateral_lyapunov.cpp
  prediction/bicycle_remainder.cpp
  prediction/lateral_model.cpp
  prediction/bicycle_period.cpp
  prediction/traffic_setup.cpp
  prediction/vehicle_predictor.cpp
  prediction/traffic_predictor.cpp
  prediction/scenario_prediction_options.cpp
  planning/robust_planner.cpp
  episode/simulation.cpp
  episode/prediction_callback.cpp
  episode/containment.cpp
  episode/episode_metrics.cpp
  output/trajectories_writer.cpp
  output/scene_layout.cpp
  output/scene_svg.cpp
  output/scene_png.cpp
  output/viewer_html.cpp
)
add_library(lpvbox::highway ALIAS lpvbox_highway)
set_target_properties(lpvbox_highway PROPERTIES EXPORT_NAME highway)
target_link_libraries(lpvbox_highway PUBLIC lpvbox::lpvbox PRIVATE nlohmann_json::nlohmann_json)
# scene.png (libpng, private: only the highway package needs it, lpvboxConfig.cmake finds it for
# the component `highway` of a static build).
target_link_libraries(lpvbox_highway PRIVATE PNG::PNG)
lpvbox_embed_text(lpvbox_highway output/viewer_template.html lpvbox::highway::detail kViewerTemplate)
set_target_properties(lpvbox_highway PROPERTIES VERSION ${PROJECT_VERSION}
                                                SOVERSION ${PROJECT_VERSION_MAJOR}
                                                POSITION_INDEPENDENT_CODE ON)
lpvbox_set_warnings(lpvbox_highway)
