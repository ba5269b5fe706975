// Report pages' frame and the 3D view section (html_page.hpp).
#include "report/html_page.hpp"

#include <string_view>

#include "graspmap/html.hpp"
#include "graspmap/map_view.hpp"

namespace graspmap {

namespace detail {
std::string_view viewer_bundle();  // generated: web/build.mjs or cmake/viewer_bundle.cmake
}

const char* const kNoViewerMessage =
    "this build of graspmap has no 3D viewer (it was built without node/npm and web/node_modules; "
    "run `npm ci` in web/ and rebuild, docs/viewer.md)";

bool viewer_available() { return !detail::viewer_bundle().empty(); }

std::string html_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

namespace report {

namespace {

const char* kStyle = R"css(
body { font-family: sans-serif; margin: 1.5em; color: #222; max-width: 1200px; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.6em; } h3 { font-size: 1em; }
table { border-collapse: collapse; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
th.l, td.l { text-align: left; }
.note { background: #fff4d6; border: 1px solid #e0c060; padding: 0.5em 0.8em; }
.multiples { display: flex; flex-wrap: wrap; gap: 6px; }
.legend span { display: inline-block; margin-right: 1em; font-size: 0.85em; }
.legend i { display: inline-block; width: 0.9em; height: 0.9em; margin-right: 0.3em; vertical-align: middle; }
#graspmap-view .gm-frame { border: 1px solid #ccc; }
#graspmap-view canvas { width: 100%; height: 560px; display: block; }
#graspmap-view select { margin: 0 0.5em 0.5em 0; }
.gm-caption { font-size: 0.85em; color: #444; }
)css";

/// JSON text safe inside <script>: "</" written as "<\/" (the same JSON string).
std::string script_json(const nlohmann::json& data) {
  const std::string text = data.dump();
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

}  // namespace

std::string page_start(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + html_escape(title) +
         "</title>\n<style>" + kStyle + "</style></head><body>\n";
}

std::string page_end() { return "</body></html>\n"; }

std::string viewer_section(const nlohmann::json& data) {
  if (!viewer_available())
    return "<p class=\"note\" id=\"graspmap-no-viewer\">No 3D view: " + html_escape(kNoViewerMessage) +
           ".</p>\n";
  std::string h =
      "<div id=\"graspmap-view\">\n<select class=\"gm-design\" aria-label=\"design\"></select>"
      "<select class=\"gm-object\" aria-label=\"object\"></select>\n<div "
      "class=\"gm-frame\"><canvas></canvas></div>\n"
      "<p class=\"gm-caption\"></p>\n<p class=\"legend\"><span><i "
      "style=\"background:hsl(0,85%,45%)\"></i>grade "
      "0</span><span><i style=\"background:hsl(60,85%,45%)\"></i>0.5</span><span><i "
      "style=\"background:hsl(120,85%,45%)\"></i>1</span><span>drag: rotate, wheel: zoom, right drag: "
      "pan</span></p>\n</div>\n";
  h += "<script type=\"application/json\" id=\"graspmap-view-data\">" + script_json(data) + "</script>\n";
  h += "<script>";
  h += detail::viewer_bundle();
  h += "</script>\n";
  return h;
}

}  // namespace report
}  // namespace graspmap
