#pragma once
// The per-format readers behind read_cloud / read_mesh (src/io/cloud_read.cpp). Each throws
// graspmap::Error("<path>: <problem>"). Private to the library.
#include <string>

#include "graspmap/cloud.hpp"
#include "graspmap/cloud_io.hpp"

namespace graspmap::io {

Cloud read_pcd(const std::string& path);
Cloud read_text_cloud(const std::string& path);  // .xyz .txt .pts
Cloud read_ply_cloud(const std::string& path);

Mesh read_ply_mesh(const std::string& path);
Mesh read_obj(const std::string& path);
Mesh read_stl(const std::string& path);
Mesh read_off(const std::string& path);

/// True if the PLY header declares a non-empty face element (false if unreadable).
bool ply_has_faces(const std::string& path);

}  // namespace graspmap::io
