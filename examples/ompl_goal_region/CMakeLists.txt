# examples/ompl_goal_region: a graspmap pose region as an OMPL GoalSampleableRegion (built only
# when OMPL is found: Debian libompl-dev). The ctest ompl_goal_region runs it on a synthetic scene.
# Debian's omplConfig.cmake lists Boost and ODE development libraries that libompl-dev does not
# install; libompl.so brings its own dependencies, so only the files that exist are linked.
set(GRASPMAP_OMPL_LIBRARIES "")
foreach(lib ${OMPL_LIBRARIES})
  if(IS_ABSOLUTE "${lib}" AND EXISTS "${lib}")
    list(APPEND GRASPMAP_OMPL_LIBRARIES "${lib}")
  endif()
endforeach()
add_executable(graspmap_ompl_goal_region main.cpp)
target_include_directories(graspmap_ompl_goal_region PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # plan_scenes.hpp
target_include_directories(graspmap_ompl_goal_region SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(graspmap_ompl_goal_region PRIVATE graspmap::core ${GRASPMAP_OMPL_LIBRARIES})
graspmap_warnings(graspmap_ompl_goal_region)
if(GRASPMAP_BUILD_TESTS)
  add_test(NAME ompl_goal_region COMMAND graspmap_ompl_goal_region)
  set_tests_properties(ompl_goal_region PROPERTIES LABELS example TIMEOUT 120)
endif()
