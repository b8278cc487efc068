add_executable(lpvbox_cli
  lpvbox/main.cpp
  lpvbox/predict_command.cpp
  lpvbox/transform_command.cpp
  lpvbox/demo_command.cpp
  lpvbox/certify_command.cpp
  lpvbox/validate_command.cpp
  lpvbox/highway_command.cpp
  lpvbox/plots.cpp
  lpvbox/prediction_flags.cpp
  lpvbox/flag_names.cpp
)
set_target_properties(lpvbox_cli PROPERTIES OUTPUT_NAME lpvbox)
target_link_libraries(lpvbox_cli PRIVATE lpvbox::lpvbox lpvbox::highway CLI11::CLI11 nlohmann_json::nlohmann_json)
lpvbox_set_warnings(lpvbox_cli)
install(TARGETS lpvbox_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
