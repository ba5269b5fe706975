// Observed vs unobserved space of single-view clouds (observation.hpp, docs/observation.md):
// the depth buffer's classification, the per-cell finger flags of a map against an independent
// geometric oracle, determinism, HDF5 storage, and the CLI (info, best --observed-only).
#include <gtest/gtest.h>

#if __has_include(<hdf5.h>)
#include <hdf5.h>
#else
#include <hdf5/serial/hdf5.h>  // Debian keeps the serial headers here
#endif

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analytic_shapes.hpp"
#include "cli_runner.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/gripper_io.hpp"
#include "graspmap/map.hpp"
#include "graspmap/map_builder.hpp"
#include "graspmap/map_io.hpp"
#include "graspmap/observation.hpp"
#include "graspmap/queries.hpp"
#include "graspmap/sensor.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using test::CliRun;
using test::lines;
using test::run_cli;
using test::slurp;
using test::write_xyz;

using test::TempDir;

// ------------------------------------------------------------------------------------------
// The observation model on its own
// ------------------------------------------------------------------------------------------

/// A 0.1 m square of points in the plane x = 0 on a 2.5 mm grid, minus the points for which
/// `skip` is true.
template <class Skip>
std::vector<Eigen::Vector3d> plane_points(const Skip& skip) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      const Eigen::Vector3d p(0, 0.0025 * i, 0.0025 * j);
      if (!skip(p)) pts.push_back(p);
    }
  return pts;
}

TEST(ObservationModel, ClassifiesFrontSurfaceBehindAndOutside) {
  const auto pts = plane_points([](const Eigen::Vector3d&) { return false; });
  const Eigen::Vector3d vp(0.5, 0, 0);
  const ObservationModel model(pts, vp, 0.0025, 0.1);
  EXPECT_NEAR(model.tolerance(), 0.0075, 1e-12);  // 3 x spacing
  EXPECT_NEAR(model.axis().x(), -1, 1e-12);
  EXPECT_EQ(model.classify({0.2, 0.01, -0.02}), Visibility::Free);      // between sensor and plane
  EXPECT_EQ(model.classify({0.003, 0.01, 0.01}), Visibility::Surface);  // on it, within tolerance
  EXPECT_EQ(model.classify({-0.005, 0.01, 0.01}), Visibility::Surface);
  EXPECT_EQ(model.classify({-0.02, 0.01, 0.01}), Visibility::Behind);  // in its shadow
  EXPECT_EQ(model.classify({-0.3, 0.0, 0.0}), Visibility::Behind);
  // Beside the plane, behind it: the sensor saw past the plane's edge.
  EXPECT_EQ(model.classify({-0.05, 0.12, 0.0}), Visibility::Free);
  // Far beyond the extent (0.05 m half side + 0.1 m margin at 0.5 m), or behind the sensor.
  EXPECT_EQ(model.classify({0.0, 0.3, 0.0}), Visibility::OutsideView);
  EXPECT_EQ(model.classify({0.7, 0.0, 0.0}), Visibility::OutsideView);
  EXPECT_TRUE(model.unobserved({-0.02, 0.01, 0.01}));
  EXPECT_TRUE(model.unobserved({0.0, 0.3, 0.0}));
  EXPECT_FALSE(model.unobserved({0.2, 0.0, 0.0}));
  EXPECT_FALSE(model.unobserved({0.0, 0.01, 0.0}));

  // A smaller field-of-view margin: the same side point is now outside the observed extent.
  const ObservationModel narrow(pts, vp, 0.0025, 0.02);
  EXPECT_EQ(narrow.classify({-0.05, 0.12, 0.0}), Visibility::OutsideView);
  EXPECT_EQ(narrow.classify({-0.05, 0.065, 0.0}), Visibility::Free);  // crosses x = 0 at y = 0.059
}

TEST(ObservationModel, SmallGapsAreClosedLargeHolesSeeThrough) {
  // One missing point (a dropped pixel) is bridged by the dilation; a 40 mm hole is not.
  const auto gap = plane_points([](const Eigen::Vector3d& p) { return p.norm() < 1e-9; });
  const auto hole = plane_points([](const Eigen::Vector3d& p) { return p.norm() < 0.02; });
  const Eigen::Vector3d vp(0.5, 0, 0), behind_centre(-0.03, 0, 0);
  EXPECT_EQ(ObservationModel(gap, vp, 0.0025, 0.1).classify(behind_centre), Visibility::Behind);
  EXPECT_EQ(ObservationModel(hole, vp, 0.0025, 0.1).classify(behind_centre), Visibility::Free);
  ObservationParams no_dilation;
  no_dilation.dilation = 0;
  no_dilation.bin_factor = 0.5;  // bins smaller than the spacing: the gap is a hole
  EXPECT_EQ(ObservationModel(gap, vp, 0.0025, 0.1, no_dilation).classify(behind_centre), Visibility::Free);
}

TEST(ObservationModel, BadInputIsRefused) {
  const auto pts = plane_points([](const Eigen::Vector3d&) { return false; });
  EXPECT_GRASPMAP_ERROR(ObservationModel(pts, Eigen::Vector3d(0, 0, 0), 0.0025, 0.1), "viewpoint coincides");
  EXPECT_GRASPMAP_ERROR(ObservationModel(pts, Eigen::Vector3d(NAN, 0, 0), 0.0025, 0.1), "not finite");
  ObservationParams bad;
  bad.face_points = 1;
  EXPECT_GRASPMAP_ERROR(ObservationModel(pts, Eigen::Vector3d(1, 0, 0), 0.0025, 0.1, bad), "face_points");
}

// ------------------------------------------------------------------------------------------
// Flags of a map of a box seen from +x, against a geometric oracle
// ------------------------------------------------------------------------------------------

// Box of 40 x 50 x 60 mm centred at the input origin, turned 45 degrees about z; the sensor at
// (0.6, 0, 0) sees two of its faces (the box's +x and -y faces) at 45 degrees of incidence, the
// front edge at x = 0.032 and the side edges at x = +-0.0035. Its back half is hidden.
const Eigen::Vector3d kBoxSize(0.04, 0.05, 0.06);
const Eigen::Vector3d kViewpoint(0.6, 0, 0);
const Eigen::Matrix3d kBoxRotation = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();

Cloud turned_box_cloud() {
  Cloud cloud = test::box_cloud(kBoxSize, 0.0025);
  for (auto& p : cloud.points) p = kBoxRotation * p;
  for (auto& n : cloud.normals) n = kBoxRotation * n;
  return cloud;
}

Cloud visible_box_cloud() {
  const Cloud full = turned_box_cloud();
  Cloud view;
  for (std::size_t i = 0; i < full.points.size(); ++i)
    if (full.normals[i].dot(kViewpoint - full.points[i]) > 0) {
      view.points.push_back(full.points[i]);
      view.normals.push_back(full.normals[i]);
    }
  view.viewpoint = kViewpoint;
  view.source = "box-view";
  return view;
}

// Range at which the ray from the viewpoint toward q (input frame) enters the box grown by
// `grow` on every side (negative: shrunk), or infinity when it misses (slab method).
double entry_range(const Eigen::Vector3d& q, double grow) {
  const Eigen::Vector3d o = kBoxRotation.transpose() * kViewpoint;
  const Eigen::Vector3d d = kBoxRotation.transpose() * (q - kViewpoint).normalized();
  const Eigen::Vector3d h = (kBoxSize / 2).array() + grow;
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (std::abs(o[a]) > h[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    const double ta = (-h[a] - o[a]) / d[a], tb = (h[a] - o[a]) / d[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  return t0 <= t1 && t0 > 0 ? t0 : std::numeric_limits<double>::infinity();
}

// Deep in the box's shadow: the ray to q enters the box 5 mm inside its outline, and q lies
// more than 20 mm beyond the seen surface (tolerance 7.5 mm plus the range spread of a bin on a
// face at 45 degrees). Certainly unobserved.
bool in_shadow(const Eigen::Vector3d& q) {
  return std::isfinite(entry_range(q, -0.005)) && (q - kViewpoint).norm() > entry_range(q, 0) + 0.02;
}

// Certainly observed: well inside the field of view, and either nearer than where the ray
// enters the box grown by 9 mm (in front of everything seen, or past the box's outline: a bin
// and its dilation reach at most 7.2 mm past it), or at most 2 mm beyond the seen surface
// (resting on it: the tolerance is 7.5 mm).
bool clearly_observed(const Eigen::Vector3d& q) {
  if (!std::isfinite(entry_range(q, 0.08))) return false;
  const double range = (q - kViewpoint).norm();
  const double surface = entry_range(q, 0);
  return range < entry_range(q, 0.009) || (std::isfinite(surface) && range < surface + 0.002);
}

struct PadSweep {
  Eigen::Vector3d origin, u, v, w;  // input frame
  double half_width = 0, half_height = 0;
  Eigen::Vector3d at(double s, double a, double b) const { return origin + s * u + a * v + b * w; }
};

PadSweep pad_sweep(const Eigen::Isometry3d& input_from_wrist, const Finger& f) {
  PadSweep p;
  p.origin = input_from_wrist * f.pad_center;
  p.u = input_from_wrist.linear() * f.closing.normalized();
  p.w = input_from_wrist.linear().col(2);
  p.v = p.w.cross(p.u);
  p.half_width = f.pad_width / 2;
  p.half_height = f.pad_height / 2;
  return p;
}

class ObservationBoxView : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    gripper_ = new GripperModel(test::parallel_gripper());
    object_ = new ObjectModel(visible_box_cloud());
    map_ = new GraspMap(build_map(*object_, *gripper_, params(2)));
  }
  static void TearDownTestSuite() {
    delete map_;
    delete object_;
    delete gripper_;
  }
  static MapParams params(int threads) {
    MapParams p;
    p.resolution = 0.005;
    p.orientations = 72;
    p.threads = threads;
    // Tolerate pads touching the faces (the pre-margin rule): more cells near the seen faces,
    // so that both kinds of cells below are plentiful.
    p.simulation.collision_margin = -0.001;
    return p;
  }
  static GripperModel* gripper_;
  static ObjectModel* object_;
  static GraspMap* map_;
};
GripperModel* ObservationBoxView::gripper_ = nullptr;
ObjectModel* ObservationBoxView::object_ = nullptr;
GraspMap* ObservationBoxView::map_ = nullptr;

TEST_F(ObservationBoxView, FlagsMatchTheGeometry) {
  const GraspMap& map = *map_;
  ASSERT_EQ(map.observation, Observation::SingleView);
  ASSERT_TRUE(map.viewpoint.has_value());
  EXPECT_LT((object_->input_from_object() * *map.viewpoint - kViewpoint).norm(), 1e-12);
  ASSERT_GT(map.cells.size(), 100u);
  double min_visible_x = 1;
  for (const auto& p : object_->points())
    min_visible_x = std::min(min_visible_x, (object_->input_from_object() * p).x());
  EXPECT_NEAR(min_visible_x, -0.0035355, 1e-6);
  // Literally behind the seen side: x below the lowest seen x by 12 mm, inside the outline.
  const auto behind_seen_side = [&](const Eigen::Vector3d& q) {
    return q.x() < min_visible_x - 0.012 && std::abs(q.y()) < 0.024 && std::abs(q.z()) < 0.025;
  };

  Eigen::Isometry3d input_from_object = object_->input_from_object();
  std::int64_t must_flag = 0, must_not = 0, flagged = 0, literal = 0;
  const GraspSimulator simulator(*object_, *gripper_, params(1).simulation);  // as the map was built
  SimulationWorkspace workspace;
  GraspResult grasp;
  for (const MapCell& cell : map.cells) {
    const Eigen::Isometry3d pose = input_from_object * object_from_wrist(cell);
    bool shadowed = false, clear = true, behind = false;
    simulator.simulate(object_from_wrist(cell), workspace, grasp);
    for (std::size_t f = 0; f < gripper_->fingers.size(); ++f) {
      const PadSweep pad = pad_sweep(pose, gripper_->fingers[f]);
      // Shadow test on the open pad's corners (sampled by any face grid): the finger starts
      // in unobserved space.
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector3d corner =
            pad.at(0, (c & 1 ? 1 : -1) * pad.half_width, (c & 2 ? 1 : -1) * pad.half_height);
        shadowed |= in_shadow(corner);
        behind |= behind_seen_side(corner);
      }
      // Clearance over the path relative to the object, up to the pad's own first contact
      // (before the symmetric jaws centre: the nearest point of its patch along the closing
      // direction) plus 0.5 mm, on a dense face grid.
      double length = 0.0005;
      if (grasp.fingers[f].touching) {
        double first = 1;
        for (int i : grasp.fingers[f].patch)
          first = std::min(first,
                           (input_from_object * object_->points()[std::size_t(i)] - pad.origin).dot(pad.u));
        length += std::max(0.0, first);
      } else {
        length += gripper_->fingers[f].travel;
      }
      for (double s = 0; s <= length + 1e-12 && clear; s += 0.001)
        for (int i = 0; i <= 6 && clear; ++i)
          for (int j = 0; j <= 6 && clear; ++j)
            clear =
                clearly_observed(pad.at(s, pad.half_width * (i / 3.0 - 1), pad.half_height * (j / 3.0 - 1)));
    }
    ASSERT_FALSE(shadowed && clear) << "oracle is inconsistent for cell " << cell.cell_id;
    flagged += cell.unobserved != 0;
    if (behind) {
      ++literal;
      EXPECT_NE(cell.unobserved, 0) << "cell " << cell.cell_id << ": a finger starts behind the seen side";
    }
    if (shadowed) {
      ++must_flag;
      EXPECT_NE(cell.unobserved, 0) << "cell " << cell.cell_id << ": a finger starts behind the seen face";
    }
    if (clear) {
      ++must_not;
      EXPECT_EQ(cell.unobserved, 0) << "cell " << cell.cell_id << ": every pad path stays in observed space";
    }
    EXPECT_EQ(cell.unobserved >> 2, 0) << "two fingers: bits 0 and 1 only";
  }
  // Both kinds of cells exist in this map, so both checks above did run.
  EXPECT_GT(must_flag, 50) << "flagged " << flagged << " of " << map.cells.size();
  EXPECT_GT(literal, 10);
  EXPECT_GT(must_not, 10) << "flagged " << flagged << " of " << map.cells.size();
  EXPECT_LT(flagged, std::int64_t(map.cells.size()));
  EXPECT_EQ(summarize(map, 0).cells_unobserved, flagged);
  EXPECT_EQ(map.parameters.count("observation_tolerance"), 1u);
}

TEST_F(ObservationBoxView, FingerFlagsNameTheFingerBehind) {
  // Top-down grasps across the box along x (finger 1 on the -x side closing +x), the wrist 40 mm
  // above the mid-height plane so that the pads (20 x 20 mm) are centred at z = 0.
  const ObservationModel model(object_->points(), *object_->viewpoint(), object_->spacing(), 0.1);
  const Eigen::Isometry3d object_from_input = object_->input_from_object().inverse();
  Eigen::Isometry3d pose = test::top_down_pose({0.01, 0, 0.04});
  // Finger 1 at x = -0.0325, behind the box; finger 2 at x = 0.0525, in front of it.
  EXPECT_EQ(model.finger_flags(*gripper_, object_from_input * pose, {0.0, 0.0}), 0b01);
  // Farther out along +x both pads are in front of the box: nothing unobserved.
  pose.translation().x() = 0.08;
  EXPECT_EQ(model.finger_flags(*gripper_, object_from_input * pose, {0.0, 0.0}), 0);
  // ... also when finger 2 (at x = 0.1225) closes onto the front edge (x = 0.0318) and rests on it.
  EXPECT_EQ(model.finger_flags(*gripper_, object_from_input * pose, {0.0, 0.1225 - 0.0318}), 0);
  // Run 30 mm on, through the seen faces into the box, its path is unobserved.
  EXPECT_EQ(model.finger_flags(*gripper_, object_from_input * pose, {0.0, 0.1225 - 0.0018}), 0b10);
}

TEST_F(ObservationBoxView, SameFlagsForOneAndTwoThreads) {
  const GraspMap one = build_map(*object_, *gripper_, params(1));
  ASSERT_EQ(one.cells.size(), map_->cells.size());
  for (std::size_t i = 0; i < one.cells.size(); ++i) {
    ASSERT_EQ(one.cells[i].cell_id, map_->cells[i].cell_id);
    ASSERT_EQ(one.cells[i].unobserved, map_->cells[i].unobserved) << "cell " << one.cells[i].cell_id;
  }
}

TEST_F(ObservationBoxView, FullModelHasNoFlags) {
  const ObjectModel full(turned_box_cloud());
  ASSERT_FALSE(full.viewpoint().has_value());
  MapParams coarse = params(2);
  coarse.resolution = 0.01;
  const GraspMap map = build_map(full, *gripper_, coarse);
  ASSERT_GT(map.cells.size(), 100u);
  EXPECT_EQ(map.observation, Observation::Complete);
  EXPECT_FALSE(map.viewpoint.has_value());
  EXPECT_EQ(map.parameters.count("observation_tolerance"), 0u);
  for (const MapCell& c : map.cells) ASSERT_EQ(c.unobserved, 0);

  // Switched off: a viewpoint but no flags, and the same cells as with them.
  MapParams off = params(2);
  off.observation.enabled = false;
  const GraspMap unflagged = build_map(*object_, *gripper_, off);
  EXPECT_EQ(unflagged.observation, Observation::NotComputed);
  ASSERT_EQ(unflagged.cells.size(), map_->cells.size());
  for (std::size_t i = 0; i < unflagged.cells.size(); ++i) {
    ASSERT_EQ(unflagged.cells[i].unobserved, 0);
    ASSERT_EQ(std::memcmp(unflagged.cells[i].measures.data(), map_->cells[i].measures.data(),
                          sizeof(double) * kMeasureCount),
              0);
  }
}

TEST_F(ObservationBoxView, HdfRoundTripAndOlderMaps) {
  TempDir dir;
  const std::string path = dir.file("view.h5");
  write_map(*map_, path);
  const GraspMap back = read_map(path);
  EXPECT_EQ(back.observation, Observation::SingleView);
  ASSERT_TRUE(back.viewpoint.has_value());
  EXPECT_EQ(*back.viewpoint, *map_->viewpoint);
  ASSERT_EQ(back.cells.size(), map_->cells.size());
  std::int64_t flagged = 0;
  for (std::size_t i = 0; i < back.cells.size(); ++i) {
    ASSERT_EQ(back.cells[i].unobserved, map_->cells[i].unobserved);
    flagged += back.cells[i].unobserved != 0;
  }
  ASSERT_GT(flagged, 0);

  // A map from before the flags: no dataset, no attributes. It reads, all cells observed (0).
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_GE(H5Ldelete(file, "/cells/unobserved", H5P_DEFAULT), 0);
  EXPECT_GE(H5Adelete(file, "observation"), 0);
  EXPECT_GE(H5Adelete(file, "viewpoint"), 0);
  H5Fclose(file);
  const GraspMap old = read_map(path);
  EXPECT_EQ(old.observation, Observation::Unknown);
  EXPECT_FALSE(old.viewpoint.has_value());
  ASSERT_EQ(old.cells.size(), map_->cells.size());
  for (const MapCell& c : old.cells) ASSERT_EQ(c.unobserved, 0);

  // Bits for fingers the gripper does not have are refused.
  GraspMap bad = *map_;
  bad.cells.front().unobserved = 0b100;
  EXPECT_GRASPMAP_ERROR(write_map(bad, dir.file("bad.h5")), "bad.h5", "unobserved bits");
}

TEST_F(ObservationBoxView, BestCellsCanSkipFlaggedCells) {
  const int all = int(map_->cells.size());
  CellFilter observed;
  observed.observed_only = true;
  const auto best = best_cells(*map_, all, observed);
  const auto flagged = summarize(*map_, 0).cells_unobserved;
  EXPECT_EQ(std::int64_t(best.size()), std::int64_t(all) - flagged);
  for (const MapCell* c : best) EXPECT_EQ(c->unobserved, 0);
  // The same order as the unfiltered ranking with the flagged cells removed.
  std::vector<const MapCell*> expected;
  for (const MapCell* c : best_cells(*map_, all))
    if (c->unobserved == 0) expected.push_back(c);
  EXPECT_EQ(best, expected);
  EXPECT_EQ(best_cells(*map_, 3, observed).size(), 3u);
}

// ------------------------------------------------------------------------------------------
// A simulated depth view of the tomato soup can, and the CLI
// ------------------------------------------------------------------------------------------

const std::string kCan = std::string(GRASPMAP_SOURCE_DIR) + "/examples/005_tomato_soup_can.obj";

TEST(ObservationScan, CanSeenFromPlusXHasFlaggedAndObservedCells) {
  const Mesh mesh = read_mesh(kCan);
  Eigen::AlignedBox3d bounds;
  for (const auto& v : mesh.vertices) bounds.extend(v);
  ScanOptions options;
  const DepthScan scan = scan_mesh(mesh, view_from_direction({1, 0, 0}, 0.6, bounds.center()), options);
  const ObjectModel object(finite_cloud(scan));
  ASSERT_TRUE(object.viewpoint().has_value());
  const GripperModel gripper = load_gripper(test::shipped_gripper("robotiq-2f85"));
  MapParams params;
  params.resolution = 0.01;
  const GraspMap map = build_map(object, gripper, params);
  ASSERT_EQ(map.observation, Observation::SingleView);
  ASSERT_GT(map.cells.size(), 200u);
  std::int64_t flagged = 0;
  for (const MapCell& c : map.cells) flagged += c.unobserved != 0;
  EXPECT_GT(flagged, std::int64_t(map.cells.size()) / 10);
  EXPECT_LT(flagged, std::int64_t(map.cells.size()) * 95 / 100);
  // The can stands along z (input frame). A finger whose open pad has a corner behind the can's
  // axis and inside its outline as seen from +x (6 mm margins) starts in space hidden by the
  // seen front half: its bit must be set.
  const Eigen::Vector3d lo = bounds.min(), hi = bounds.max(), centre = bounds.center();
  const double radius = 0.25 * ((hi - lo).x() + (hi - lo).y());
  const auto hidden = [&](const Eigen::Vector3d& q) {
    return q.x() < centre.x() - 0.005 && std::abs(q.y() - centre.y()) < radius - 0.006 &&
           q.z() > lo.z() + 0.006 && q.z() < hi.z() - 0.006;
  };
  std::int64_t hidden_fingers = 0;
  for (const MapCell& c : map.cells) {
    const Eigen::Isometry3d pose = object.input_from_object() * object_from_wrist(c);
    for (std::size_t f = 0; f < gripper.fingers.size(); ++f) {
      const PadSweep pad = pad_sweep(pose, gripper.fingers[f]);
      bool corner_hidden = false;
      for (int k = 0; k < 4; ++k)
        corner_hidden |=
            hidden(pad.at(0, (k & 1 ? 1 : -1) * pad.half_width, (k & 2 ? 1 : -1) * pad.half_height));
      if (!corner_hidden) continue;
      ++hidden_fingers;
      EXPECT_TRUE(c.unobserved & (1u << f)) << "cell " << c.cell_id << " finger " << f + 1;
    }
  }
  EXPECT_GT(hidden_fingers, 0);
}

TEST(ObservationCli, InfoAndBestObservedOnly) {
  TempDir dir;
  const std::string view = write_xyz(dir, "view.xyz", visible_box_cloud());
  const std::string full = write_xyz(dir, "full.xyz", turned_box_cloud());
  const std::string common = " --gripper " + test::shipped_gripper("robotiq-2f85") + " --resolution 0.01 -q";
  CliRun r = run_cli("compute " + view + " --viewpoint 0.6,0,0" + common + " -o " + dir.file("view.h5"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("unobserved: "), std::string::npos) << r.out;
  r = run_cli("compute " + full + common + " -o " + dir.file("full.h5"), dir);
  ASSERT_EQ(r.code, 0) << r.err;

  r = run_cli("info " + dir.file("view.h5") + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["observation"], "single_view");
  const long graspable = info["counts"]["cells_graspable"], flagged = info["cells_unobserved"];
  EXPECT_GT(flagged, 0);
  EXPECT_LT(flagged, graspable);
  r = run_cli("info " + dir.file("view.h5"), dir);
  EXPECT_NE(r.out.find("unobserved: " + std::to_string(flagged) + " of " + std::to_string(graspable)),
            std::string::npos)
      << r.out;

  r = run_cli("best " + dir.file("view.h5") + " -k 100000 --observed-only --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto best = nlohmann::json::parse(r.out);
  EXPECT_EQ(long(best["best"].size()), graspable - flagged);
  for (const auto& c : best["best"]) ASSERT_EQ(c["unobserved"], 0);
  r = run_cli("best " + dir.file("view.h5") + " -k 100000 --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  long seen_flagged = 0;
  const auto everything = nlohmann::json::parse(r.out);
  for (const auto& c : everything["best"]) seen_flagged += c["unobserved"].get<int>() != 0;
  EXPECT_EQ(seen_flagged, flagged);
  r = run_cli("best " + dir.file("view.h5") + " -k 5", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.find("  observed\n") != std::string::npos ||
              r.out.find("UNOBSERVED fingers") != std::string::npos)
      << r.out;

  r = run_cli("info " + dir.file("full.h5") + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto full_info = nlohmann::json::parse(r.out);
  EXPECT_EQ(full_info["observation"], "complete");
  EXPECT_EQ(full_info["cells_unobserved"], 0);
  r = run_cli("info " + dir.file("full.h5"), dir);
  EXPECT_NE(r.out.find("not computed: complete model"), std::string::npos) << r.out;
}

TEST(ObservationCli, ScanComputeFlagsSomeCells) {
  TempDir dir;
  CliRun r = run_cli("scan " + kCan + " --direction 1,0,0 --distance 0.6 -o " + dir.file("view.pcd"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_cli("compute " + dir.file("view.pcd") + " --resolution 0.01 -q --json -o " + dir.file("view.h5"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["observation"], "single_view");
  const long flagged = j["cells_unobserved"], graspable = j["counts"]["cells_graspable"];
  EXPECT_GT(flagged, 0);
  EXPECT_LT(flagged, graspable);
}

}  // namespace
}  // namespace graspmap
