#pragma once
// The per-format readers behind read_cloud / read_mesh (src/io/cloud_read.cpp). Each throws
// graspmap::Error("<path>: <problem>"). Private to the library.
//
// read_X(path) reads the whole file and hands it to parse_X(bytes, source), which parses bytes
// in memory and names `source` in its messages, exactly as read_X names the path (the fuzz
// targets in tests/fuzz call parse_X directly). Both report ProgressStage::Reading (bytes parsed
// of the whole text) to `progress` and throw graspmap::Cancelled when it returns false.
#include <string>
#include <string_view>

#include "graspmap/cloud.hpp"
#include "graspmap/cloud_io.hpp"
#include "graspmap/progress.hpp"

namespace graspmap::io {

Cloud read_pcd(const std::string& path, const ProgressFn& progress = {});
Cloud read_text_cloud(const std::string& path, const ProgressFn& progress = {});  // .xyz .txt .pts
Cloud read_ply_cloud(const std::string& path, const ProgressFn& progress = {});

Mesh read_ply_mesh(const std::string& path, const ProgressFn& progress = {});
Mesh read_obj(const std::string& path, const ProgressFn& progress = {});
Mesh read_stl(const std::string& path, const ProgressFn& progress = {});
Mesh read_off(const std::string& path, const ProgressFn& progress = {});

/// True if the PLY header declares a non-empty face element (false if unreadable).
bool ply_has_faces(const std::string& path);

Cloud parse_pcd(std::string_view bytes, const std::string& source, const ProgressFn& progress = {});
Cloud parse_text_cloud(std::string_view bytes, const std::string& source, const ProgressFn& progress = {});
Cloud parse_ply_cloud(std::string_view bytes, const std::string& source, const ProgressFn& progress = {});

Mesh parse_ply_mesh(std::string_view bytes, const std::string& source, const ProgressFn& progress = {});
Mesh parse_obj(std::string_view bytes, const std::string& source, const ProgressFn& progress = {});
Mesh parse_stl(std::string_view bytes, const std::string& source, const ProgressFn& progress = {});
Mesh parse_off(std::string_view bytes, const std::string& source, const ProgressFn& progress = {});

/// ply_has_faces on the beginning of a file (its header).
bool ply_text_has_faces(std::string_view head, const std::string& source);

}  // namespace graspmap::io
