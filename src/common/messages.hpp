#pragma once
// One-line error messages shared by every stage (private to the library).
#include <string>
#include <string_view>

namespace graspmap::detail {

/// Throws graspmap::Error("<file>: <what>"), or Error("<what>") when `file` is empty.
[[noreturn]] void fail(const std::string& file, const std::string& what);

/// The token quoted for a message: 'abc', control characters escaped, long tokens shortened.
std::string quote(std::string_view token);

}  // namespace graspmap::detail
