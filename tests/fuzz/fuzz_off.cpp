// libFuzzer target: the reader of OFF meshes, in memory (io::parse_off).
#include "fuzz_check.hpp"
#include "io/file_formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace graspmap;
  const std::string source = "fuzz.off";
  fuzz::expect_result_or_error(
      source, [&] { return io::parse_off(fuzz::bytes_of(data, size), source); }, fuzz::check_mesh);
  return 0;
}
