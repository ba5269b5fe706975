find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB GRASPMAP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(graspmap_tests ${GRASPMAP_TEST_SOURCES})
target_include_directories(graspmap_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(graspmap_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(graspmap_tests PRIVATE graspmap_lib GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(graspmap_tests PRIVATE
  GRASPMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GRASPMAP_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data"
  GRASPMAP_CLI="$<TARGET_FILE:graspmap>")
add_dependencies(graspmap_tests graspmap)
gtest_discover_tests(graspmap_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Python-side checks (independent implementation of the wrench conventions, h5py reader).
find_program(SYSTEM_PYTHON3 /usr/bin/python3)
if(SYSTEM_PYTHON3)
  add_test(NAME python_checks
           COMMAND ${SYSTEM_PYTHON3} -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(python_checks PROPERTIES ENVIRONMENT "GRASPMAP_CLI=$<TARGET_FILE:graspmap>")
endif()
