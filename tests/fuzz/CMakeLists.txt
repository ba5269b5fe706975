# libFuzzer targets for the file readers and the map reader's checks (docs/development.md, scripts/fuzz.sh). Built only by a
# GRASPMAP_FUZZ build, whose libraries are compiled with -fsanitize=fuzzer-no-link,address,undefined.
set(GRASPMAP_FUZZ_TARGETS fuzz_pcd fuzz_ply fuzz_obj fuzz_stl fuzz_off fuzz_gripper fuzz_map)
foreach(name IN LISTS GRASPMAP_FUZZ_TARGETS)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE graspmap::io)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  graspmap_warnings(${name})
endforeach()
# fuzz_map edits a well-formed map with raw HDF5 calls, then reads it.
target_include_directories(fuzz_map SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(fuzz_map PRIVATE ${HDF5_C_LIBRARIES})
add_custom_target(graspmap_fuzz DEPENDS ${GRASPMAP_FUZZ_TARGETS})
