# The CLI. Everything that prints, parses options or writes reports lives here; graspmap_cli is
# the same code as a library so that the tests can call the report writers directly.
add_library(graspmap_cli STATIC
  commands.cpp json_output.cpp progress_bar.cpp quality_report.cpp validate_command.cpp validation_report.cpp
  shipped_grippers.cpp parameter_flags.cpp number_checks.cpp plan_command.cpp plan_output.cpp plan_formats.cpp pose_option.cpp
  design_command.cpp)
target_include_directories(graspmap_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspmap_cli PUBLIC graspmap::core graspmap::io graspmap::sensor graspmap::physics
                      fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11)
graspmap_warnings(graspmap_cli)

add_executable(graspmap main.cpp)
target_link_libraries(graspmap PRIVATE graspmap_cli)
graspmap_warnings(graspmap)
# build/graspmap, with the shipped grippers where the installed layout has them relative to the
# binary (build/share/graspmap/grippers; installed: PREFIX/bin/../share/graspmap/grippers).
set_target_properties(graspmap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_custom_target(graspmap_grippers ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/grippers
          ${PROJECT_BINARY_DIR}/share/graspmap/grippers
  COMMENT "Copying the shipped grippers")
add_dependencies(graspmap graspmap_grippers)
