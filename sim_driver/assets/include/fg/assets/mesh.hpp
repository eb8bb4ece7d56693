// Triangle meshes for the object asset pipeline: import (Assimp formats, the npm `bunny` module),
// normalisation into an object frame, and OBJ output for MuJoCo and the tracker.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fg::assets {

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;      // m (after normalisation)
  std::vector<Eigen::Vector2d> uvs;           // per vertex, OpenGL convention (v up); empty if none
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
  std::string texture_file;                   // diffuse texture found by the importer, "" if none

  bool has_uvs() const { return !uvs.empty() && uvs.size() == vertices.size(); }
  Eigen::Vector3d bbox_min() const;
  Eigen::Vector3d bbox_max() const;
};

// Loads every mesh of a scene file (COLLADA, glTF, OBJ, ...) with node transforms applied, merged into
// one mesh. Throws std::runtime_error with Assimp's message on failure.
Mesh load_with_assimp(const std::string& path);

// Parses the npm package `bunny` (index.js: `exports.positions=[[x,y,z],...]; exports.cells=[[a,b,c],...]`).
// A small dedicated parser: the file is data, never executed. Throws std::runtime_error on bad input.
Mesh parse_bunny_module(const std::string& js_text);

// Converts a y-up mesh (glTF, COLLADA after import, the bunny) to z-up: rotation of +90 deg about x.
void y_up_to_z_up(Mesh* mesh);
// Rotates about z by 90 deg if needed so the longest horizontal extent lies along x (the rotary pair
// pinches the long way, fingers 3-4 take the flatter sides).
void long_axis_along_x(Mesh* mesh);
// Rotates the mesh so it stands on the face of its convex hull it would rest on from its present pose:
// among the hull faces whose polygon contains the projection of `com`, the one whose outward normal is
// closest to -z is turned to face exactly -z (a tilt of a few degrees for a model whose wheels or base
// are not level). Returns the tilt removed (rad).
double rest_on_stable_face(Mesh* mesh, const Eigen::Vector3d& com);
// Uniform scale so the largest bounding-box extent equals `size` (m). Returns the scale factor.
double scale_to_size(Mesh* mesh, double size);
void translate(Mesh* mesh, const Eigen::Vector3d& offset);

// Writes Wavefront OBJ (with vt when the mesh has UVs). Throws on I/O failure.
void write_obj(const Mesh& mesh, const std::string& path, const std::string& comment = "");

// Signed volume by the divergence theorem (meaningful for closed meshes).
double signed_volume(const Mesh& mesh);

}  // namespace fg::assets
