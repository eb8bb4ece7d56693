// Object mesh interface shared by the synthetic camera and the tracker: vertices in the object body frame (m),
// triangles wound counter-clockwise seen from outside, per-vertex normals, per-triangle material (flat colour
// and/or texture with per-vertex UV). The same mesh file the simulator uses is the single source of the
// object's geometry; procedural cube/sphere builders exist for tests and as a fallback.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace fg::tracker_sim {

struct Material {
  Eigen::Vector3f colour{0.7F, 0.7F, 0.7F};  // linear RGB albedo 0..1 (multiplies the texture)
  int texture = -1;                           // index into ObjectMesh::textures, -1 = untextured
};

struct ObjectMesh {
  std::string name;
  std::vector<Eigen::Vector3f> vertices;   // body frame, m
  std::vector<Eigen::Vector3f> normals;    // unit, one per vertex
  std::vector<Eigen::Vector2f> uvs;        // one per vertex (0,0 = top-left of the texture), or empty
  std::vector<Eigen::Vector3i> triangles;  // CCW from outside
  std::vector<int> triangle_material;      // one per triangle, index into materials
  std::vector<Material> materials;         // at least one
  std::vector<cv::Mat> textures;           // CV_8UC3 BGR images
  bool closed = false;                     // consistently wound, normals outward: back faces may be culled

  // Radius of the smallest origin-centred sphere holding every vertex, m.
  [[nodiscard]] double bounding_radius() const;
  // Albedo (RGB 0..1) at barycentric (b0,b1,b2) of triangle tri.
  [[nodiscard]] Eigen::Vector3f albedo(int tri, float b0, float b1, float b2) const;
};

// Throws std::invalid_argument with a clear message when the mesh is unusable (empty, NaN vertices,
// indices out of range, inconsistent attribute sizes, missing texture).
void validate_mesh(const ObjectMesh& mesh);

// Recomputes area-weighted vertex normals from the triangles.
void compute_vertex_normals(ObjectMesh& mesh);

// A cube of edge `edge_m` centred on the origin, one letter per face on a tinted background:
// A = -z, B = +x, C = +y, D = -x, E = -y, F = +z (outward normals in the body frame).
ObjectMesh make_lettered_cube(double edge_m = 0.05, int tile_px = 128);

// A UV sphere of radius `radius_m` centred on the origin with a coloured patch pattern (so its rotation is
// visible in colour though not in depth).
ObjectMesh make_patterned_sphere(double radius_m = 0.03, int lon_segments = 32, int lat_rings = 16);

struct MeshLoadOptions {
  // 0 keeps the file's coordinates (metres, body frame: the simulator's asset). >0 recentres the bounding box
  // on the origin and scales the largest extent to this size (for raw package models in tests).
  double normalise_to_size_m = 0.0;
  // Vertex clustering cell size (m) applied when the mesh has more than max_triangles (0 = never simplify).
  int max_triangles = 12000;
  // A texture image applied to every material of a mesh that has UVs but names no texture (the simulator's
  // OBJ files carry UVs and no MTL); empty = none.
  std::string texture_path;
  // Albedo of untextured materials when the file names none (RGB 0..1); negative = keep the file's.
  Eigen::Vector3f default_colour{-1.0F, -1.0F, -1.0F};
  // Textures are area-averaged down to this many pixels on their longer side: an object spanning ~100 px
  // cannot resolve more, a camera integrates over each pixel's footprint (which this approximates), and a
  // 2048 px texture costs cache misses on every lookup.
  int max_texture_px = 512;
};

// Loads a mesh file through Assimp (OBJ, glTF, COLLADA, STL, PLY ...) with its diffuse/base-colour textures
// (PNG/JPEG through OpenCV, TGA through a small reader). Throws std::runtime_error naming the file on failure.
ObjectMesh load_mesh_file(const std::string& path, const MeshLoadOptions& options = {});

// Simplifies by vertex clustering on a grid of `cell_m` (keeps UVs/materials of the representative vertex).
// Hand-written because no mesh-decimation library is among the project's dependencies.
void simplify_by_clustering(ObjectMesh& mesh, double cell_m);

// Reads an uncompressed or RLE true-colour TGA (OpenCV's imgcodecs cannot): returns empty Mat on failure.
cv::Mat read_tga(const std::string& path);

}  // namespace fg::tracker_sim
