// libFuzzer target: the PLY reader (ascii, binary little and big endian), as a cloud and as a
// mesh, and the header check that tells them apart (io::parse_ply_cloud, io::parse_ply_mesh,
// io::ply_text_has_faces).
#include "fuzz_check.hpp"
#include "io/file_formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace graspmap;
  const std::string source = "fuzz.ply";
  const std::string_view bytes = fuzz::bytes_of(data, size);
  fuzz::expect_result_or_error(
      source, [&] { return io::parse_ply_cloud(bytes, source); }, fuzz::check_cloud);
  fuzz::expect_result_or_error(
      source, [&] { return io::parse_ply_mesh(bytes, source); }, fuzz::check_mesh);
  (void)io::ply_text_has_faces(bytes, source);  // never throws
  return 0;
}
