# The Python module `graspmap` (pybind11), for the interpreter named by Python3_EXECUTABLE
# (Debian's /usr/bin/python3). Built into build/python/ (scripts/setup.sh puts that folder on
# /usr/bin/python3's path with a .pth file); installed into GRASPMAP_PYTHON_INSTALL_DIR.
# docs/python.md.
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "graspmap: the Python module is not built: pybind11 or the Python 3 headers were not "
                  "found (Debian: apt-get install pybind11-dev python3-dev; or -DGRASPMAP_BUILD_PYTHON=OFF)")
  return()
endif()

set(GRASPMAP_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the Python module, relative to the prefix (or absolute)")

pybind11_add_module(graspmap_python MODULE NO_EXTRAS module.cpp bind_params.cpp bind_inputs.cpp bind_maps.cpp bind_building.cpp
  bind_planning.cpp bind_regions.cpp bind_design.cpp bind_report.cpp
  bind_simulation.cpp)
set_target_properties(graspmap_python PROPERTIES OUTPUT_NAME graspmap
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(graspmap_python PRIVATE graspmap::core graspmap::io graspmap::sensor graspmap::physics)
graspmap_warnings(graspmap_python)

# The shipped grippers, relative to the module: build/python -> build/share/graspmap/grippers, and
# the installed layout's PREFIX/<install dir> -> PREFIX/share/graspmap/grippers.
if(IS_ABSOLUTE "${GRASPMAP_PYTHON_INSTALL_DIR}")
  set(_py_dir "${GRASPMAP_PYTHON_INSTALL_DIR}")
else()
  set(_py_dir "${CMAKE_INSTALL_PREFIX}/${GRASPMAP_PYTHON_INSTALL_DIR}")
endif()
file(RELATIVE_PATH _installed_grippers "${_py_dir}" "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/graspmap/grippers")
target_compile_definitions(graspmap_python PRIVATE GRASPMAP_PYTHON_BUILD_GRIPPERS="../share/graspmap/grippers"
                           GRASPMAP_PYTHON_INSTALLED_GRIPPERS="${_installed_grippers}")
if(TARGET graspmap_grippers)
  add_dependencies(graspmap_python graspmap_grippers)
endif()
if(BUILD_SHARED_LIBS)  # find the component libraries from the installed module
  file(RELATIVE_PATH _libdir "${_py_dir}" "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(graspmap_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_libdir}")
endif()

install(TARGETS graspmap_python LIBRARY DESTINATION ${GRASPMAP_PYTHON_INSTALL_DIR} COMPONENT python)
