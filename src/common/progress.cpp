#include "graspmap/progress.hpp"

namespace graspmap {

std::string_view progress_stage_name(ProgressStage stage) {
  switch (stage) {
    case ProgressStage::Reading:
      return "reading";
    case ProgressStage::Segmentation:
      return "segmentation";
    case ProgressStage::Clustering:
      return "clustering";
    case ProgressStage::Normals:
      return "normals";
    case ProgressStage::Model:
      return "object model";
    case ProgressStage::Setup:
      return "map setup";
    case ProgressStage::Candidates:
      return "candidates";
    case ProgressStage::Evaluation:
      return "evaluation";
    case ProgressStage::Writing:
      return "writing";
    case ProgressStage::PhysicsTrials:
      return "physics trials";
    case ProgressStage::Batch:
      return "design maps";
  }
  return "unknown";
}

std::string_view progress_unit(ProgressStage stage) {
  switch (stage) {
    case ProgressStage::Reading:
    case ProgressStage::Writing:
      return "bytes";
    case ProgressStage::Segmentation:
      return "iterations";
    case ProgressStage::Clustering:
    case ProgressStage::Normals:
      return "points";
    case ProgressStage::Model:
    case ProgressStage::Setup:
      return "steps";
    case ProgressStage::Candidates:
      return "orientations";
    case ProgressStage::Evaluation:
      return "cells";
    case ProgressStage::PhysicsTrials:
      return "trials";
    case ProgressStage::Batch:
      return "maps";
  }
  return "";
}

}  // namespace graspmap
