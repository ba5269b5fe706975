find_package(GTest REQUIRED)
include(GoogleTest)
# Three executables so that ctest can pick by label: `ctest -L unit` runs the fast library tests,
# `-L cli` the ones that run build/graspmap, `-L data` the maps of the YCB scans in ../shared.
set(GRASPMAP_UNIT_TESTS
  planner_test.cpp unobserved_test.cpp plan_map_test.cpp plan_all_test.cpp pose_regions_test.cpp grasp_formats_test.cpp so3_grid_test.cpp cloud_io_test.cpp preprocess_test.cpp object_model_test.cpp gripper_test.cpp
  simulation_test.cpp wrench_test.cpp nearest_facet_test.cpp measures_test.cpp quality_test.cpp acceptance_test.cpp
  map_builder_test.cpp map_io_test.cpp queries_test.cpp sensor_test.cpp physics_test.cpp
  physics_table_test.cpp box_raster_test.cpp physics_pieces_test.cpp gripper_drive_test.cpp validation_test.cpp
  support_test.cpp map_params_test.cpp hardening_files_test.cpp map_validation_test.cpp
  hardening_clouds_test.cpp progress_test.cpp progress_bar_test.cpp design_test.cpp design_batch_test.cpp
  design_physics_test.cpp
  report_test.cpp)
set(GRASPMAP_CLI_TESTS cli_test.cpp validation_cli_test.cpp reference_map_test.cpp observation_test.cpp
  hardening_files_cli_test.cpp progress_cli_test.cpp design_cli_test.cpp view_cli_test.cpp)
set(GRASPMAP_DATA_TESTS ycb_maps_test.cpp)

function(graspmap_test_program name label)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(${name} SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  # The unit tests need only the report writers (and so the sanitizer build skips the commands).
  if(label STREQUAL "unit")
    target_link_libraries(${name} PRIVATE graspmap_reports)
  else()
    target_link_libraries(${name} PRIVATE graspmap_cli)
  endif()
  target_link_libraries(${name} PRIVATE ${HDF5_C_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    GRASPMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRASPMAP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    GRASPMAP_CLI="$<TARGET_FILE:graspmap>")
  graspmap_warnings(${name})
  if(NOT label STREQUAL "unit")  # the unit tests do not run build/graspmap
    add_dependencies(${name} graspmap)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${label})
endfunction()
graspmap_test_program(graspmap_unit_tests unit ${GRASPMAP_UNIT_TESTS})
graspmap_test_program(graspmap_cli_tests cli ${GRASPMAP_CLI_TESTS})
graspmap_test_program(graspmap_data_tests data ${GRASPMAP_DATA_TESTS})
# `mpirun -np 2 graspmap design` (label mpi; skipped with a message without MPI or mpirun).
graspmap_test_program(graspmap_mpi_tests mpi design_mpi_test.cpp)
target_compile_definitions(graspmap_mpi_tests PRIVATE GRASPMAP_HAS_MPI=$<BOOL:${GRASPMAP_HAS_MPI}>)

# Python-side checks (independent implementation of the wrench conventions, h5py reader) and the
# Python module's tests (tests/python/test_bindings.py: the module in build/python, which they
# require when it was configured, GRASPMAP_PYTHON_MODULE=1, and skip otherwise).
find_program(SYSTEM_PYTHON3 /usr/bin/python3)
if(SYSTEM_PYTHON3)
  add_test(NAME python_checks
           COMMAND ${SYSTEM_PYTHON3} -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(python_checks PROPERTIES
    ENVIRONMENT "GRASPMAP_CLI=$<TARGET_FILE:graspmap>;PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRASPMAP_PYTHON_MODULE=$<TARGET_EXISTS:graspmap_python>"
    LABELS cli TIMEOUT 600)
  # The bad-input sweep (issue 14): hundreds of bad inputs, each one error line and exit 1 or 2.
  add_test(NAME bad_input_sweep
           COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/hardening/sweep.py --cli $<TARGET_FILE:graspmap>)
  set_tests_properties(bad_input_sweep PROPERTIES LABELS cli TIMEOUT 900)
endif()

# The installed package, used from a project outside the tree (CMake and pkg-config).
add_test(NAME installed_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.sh ${PROJECT_BINARY_DIR})
set_tests_properties(installed_package PROPERTIES LABELS install TIMEOUT 300)

# The report and the viewer in Debian's headless chromium (docs/viewer.md, "Tests"): skipped with
# a message when chromium, node, web/node_modules or the viewer bundle is absent.
if(SYSTEM_PYTHON3)
  add_test(NAME browser_pages
           COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.py --cli $<TARGET_FILE:graspmap>)
  set_tests_properties(browser_pages PROPERTIES LABELS browser TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
