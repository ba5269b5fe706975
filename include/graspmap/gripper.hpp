#pragma once
// Step 3: the constant gripper model, read from a validated YAML file (docs/gripper.md).
// Wrist frame: origin at the palm centre, z = approach (palm -> object), x = closing direction
// of finger 1. Every gripper kind (parallel, radial, custom) is turned into the same list of
// fingers, so the contact simulation knows one model only.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace graspmap {

/// An axis-aligned box in a local frame: centre and full side lengths.
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

/// One finger in the wrist frame, in its OPEN position.
/// Finger-local frame: u = closing direction, w = wrist z (pad height axis), v = w x u (pad width).
/// The pad is a box of width (v) x height (w) x thickness (u) whose contact face is the face at +u.
/// The link is a box of link_width (v) x thickness (u), flush with the pad's back, from the palm
/// face (z = 0) up to the pad's lower edge. docs/gripper.md derives every field from the YAML.
struct Finger {
  Eigen::Vector3d pad_center;  ///< centre of the pad's contact face, open position (wrist frame)
  Eigen::Vector3d closing;     ///< unit closing direction u, orthogonal to wrist z
  double travel = 0;           ///< how far the pad can move along `closing` (m)
  double pad_width = 0;        ///< along v (m)
  double pad_height = 0;       ///< along w = wrist z (m)
  double pad_thickness = 0;    ///< along u (m)
  double length = 0;           ///< finger length from palm face to fingertip along z (m)
  double link_width = 0;       ///< width of the finger's link (the part between palm and pad);
                               ///< the loader always sets it (default: pad_width)
};

enum class Closing { Symmetric, Independent };

class GripperModel {
 public:
  std::string name;
  std::string kind;                        ///< "parallel", "radial" or "custom"
  Closing closing = Closing::Independent;  ///< parallel default: Symmetric; radial: Independent
  std::vector<Finger> fingers;
  Box palm;               ///< palm box in the wrist frame (occupies z <= 0 at the palm face)
  double tcp_offset = 0;  ///< tool centre point along +z (m)
  /// The real gripper's drive, from its data sheet (docs/gripper.md); optional in the YAML.
  std::optional<double> force;        ///< grip force: normal force of each pad on a held object (N)
  std::optional<double> close_speed;  ///< free closing speed of each finger (m/s)
  std::string yaml_text;              ///< the file's text, stored in maps

  /// Largest distance from the wrist origin to any point of the palm or an open finger's swept
  /// volume: the grid around an object is grown by this much. Exactly: the farthest corner of the
  /// palm box and of each finger's pad and link boxes extended along u over [-thickness, travel].
  double reach() const;
};

}  // namespace graspmap
