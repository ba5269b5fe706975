#pragma once
// Text helpers for the HTML pages graspmap writes (validate's report.html, design's report.html,
// `graspmap view`; graspmap::io).
#include <string>
#include <string_view>

namespace graspmap {

/// `s` with &, <, > and " replaced by their entities: safe in element text and quoted attributes.
std::string html_escape(std::string_view s);

}  // namespace graspmap
