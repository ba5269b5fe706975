# A project outside graspmap's tree that uses the installed package: core and io only, so its
# link line must not name MuJoCo or Embree (tests/consumer/check.sh checks that).
cmake_minimum_required(VERSION 3.20)
project(graspmap_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(graspmap 0.1 REQUIRED COMPONENTS core io)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE graspmap::core graspmap::io)
