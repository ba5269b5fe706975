#pragma once
// Callbacks of the long-running stages (reading, segmentation, normals, candidates, evaluation,
// writing, physics trials): progress by stage with cancellation, and warnings about the input
// that do not stop the work.
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace graspmap {

/// The stages that report progress, in the order a `graspmap compute` run meets them. Each has
/// one unit of work (progress_unit).
enum class ProgressStage {
  Reading,       ///< parsing a cloud or mesh file (read_cloud, read_mesh): bytes
  Segmentation,  ///< the dominant plane's RANSAC (segment_object): iterations
  Clustering,    ///< Euclidean clustering of the points off the plane (segment_object): points
  Normals,       ///< normal estimation: points fitted, then points oriented (estimate_normals)
  Model,         ///< the object model: checks, frame, search index, spacing, noise (ObjectModel): steps
  Setup,       ///< the map's set-up: grid, simulator, mass and inertia, observation model (build_map): steps
  Candidates,  ///< the surface scan's candidate cells (build_map): orientations
  Evaluation,  ///< simulating and measuring cells (build_map): cells
  Writing,     ///< writing a map (write_map): bytes of cell data
  PhysicsTrials,  ///< validation trials (run_trials, run_validation): trials
  Batch,          ///< a design study's maps (run_design): maps
};

/// "reading", "segmentation", "clustering", "normals", "object model", "map setup", "candidates",
/// "evaluation", "writing", "physics trials", "design maps".
std::string_view progress_stage_name(ProgressStage stage);
/// The unit of done and total: "bytes", "iterations", "points", "steps", "orientations", "cells",
/// "trials", "maps".
std::string_view progress_unit(ProgressStage stage);

/// Called now and then with the stage, the work done in it and its total work; from any thread,
/// never concurrently. A stage that runs first reports (stage, 0, total), then a non-decreasing
/// `done`, and ends with (stage, total, total) unless it is cancelled or fails; stages follow one
/// another, never interleaved, and total stays the same within a stage. Reports come per block of
/// work (thousands of points, hundreds of cells), never per point.
/// Return false to cancel: the work stops at the next block and graspmap::Cancelled is thrown,
/// its message naming the stage ("normals cancelled").
using ProgressFn = std::function<bool(ProgressStage stage, std::int64_t done, std::int64_t total)>;

/// Receives a warning as soon as it arises: one line that names the source and the problem (the
/// same lines ObjectModel::warnings() keeps).
using WarningFn = std::function<void(const std::string& message)>;

}  // namespace graspmap
