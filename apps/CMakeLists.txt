# The CLI. Everything that prints, parses options or writes reports lives here, as two libraries
# so that the tests can call it directly: graspmap_reports, the report writers and the progress
# bar (which the unit tests use), and graspmap_cli, the commands (which the CLI tests use).
add_library(graspmap_reports STATIC json_output.cpp progress_bar.cpp quality_report.cpp validation_report.cpp)
target_include_directories(graspmap_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspmap_reports PUBLIC graspmap::core graspmap::io graspmap::sensor graspmap::physics
                      fmt::fmt nlohmann_json::nlohmann_json)
graspmap_warnings(graspmap_reports)

add_library(graspmap_cli STATIC
  commands.cpp validate_command.cpp shipped_grippers.cpp parameter_flags.cpp number_checks.cpp
  plan_command.cpp plan_output.cpp plan_formats.cpp pose_option.cpp design_command.cpp view_command.cpp)
target_link_libraries(graspmap_cli PUBLIC graspmap_reports CLI11::CLI11)
graspmap_warnings(graspmap_cli)
# `mpirun -np N graspmap design` (docs/design.md, "Scale-out"): optional; without MPI the command
# runs in one process. MPI stays out of the libraries: only this front end links it.
option(GRASPMAP_MPI "Build graspmap design's MPI front end when MPI is found" ON)
if(GRASPMAP_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  target_sources(graspmap_cli PRIVATE design_ranks_mpi.cpp)
  target_link_libraries(graspmap_cli PRIVATE MPI::MPI_CXX)
  # Only MPI's C interface is used: not the deprecated C++ bindings' headers.
  target_compile_definitions(graspmap_cli PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  message(STATUS "graspmap design: MPI front end (${MPI_CXX_LIBRARIES})")
else()
  target_sources(graspmap_cli PRIVATE design_ranks_single.cpp)
  message(STATUS "graspmap design: no MPI found, one process (apt-get install libopenmpi-dev openmpi-bin)")
endif()
if(MPI_CXX_FOUND)
  set(GRASPMAP_HAS_MPI ON PARENT_SCOPE)
else()
  set(GRASPMAP_HAS_MPI OFF PARENT_SCOPE)
endif()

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
