// Evaluation of one map cell: the grasp at the cell's canonical pose and its measures.
#include "graspmap/map_builder.hpp"
#include "graspmap/so3_grid.hpp"

namespace graspmap {

CellEvaluator::CellEvaluator(const ObjectModel& object, const GripperModel& gripper,
                             const GridSpec& grid, const MapParams& params)
    : object_(object), grid_(grid), params_(params),
      simulator_(object, gripper, params.simulation),
      orientations_(hopf_grid(grid.orientation_count)) {
  rotations_.reserve(orientations_.size());
  for (const auto& q : orientations_) rotations_.push_back(q.toRotationMatrix());
}

CellEvaluator::~CellEvaluator() = default;

bool CellEvaluator::evaluate(std::int64_t cell_id, SimulationWorkspace& workspace,
                             GraspResult& grasp, MapCell& cell, bool& collision_free) const {
  const int orientation = int(cell_id % grid_.orientation_count);
  const std::int64_t voxel = cell_id / grid_.orientation_count;
  Eigen::Isometry3d object_from_wrist = Eigen::Isometry3d::Identity();
  object_from_wrist.linear() = rotations_[orientation];
  object_from_wrist.translation() = grid_.voxel_center(voxel);
  simulator_.simulate(object_from_wrist, workspace, grasp);
  collision_free = grasp.status != GraspStatus::Collision;
  if (grasp.status != GraspStatus::Grasp) return false;

  const GripperModel& gripper = simulator_.gripper();
  thread_local std::vector<FingerPatch> patches;  // reused: no allocation per cell
  std::size_t used = 0;
  cell.finger_support.assign(grasp.fingers.size(), 0);
  cell.finger_travel.assign(grasp.fingers.size(), 0.f);
  for (std::size_t f = 0; f < grasp.fingers.size(); ++f) {
    const FingerContact& contact = grasp.fingers[f];
    cell.finger_travel[f] = float(contact.travel);
    if (!contact.touching) continue;
    cell.finger_support[f] = int(contact.patch.size());
    const Finger& finger = gripper.fingers[f];
    if (used == patches.size()) patches.emplace_back();
    FingerPatch& patch = patches[used++];
    patch.points.clear();
    patch.normals.clear();
    patch.force_direction = rotations_[orientation] * finger.closing.normalized();
    patch.pad_area = finger.pad_width * finger.pad_height;
    patch.points.reserve(contact.patch.size());
    patch.normals.reserve(contact.patch.size());
    for (int i : contact.patch) {
      patch.points.push_back(object_.points()[i]);
      patch.normals.push_back(-object_.normals()[i]);  // stored normals point outward
    }
  }
  patches.resize(used);
  ObjectContext context;
  context.radius = object_.radius();
  context.spacing = object_.spacing();
  cell.cell_id = cell_id;
  cell.position = object_from_wrist.translation();
  cell.rotation = orientations_[orientation];
  cell.measures = evaluate_measures(patches, context, params_.measures, params_.weights);
  return true;
}

}  // namespace graspmap
