# The library, one component per dependency line (docs/layout.md). Sources are listed in pipeline
# order, folder by folder; private headers live beside them, public ones in include/graspmap/.

# graspmap_component(NAME SOURCES...): a library target graspmap_NAME, exported as graspmap::NAME.
function(graspmap_component name)
  add_library(graspmap_${name} ${ARGN})
  add_library(graspmap::${name} ALIAS graspmap_${name})
  set_target_properties(graspmap_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME graspmap_${name}
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_include_directories(graspmap_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  graspmap_warnings(graspmap_${name})
endfunction()

# core: clouds in memory, object model, gripper, contact simulation, measures, maps, queries.
graspmap_component(core
  common/messages.cpp
  common/progress.cpp
  geometry/point_index.cpp geometry/point_grid.cpp geometry/downsample.cpp geometry/normals.cpp
  geometry/make_cloud.cpp geometry/segmentation.cpp geometry/mesh_sampling.cpp geometry/object_model.cpp
  geometry/prepare_object.cpp geometry/support.cpp geometry/convex_solid.cpp geometry/cloud_checks.cpp
  gripper/gripper.cpp gripper/gripper_geometry.cpp
  grasp/grasp_simulation.cpp grasp/scene_collision.cpp grasp/wrench.cpp grasp/nearest_facet.cpp
  grasp/geometric_measures.cpp grasp/grade.cpp grasp/stability.cpp
  map/grid.cpp map/so3_grid.cpp map/orientation_neighbours.cpp map/observation.cpp map/cell_evaluator.cpp map/surface_scan.cpp
  map/map_builder.cpp map/map_params.cpp map/queries.cpp
  plan/planner.cpp plan/grasp_selection.cpp plan/grasp_formats.cpp plan/map_query.cpp plan/pose_evaluator.cpp
  plan/pose_regions.cpp plan/unobserved_space.cpp
  physics/physics_params.cpp)
target_include_directories(graspmap_core PRIVATE ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(graspmap_core PUBLIC Eigen3::Eigen PRIVATE TBB::tbb Qhull::qhull_r)

# io: file formats (clouds, meshes, gripper and weight YAML, HDF5 maps), atomic writes, hashes;
# design studies (design files, the batch of maps and its summary: files in, files out).
graspmap_component(io
  io/io_util.cpp io/lzf.cpp io/cloud_pcd.cpp io/cloud_ply.cpp io/cloud_text.cpp io/mesh_obj.cpp
  io/mesh_off.cpp io/mesh_stl.cpp io/cloud_read.cpp io/pcd_write.cpp io/object_input.cpp
  io/yaml_fields.cpp io/gripper_yaml.cpp io/gripper_file.cpp io/grade_weights_yaml.cpp io/input_file.cpp io/output_policy.cpp
  io/atomic_file.cpp io/file_hash.cpp io/map_names.cpp io/map_write.cpp io/map_read.cpp io/map_reader.cpp
  io/map_checks.cpp
  design/design_yaml.cpp design/design_metrics.cpp design/design_batch.cpp design/design_summary.cpp
  report/html_page.cpp report/svg_charts.cpp report/view_data.cpp report/map_view.cpp report/design_report.cpp
  ${GRASPMAP_VIEWER_CPP})
# HDF5 by its library paths, not FindHDF5's targets: a consumer then needs no find_package(HDF5),
# which would require the C language in its project.
target_include_directories(graspmap_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(graspmap_io PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(graspmap_io PUBLIC graspmap_core PRIVATE yaml-cpp ${HDF5_C_LIBRARIES})
# The report pages (src/report) use nlohmann/json and fmt by their headers only (fmt header-only):
# nothing more for a consumer of graspmap::io to find or link.
get_target_property(_json_include nlohmann_json::nlohmann_json INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(_fmt_include fmt::fmt INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(graspmap_io SYSTEM PRIVATE ${_json_include} ${_fmt_include})
target_compile_definitions(graspmap_io PRIVATE FMT_HEADER_ONLY)
if(TARGET graspmap_viewer_bundle)  # cmake/viewer_bundle.cmake: the generated source's step
  add_dependencies(graspmap_io graspmap_viewer_bundle)
endif()

# sensor: simulated depth views (Embree 3).
graspmap_component(sensor sensor/sensor_noise.cpp sensor/sensor_scan.cpp)
target_link_libraries(graspmap_sensor PUBLIC graspmap_core graspmap_io PRIVATE embree TBB::tbb)

# physics: MuJoCo grasp trials, trial selection, running and statistics (graspmap validate), the
# physics success of design studies. (PhysicsParams' field table is in core: design files name it.)
graspmap_component(physics
  physics/physics_overlap.cpp physics/physics_geometry.cpp
  physics/physics_decompose.cpp
  physics/physics_mjcf.cpp physics/physics_trial.cpp
  validation/validation_select.cpp validation/validation_physics.cpp validation/validation_run.cpp
  validation/validation_stats.cpp validation/validation_geometry.cpp design/design_physics.cpp)
target_link_libraries(graspmap_physics PUBLIC graspmap_core graspmap_io
                      PRIVATE mujoco::mujoco Qhull::qhull_r TBB::tbb fmt::fmt nlohmann_json::nlohmann_json)

set(GRASPMAP_COMPONENTS core io sensor physics PARENT_SCOPE)
