#pragma once
// graspmap::Error — the one exception type the library throws for bad input or runtime failure.
// Its message is one line that names the file and/or field and the problem, e.g.
//   "cloud.pcd: header field POINTS: expected a non-negative integer, got 'abc'".
#include <stdexcept>
#include <string>

namespace graspmap {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown when the caller asked to stop (a progress callback returned false).
class Cancelled : public Error {
 public:
  using Error::Error;
};

}  // namespace graspmap
