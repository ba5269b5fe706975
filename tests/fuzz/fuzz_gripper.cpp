// libFuzzer target: the gripper description parser (parse_gripper, docs/gripper.md), YAML
// syntax through yaml-cpp and the validation of every kind.
#include "fuzz_check.hpp"
#include "graspmap/gripper_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace graspmap;
  const std::string source = "fuzz.yaml";
  const std::string text(fuzz::bytes_of(data, size));
  fuzz::expect_result_or_error(
      source, [&] { return parse_gripper(text, source); },
      [](const GripperModel& g) {
        FUZZ_CHECK(g.fingers.size() >= 2 && g.fingers.size() <= 16);
        FUZZ_CHECK(!g.name.empty());
        FUZZ_CHECK(std::isfinite(g.tcp_offset));
        FUZZ_CHECK(g.palm.size.allFinite() && (g.palm.size.array() > 0).all());
        for (const Finger& f : g.fingers) {
          FUZZ_CHECK(f.pad_center.allFinite());
          FUZZ_CHECK(std::abs(f.closing.norm() - 1.0) < 1e-9);
          FUZZ_CHECK(std::abs(f.closing.z()) == 0.0);
          FUZZ_CHECK(f.travel > 0 && f.pad_width > 0 && f.pad_height > 0 && f.pad_thickness > 0 &&
                     f.length > 0 && f.link_width > 0);
        }
      });
  return 0;
}
