// libFuzzer target: the reader of STL meshes (ascii and binary), in memory (io::parse_stl).
#include "fuzz_check.hpp"
#include "io/file_formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace graspmap;
  const std::string source = "fuzz.stl";
  fuzz::expect_result_or_error(
      source, [&] { return io::parse_stl(fuzz::bytes_of(data, size), source); }, fuzz::check_mesh);
  return 0;
}
