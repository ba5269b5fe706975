// Parsing and validation of gripper descriptions (docs/gripper.md). Every kind is turned into the
// one GripperModel the contact simulation knows: a palm box and a list of fingers.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "graspmap/error.hpp"
#include "graspmap/gripper.hpp"
#include "graspmap/gripper_io.hpp"
#include "yaml_fields.hpp"

namespace graspmap {

using namespace yaml_fields;

namespace {

constexpr double kDirectionTol = 1e-6;  // |z| of a normalised closing direction
constexpr double kOverlapTol = 1e-9;    // m: pads closer than this "touch" rather than overlap
constexpr int kMaxFingers = 16;         // the surface scan keeps one bit per finger

struct Pad {
  double width = 0, height = 0, thickness = 0;
};

Pad read_pad(const Reporter& rep, const Fields& parent, const std::string& key = "pad") {
  const Fields f(rep, parent.required(key), parent.join(key), {"width", "height", "thickness"});
  Pad p;
  p.width = f.length("width");
  p.height = f.length("height");
  p.thickness = f.length("thickness");
  return p;
}

Box read_palm(const Reporter& rep, const Fields& top) {
  const Fields f(rep, top.required("palm"), "palm", {"width", "depth", "height"});
  Box b;
  const double w = f.length("width"), d = f.length("depth"), h = f.length("height");
  b.size = Eigen::Vector3d(w, d, h);
  b.center = Eigen::Vector3d(0, 0, -0.5 * h);  // z in [-height, 0]: the palm face is z = 0
  return b;
}

Closing read_closing(const Reporter& rep, const Fields& top, Closing fallback) {
  const auto s = top.optional_string("closing");
  if (!s) return fallback;
  if (*s == "symmetric") return Closing::Symmetric;
  if (*s == "independent") return Closing::Independent;
  rep.field("closing", "expected 'symmetric' or 'independent', got '" + one_line(*s) + "'",
            top.required("closing"));
}

Eigen::Vector3d read_vector3(const Reporter& rep, const Fields& f, const std::string& key) {
  const YAML::Node& v = f.required(key);
  const std::string path = f.join(key);
  if (!v.IsSequence() || v.size() != 3)
    rep.field(path,
              "expected a list of 3 numbers [x, y, z], got " +
                  (v.IsSequence() ? "a list of " + std::to_string(v.size()) : describe(v)),
              v);
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = f.to_number(path + "[" + std::to_string(i) + "]", v[i]);
  return out;
}

/// Corners (x, y) of a pad's footprint, and its z range, with its contact face at `face`.
struct Footprint {
  Eigen::Vector2d corner[4];
  double z_lo = 0, z_hi = 0;
};

Footprint footprint(const Finger& f, const Eigen::Vector3d& face) {
  const Eigen::Vector2d u = f.closing.head<2>();
  const Eigen::Vector2d v(-u.y(), u.x());  // v = z x u
  const Eigen::Vector2d c = face.head<2>();
  Footprint p;
  int k = 0;
  for (double a : {-f.pad_thickness, 0.0})
    for (double b : {-0.5 * f.pad_width, 0.5 * f.pad_width}) p.corner[k++] = c + a * u + b * v;
  p.z_lo = face.z() - 0.5 * f.pad_height;
  p.z_hi = face.z() + 0.5 * f.pad_height;
  return p;
}

/// True if two pad boxes (vertical prisms over rectangles) share volume, beyond kOverlapTol.
bool pads_overlap(const Finger& a, const Eigen::Vector3d& face_a, const Finger& b,
                  const Eigen::Vector3d& face_b) {
  const Footprint pa = footprint(a, face_a), pb = footprint(b, face_b);
  if (std::min(pa.z_hi, pb.z_hi) - std::max(pa.z_lo, pb.z_lo) <= kOverlapTol) return false;
  // Separating axis test in the xy plane: the axes are the two rectangles' edge normals.
  for (const Finger* f : {&a, &b}) {
    const Eigen::Vector2d u = f->closing.head<2>();
    for (const Eigen::Vector2d& axis : {u, Eigen::Vector2d(-u.y(), u.x())}) {
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& c : pa.corner) amin = std::min(amin, axis.dot(c)), amax = std::max(amax, axis.dot(c));
      for (const auto& c : pb.corner) bmin = std::min(bmin, axis.dot(c)), bmax = std::max(bmax, axis.dot(c));
      if (std::min(amax, bmax) - std::max(amin, bmin) <= kOverlapTol) return false;
    }
  }
  return true;
}

/// Checks that no two pads overlap: open, closed, or on the way (all fingers moving together,
/// each over its own travel). `field` names what to fix in the message.
void check_pad_overlaps(const Reporter& rep, const std::vector<Finger>& fingers, const std::string& field,
                        const YAML::Node& at) {
  // Steps fine enough that pads cannot jump through each other between two samples.
  double max_travel = 0, min_thickness = 1e300;
  for (const Finger& f : fingers) {
    max_travel = std::max(max_travel, f.travel);
    min_thickness = std::min(min_thickness, f.pad_thickness);
  }
  const int steps = static_cast<int>(std::clamp(std::ceil(4 * max_travel / min_thickness), 1.0, 4096.0));
  std::vector<int> order = {0, steps};  // open, closed, then the positions in between
  for (int k = 1; k < steps; ++k) order.push_back(k);
  for (const int k : order) {
    const double s = static_cast<double>(k) / steps;
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      for (std::size_t j = i + 1; j < fingers.size(); ++j) {
        const Finger &a = fingers[i], &b = fingers[j];
        if (!pads_overlap(a, a.pad_center + s * a.travel * a.closing, b,
                          b.pad_center + s * b.travel * b.closing))
          continue;
        const std::string when =
            k == 0       ? "in the open position"
            : k == steps ? "in the closed position"
                         : "while closing (at " + std::to_string(100 * k / steps) + "% of their travel)";
        rep.field(field,
                  "the pads of fingers " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                      " overlap " + when,
                  at);
      }
    }
  }
}

Finger make_finger(const Eigen::Vector3d& face, const Eigen::Vector3d& closing, double travel, const Pad& pad,
                   double length, double link_width) {
  Finger f;
  f.pad_center = (face.array() + 0.0).matrix();  // + 0.0 turns -0 into 0 (cleaner output)
  f.closing = (closing.array() + 0.0).matrix();
  f.travel = travel;
  f.pad_width = pad.width;
  f.pad_height = pad.height;
  f.pad_thickness = pad.thickness;
  f.length = length;
  f.link_width = link_width;
  return f;
}

/// finger_length must leave room for the pad in front of the palm face.
double read_finger_length(const Reporter& rep, const Fields& f, const Pad& pad) {
  const double length = f.length("finger_length");
  if (length < pad.height)
    rep.field(f.join("finger_length"),
              "must be >= pad.height (" + format_number(pad.height) +
                  ") so that the pad lies in front of the palm face, got " + format_number(length),
              f.required("finger_length"));
  return length;
}

/// The finger fields the parallel and radial kinds share: pad, finger_length, link_width.
struct FingerShape {
  Pad pad;
  double length = 0;
  double link = 0;
};

FingerShape read_finger_shape(const Reporter& rep, const Fields& f) {
  FingerShape shape;
  shape.pad = read_pad(rep, f);
  shape.length = read_finger_length(rep, f, shape.pad);
  shape.link = f.optional_length("link_width").value_or(shape.pad.width);
  return shape;
}

const std::vector<std::string_view> kCommonKeys = {"name", "kind",  "tcp_offset",
                                                   "palm", "force", "close_speed"};

constexpr double kMaxForce = 10000.0;  // N: more is a unit mix-up (e.g. grams-force)
constexpr double kMaxSpeed = 2.0;      // m/s: more is a unit mix-up (mm/s for m/s)

/// An optional drive quantity (`force` in N, `close_speed` in m/s): finite, > 0, at most `max`.
std::optional<double> read_drive(const Reporter& rep, const Fields& top, const std::string& key, double max,
                                 const char* unit) {
  const auto v = top.optional_number(key);
  if (!v) return std::nullopt;
  if (!(*v > 0)) rep.field(key, "must be > 0, got " + format_number(*v), top.required(key));
  if (*v > max)
    rep.field(key, "must be <= " + format_number(max) + " " + unit + " (SI units), got " + format_number(*v),
              top.required(key));
  return v;
}
const std::vector<std::string_view> kParallelKeys = {"max_aperture",  "min_aperture", "pad",
                                                     "finger_length", "link_width",   "closing"};
const std::vector<std::string_view> kRadialKeys = {"finger_count",  "angles", "open_radius",
                                                   "closed_radius", "pad",    "finger_length",
                                                   "link_width",    "closing"};
const std::vector<std::string_view> kCustomKeys = {"fingers", "closing"};

std::vector<std::string_view> concat(const std::vector<std::string_view>& a,
                                     const std::vector<std::string_view>& b) {
  std::vector<std::string_view> out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

void parse_parallel(const Reporter& rep, const Fields& top, GripperModel& g) {
  const double max_ap = top.length("max_aperture");
  const double min_ap = top.optional_length("min_aperture", /*allow_zero=*/true).value_or(0.0);
  if (min_ap >= max_ap)
    rep.field("min_aperture",
              "must be < max_aperture (" + format_number(max_ap) + "), got " + format_number(min_ap),
              top.required("min_aperture"));
  const auto [pad, length, link] = read_finger_shape(rep, top);
  g.closing = read_closing(rep, top, Closing::Symmetric);

  const double z = length - 0.5 * pad.height;
  const double travel = 0.5 * (max_ap - min_ap);
  g.fingers.push_back(
      make_finger({-0.5 * max_ap, 0, z}, Eigen::Vector3d::UnitX(), travel, pad, length, link));
  g.fingers.push_back(
      make_finger({0.5 * max_ap, 0, z}, -Eigen::Vector3d::UnitX(), travel, pad, length, link));
  check_pad_overlaps(rep, g.fingers, "min_aperture", top.node());
}

void parse_radial(const Reporter& rep, const Fields& top, GripperModel& g) {
  const YAML::Node& count_node = top.required("finger_count");
  const double count_d = top.number("finger_count");
  if (count_d != std::floor(count_d))
    rep.field("finger_count", "expected an integer, got " + describe(count_node), count_node);
  if (count_d < 2 || count_d > kMaxFingers)
    rep.field("finger_count",
              "must be between 2 and " + std::to_string(kMaxFingers) + ", got " + format_number(count_d),
              count_node);
  const int n = static_cast<int>(count_d);

  std::vector<double> angles;
  if (top.has("angles")) {
    const YAML::Node& a = top.required("angles");
    if (!a.IsSequence()) rep.field("angles", "expected a list of angles (radians), got " + describe(a), a);
    if (static_cast<int>(a.size()) != n)
      rep.field("angles",
                "expected " + std::to_string(n) + " angles (one per finger, finger_count = " +
                    std::to_string(n) + "), got " + std::to_string(a.size()),
                a);
    for (std::size_t k = 0; k < a.size(); ++k)
      angles.push_back(top.to_number("angles[" + std::to_string(k) + "]", a[k]));
    if (angles[0] != 0.0)
      rep.field("angles[0]",
                "must be 0 (finger 1 closes along the wrist's +x axis by convention), got " +
                    format_number(angles[0]),
                a[0]);
  } else {
    for (int k = 0; k < n; ++k) angles.push_back(2 * std::numbers::pi * k / n);
  }

  const double open_r = top.length("open_radius");
  const double closed_r = top.length("closed_radius", /*allow_zero=*/true);
  if (closed_r >= open_r)
    rep.field("closed_radius",
              "must be < open_radius (" + format_number(open_r) + "), got " + format_number(closed_r),
              top.required("closed_radius"));
  const auto [pad, length, link] = read_finger_shape(rep, top);
  if (read_closing(rep, top, Closing::Independent) != Closing::Independent)
    rep.field("closing", "radial grippers close independently: expected 'independent', got 'symmetric'",
              top.required("closing"));
  g.closing = Closing::Independent;

  const double z = length - 0.5 * pad.height;
  for (double theta : angles) {
    const Eigen::Vector3d u(std::cos(theta), std::sin(theta), 0.0);
    g.fingers.push_back(make_finger(Eigen::Vector3d(-open_r * u.x(), -open_r * u.y(), z), u,
                                    open_r - closed_r, pad, length, link));
  }
  check_pad_overlaps(rep, g.fingers, top.has("angles") ? "angles" : "closed_radius",
                     top.has("angles") ? top.required("angles") : top.required("closed_radius"));
}

void parse_custom(const Reporter& rep, const Fields& top, GripperModel& g) {
  const YAML::Node& list = top.required("fingers");
  if (!list.IsSequence()) rep.field("fingers", "expected a list of fingers, got " + describe(list), list);
  if (list.size() < 2 || list.size() > static_cast<std::size_t>(kMaxFingers))
    rep.field("fingers",
              "expected between 2 and " + std::to_string(kMaxFingers) + " fingers, got " +
                  std::to_string(list.size()),
              list);
  g.closing = read_closing(rep, top, Closing::Independent);

  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "fingers[" + std::to_string(i) + "]";
    const Fields f(rep, list[i], path, {"base", "direction", "travel", "pad", "finger_length", "link_width"});
    const Eigen::Vector3d base = read_vector3(rep, f, "base");
    for (int k = 0; k < 3; ++k)
      if (std::abs(base[k]) > kMaxLength)
        rep.field(
            path + ".base",
            "coordinates must be within +-" + format_number(kMaxLength) + " m, got " + format_vector(base),
            f.required("base"));
    Eigen::Vector3d dir = read_vector3(rep, f, "direction");
    double norm = dir.norm();
    if (std::isinf(norm)) norm = dir.stableNorm();  // [1e200, 0, 0]: the squares overflow
    if (!(norm > 1e-12))
      rep.field(path + ".direction", "must be a non-zero vector, got " + format_vector(dir),
                f.required("direction"));
    dir /= norm;
    if (std::abs(dir.z()) > kDirectionTol)
      rep.field(
          path + ".direction",
          "must be orthogonal to the approach axis z (normalised z component " + format_number(dir.z()) + ")",
          f.required("direction"));
    dir.z() = 0.0;
    dir.normalize();
    if (i == 0 && (dir - Eigen::Vector3d::UnitX()).norm() > kDirectionTol)
      rep.field(path + ".direction",
                "finger 1 defines the wrist's x axis and must close along +x, got " + format_vector(dir),
                f.required("direction"));
    if (i == 0) dir = Eigen::Vector3d::UnitX();
    const double travel = f.length("travel");
    const Pad pad = read_pad(rep, f);
    if (base.z() - 0.5 * pad.height < -kOverlapTol)
      rep.field(path + ".base",
                "the pad's lower edge (base z - pad.height/2 = " +
                    format_number(base.z() - 0.5 * pad.height) + ") lies behind the palm face z = 0",
                f.required("base"));
    const double top_z = base.z() + 0.5 * pad.height;
    if (!(top_z > 0))  // only a pad thinner than kOverlapTol gets here: it lies inside the palm
      rep.field(path + ".base",
                "the pad's upper edge (base z + pad.height/2 = " + format_number(top_z) +
                    ") must lie in front of the palm face z = 0",
                f.required("base"));
    double length = top_z;
    if (auto given = f.optional_length("finger_length")) {
      if (*given < top_z - kOverlapTol)
        rep.field(path + ".finger_length",
                  "must be >= base z + pad.height/2 (" + format_number(top_z) +
                      ", the pad's upper edge), got " + format_number(*given),
                  f.required("finger_length"));
      length = *given;
    }
    const double link = f.optional_length("link_width").value_or(pad.width);
    g.fingers.push_back(make_finger(base, dir, travel, pad, length, link));
  }
  if (g.closing == Closing::Symmetric) {
    if (g.fingers.size() != 2 || g.fingers[0].closing.dot(g.fingers[1].closing) > -1 + kDirectionTol ||
        std::abs(g.fingers[0].travel - g.fingers[1].travel) > kOverlapTol)
      rep.field("closing", "'symmetric' needs exactly 2 opposed fingers with equal travel; use 'independent'",
                top.required("closing"));
  }
  check_pad_overlaps(rep, g.fingers, "fingers", list);
}

}  // namespace

GripperModel parse_gripper(const std::string& yaml_text, const std::string& source) {
  const Reporter rep(source, "gripper fields");
  const YAML::Node root = load_yaml(yaml_text, rep);
  if (!root.IsDefined() || root.IsNull()) rep.fail("empty gripper description (expected a map of fields)");
  if (!root.IsMap())
    rep.fail("expected a map of gripper fields at the top level, got " + describe(root), root);

  // The kind decides which keys are allowed, so read it first.
  const YAML::Node& const_root = root;
  const YAML::Node kind_node = const_root["kind"];
  if (!kind_node.IsDefined()) rep.fail("missing required field 'kind'", root);
  if (!kind_node.IsScalar()) rep.field("kind", "expected a string, got " + describe(kind_node), kind_node);
  const std::string& kind = kind_node.Scalar();
  const std::vector<std::string_view>* specific = nullptr;
  if (kind == "parallel")
    specific = &kParallelKeys;
  else if (kind == "radial")
    specific = &kRadialKeys;
  else if (kind == "custom")
    specific = &kCustomKeys;
  else
    rep.field("kind", "expected 'parallel', 'radial' or 'custom', got '" + one_line(kind) + "'", kind_node);

  const std::string hint = "(not a field of kind '" + kind + "')";
  const Fields top(rep, root, "", concat(kCommonKeys, *specific),
                   concat(kParallelKeys, concat(kRadialKeys, kCustomKeys)), hint);

  GripperModel g;
  g.kind = kind;
  g.name = top.string("name");
  if (g.name.empty()) rep.field("name", "must not be empty", top.required("name"));
  g.palm = read_palm(rep, top);
  if (kind == "parallel")
    parse_parallel(rep, top, g);
  else if (kind == "radial")
    parse_radial(rep, top, g);
  else
    parse_custom(rep, top, g);

  if (auto tcp = top.optional_length("tcp_offset", /*allow_zero=*/true)) {
    g.tcp_offset = *tcp;
  } else {  // default: the height of the pads' centres
    double z = 0;
    for (const Finger& f : g.fingers) z += f.pad_center.z();
    g.tcp_offset = z / static_cast<double>(g.fingers.size());
  }
  g.force = read_drive(rep, top, "force", kMaxForce, "N");
  g.close_speed = read_drive(rep, top, "close_speed", kMaxSpeed, "m/s");
  g.yaml_text = yaml_text;
  return g;
}

}  // namespace graspmap
