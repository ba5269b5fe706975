// libFuzzer target: the reader of PCD clouds (ascii, binary, binary_compressed), in memory (io::parse_pcd).
#include "fuzz_check.hpp"
#include "io/file_formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace graspmap;
  const std::string source = "fuzz.pcd";
  fuzz::expect_result_or_error(
      source, [&] { return io::parse_pcd(fuzz::bytes_of(data, size), source); }, fuzz::check_cloud);
  return 0;
}
