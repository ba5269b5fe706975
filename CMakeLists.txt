cmake_minimum_required(VERSION 3.20)
project(graspmap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static libraries go into the Python module too
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)     # for clang-tidy (scripts/tidy.sh)
include(GNUInstallDirs)

option(BUILD_SHARED_LIBS "Build the components as shared libraries" OFF)
option(GRASPMAP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRASPMAP_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GRASPMAP_BUILD_PYTHON "Build the Python module (pybind11, for Debian's /usr/bin/python3)" ON)
option(GRASPMAP_SANITIZE "Build with ASan/UBSan" OFF)
option(GRASPMAP_FUZZ "Build the libFuzzer targets (clang only)" OFF)

if(GRASPMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The fuzz build (docs/development.md): everything instrumented for libFuzzer's coverage and
# checked by ASan/UBSan, and the fuzz targets of tests/fuzz, which link libFuzzer's main. The
# programs and tests still build (scripts/ci_sanitizers.sh runs the unit tests of such a build).
if(GRASPMAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GRASPMAP_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings on every target of the project.
function(graspmap_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

# Dependencies, by component (docs/layout.md): core, io, sensor, physics, then the programs.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Qhull REQUIRED)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(embree 3 REQUIRED)
find_package(mujoco REQUIRED)  # 2.2.2
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/graspmap/version.hpp @ONLY)
include(cmake/viewer_bundle.cmake)  # the 3D viewer's script, from web/ (docs/viewer.md)
add_subdirectory(src)
target_include_directories(graspmap_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
add_subdirectory(apps)
if(GRASPMAP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(GRASPMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRASPMAP_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
# The OMPL example (examples/ompl_goal_region), only where OMPL is installed (Debian libompl-dev).
option(GRASPMAP_BUILD_EXAMPLES "Build the examples whose dependencies are found (OMPL)" ON)
if(GRASPMAP_BUILD_EXAMPLES AND NOT GRASPMAP_FUZZ)
  find_package(ompl QUIET)
  if(ompl_FOUND OR OMPL_FOUND)
    add_subdirectory(examples/ompl_goal_region)
  else()
    message(STATUS "graspmap: OMPL not found (Debian: libompl-dev): examples/ompl_goal_region is not built")
  endif()
endif()
if(GRASPMAP_BUILD_PYTHON AND EXISTS ${PROJECT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

include(cmake/install.cmake)
