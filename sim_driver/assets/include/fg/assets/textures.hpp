// Textures and textured primitive meshes of the generated objects.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "fg/assets/mesh.hpp"

namespace fg::assets {

// The lettered cube: a 3x2 atlas (faces A B C / D E F, `cell` px each), each face a distinct light colour
// with its letter drawn upright (along the face's `up` direction, fg/common/cube_faces.hpp), and the
// matching box mesh of edge `edge` (m) whose UVs map each face to its atlas cell.
cv::Mat cube_atlas(int cell);
Mesh cube_mesh(double edge);

// A sphere of radius r (m) as a UV sphere, and a latitude-longitude texture with coloured bands and
// meridian marks so that its rotation is visible.
Mesh uv_sphere(double radius, int rings, int segments);
cv::Mat sphere_texture(int width, int height);

// Reads an uncompressed or RLE true-colour TGA (OpenCV has no TGA reader); throws on other kinds.
cv::Mat read_tga(const std::string& path);

}  // namespace fg::assets
