# cmake --install BUILD --prefix PREFIX: headers, the component libraries with one export file
# each, graspmapConfig.cmake (find_package(graspmap COMPONENTS core io)), a version file, one
# pkg-config file per component, the CLI and the shipped grippers.
include(CMakePackageConfigHelpers)
set(GRASPMAP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/graspmap)

install(DIRECTORY include/graspmap DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT devel)
install(FILES ${PROJECT_BINARY_DIR}/include/graspmap/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/graspmap COMPONENT devel)
foreach(component IN LISTS GRASPMAP_COMPONENTS)
  install(TARGETS graspmap_${component} EXPORT graspmap-${component}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT graspmap-${component}-targets NAMESPACE graspmap:: DESTINATION ${GRASPMAP_CMAKE_DIR})
endforeach()

configure_package_config_file(cmake/graspmapConfig.cmake.in ${PROJECT_BINARY_DIR}/graspmapConfig.cmake
                              INSTALL_DESTINATION ${GRASPMAP_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/graspmapConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/graspmapConfig.cmake ${PROJECT_BINARY_DIR}/graspmapConfigVersion.cmake
        DESTINATION ${GRASPMAP_CMAKE_DIR})

# pkg-config: graspmap-core, graspmap-io, graspmap-sensor, graspmap-physics, and graspmap (all).
# The libraries' own dependencies go to Libs.private (static linking: pkg-config --static).
set(GRASPMAP_PC_core_REQUIRES "eigen3")
set(GRASPMAP_PC_core_PRIVATE "-ltbb -lqhull_r")
set(GRASPMAP_PC_io_REQUIRES "graspmap-core = ${PROJECT_VERSION}")
list(GET HDF5_C_LIBRARIES 0 _hdf5_library)
get_filename_component(_hdf5_dir ${_hdf5_library} DIRECTORY)
set(GRASPMAP_PC_io_PRIVATE "-lyaml-cpp -L${_hdf5_dir} -lhdf5")
set(GRASPMAP_PC_sensor_REQUIRES "graspmap-io = ${PROJECT_VERSION}")
set(GRASPMAP_PC_sensor_PRIVATE "-lembree3 -ltbb")
set(GRASPMAP_PC_physics_REQUIRES "graspmap-io = ${PROJECT_VERSION}")
set(GRASPMAP_PC_physics_PRIVATE "-lmujoco -lqhull_r -ltbb -lfmt")
foreach(component IN LISTS GRASPMAP_COMPONENTS)
  set(PC_NAME graspmap-${component})
  set(PC_DESCRIPTION "graspmap ${component} component")
  set(PC_REQUIRES "${GRASPMAP_PC_${component}_REQUIRES}")
  set(PC_LIBS "-L\${libdir} -lgraspmap_${component}")
  set(PC_LIBS_PRIVATE "${GRASPMAP_PC_${component}_PRIVATE}")
  configure_file(cmake/graspmap.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/${PC_NAME}.pc @ONLY)
endforeach()
set(PC_NAME graspmap)
set(PC_DESCRIPTION "graspmap: graspability maps from point clouds (every component)")
list(TRANSFORM GRASPMAP_COMPONENTS PREPEND "graspmap-" OUTPUT_VARIABLE PC_REQUIRES)
list(JOIN PC_REQUIRES ", " PC_REQUIRES)
set(PC_LIBS "")
set(PC_LIBS_PRIVATE "")
configure_file(cmake/graspmap.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/graspmap.pc @ONLY)
install(DIRECTORY ${PROJECT_BINARY_DIR}/pkgconfig DESTINATION ${CMAKE_INSTALL_LIBDIR})

install(TARGETS graspmap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY grippers/ DESTINATION ${CMAKE_INSTALL_DATADIR}/graspmap/grippers FILES_MATCHING PATTERN "*.yaml")
