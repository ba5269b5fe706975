#pragma once
// The frame of graspmap's report pages (private): head and style, the 3D view's section with
// its data and the inlined viewer script (docs/viewer.md), the end.
#include <nlohmann/json.hpp>
#include <string>

namespace graspmap::report {

/// "<!DOCTYPE html>...<body>" with the title and the pages' style sheet.
std::string page_start(const std::string& title);
/// "</body></html>".
std::string page_end();

/// The 3D view: a canvas, design and object selectors (hidden with one scene), a caption, the
/// data as JSON (id graspmap-view-data) and the viewer script. Without the bundle
/// (!viewer_available()): a visible note instead.
std::string viewer_section(const nlohmann::json& data);

}  // namespace graspmap::report
