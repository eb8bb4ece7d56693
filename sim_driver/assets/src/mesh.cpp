#include "fg/assets/mesh.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>

#include "fg/assets/convex_hull.hpp"
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace fg::assets {

Eigen::Vector3d Mesh::bbox_min() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  for (const auto& v : vertices) lo = lo.cwiseMin(v);
  return lo;
}

Eigen::Vector3d Mesh::bbox_max() const {
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& v : vertices) hi = hi.cwiseMax(v);
  return hi;
}

Mesh load_with_assimp(const std::string& path) {
  Assimp::Importer importer;
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType | aiProcess_FindDegenerates;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw std::runtime_error("assimp cannot read " + path + ": " + importer.GetErrorString());
  }
  Mesh out;
  bool any_uv = false;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) any_uv |= scene->mMeshes[i]->HasTextureCoords(0);
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* am = scene->mMeshes[i];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      out.vertices.emplace_back(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z);
      if (any_uv) {
        if (am->HasTextureCoords(0)) {
          out.uvs.emplace_back(am->mTextureCoords[0][v].x, am->mTextureCoords[0][v].y);
        } else {
          out.uvs.emplace_back(0.0, 0.0);
        }
      }
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.triangles.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                               base + static_cast<int>(face.mIndices[2])});
    }
    if (out.texture_file.empty() && am->mMaterialIndex < scene->mNumMaterials) {
      aiString tex;
      if (scene->mMaterials[am->mMaterialIndex]->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS) {
        out.texture_file = tex.C_Str();
      }
    }
  }
  if (out.triangles.empty()) throw std::runtime_error(path + ": no triangles");
  return out;
}

namespace {

// Reads the array literal that follows `key` in the module text: [[n,n,n],[n,n,n],...].
std::vector<std::array<double, 3>> parse_triples(const std::string& text, const std::string& key) {
  const size_t at = text.find(key);
  if (at == std::string::npos) throw std::runtime_error("bunny module: no '" + key + "'");
  size_t i = text.find('[', at + key.size());
  if (i == std::string::npos) throw std::runtime_error("bunny module: no array after '" + key + "'");
  ++i;  // inside the outer array
  std::vector<std::array<double, 3>> out;
  const char* s = text.c_str();
  while (i < text.size()) {
    while (i < text.size() && (std::isspace(static_cast<unsigned char>(s[i])) || s[i] == ',')) ++i;
    if (i >= text.size()) break;
    if (s[i] == ']') return out;  // end of the outer array
    if (s[i] != '[') throw std::runtime_error("bunny module: expected '[' in " + key);
    ++i;
    std::array<double, 3> t{};
    for (int k = 0; k < 3; ++k) {
      while (i < text.size() && (std::isspace(static_cast<unsigned char>(s[i])) || s[i] == ',')) ++i;
      char* end = nullptr;
      t[k] = std::strtod(s + i, &end);
      if (end == s + i || !std::isfinite(t[k])) throw std::runtime_error("bunny module: bad number in " + key);
      i = static_cast<size_t>(end - s);
    }
    while (i < text.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i >= text.size() || s[i] != ']') throw std::runtime_error("bunny module: expected ']' in " + key);
    ++i;
    out.push_back(t);
  }
  throw std::runtime_error("bunny module: unterminated array " + key);
}

}  // namespace

Mesh parse_bunny_module(const std::string& js_text) {
  const auto positions = parse_triples(js_text, "positions");
  const auto cells = parse_triples(js_text, "cells");
  Mesh m;
  for (const auto& p : positions) m.vertices.emplace_back(p[0], p[1], p[2]);
  const double n = static_cast<double>(m.vertices.size());
  for (const auto& c : cells) {
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      if (c[k] < 0 || c[k] >= n || c[k] != std::floor(c[k])) throw std::runtime_error("bunny module: bad index");
      t[k] = static_cast<int>(c[k]);
    }
    m.triangles.push_back(t);
  }
  if (m.vertices.size() < 4 || m.triangles.size() < 4) throw std::runtime_error("bunny module: too few elements");
  return m;
}

void y_up_to_z_up(Mesh* mesh) {
  for (auto& v : mesh->vertices) v = Eigen::Vector3d(v.x(), -v.z(), v.y());
}

void long_axis_along_x(Mesh* mesh) {
  const Eigen::Vector3d ext = mesh->bbox_max() - mesh->bbox_min();
  if (ext.x() >= ext.y()) return;
  for (auto& v : mesh->vertices) v = Eigen::Vector3d(-v.y(), v.x(), v.z());
}

double rest_on_stable_face(Mesh* mesh, const Eigen::Vector3d& com) {
  const ConvexHull hull = convex_hull(mesh->vertices);
  double best_dot = -2.0;
  Eigen::Vector3d best_n(0, 0, -1);
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[t[0]];
    const Eigen::Vector3d& b = hull.vertices[t[1]];
    const Eigen::Vector3d& c = hull.vertices[t[2]];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() <= 0) continue;
    n.normalize();
    const double down = -n.z();
    if (down <= best_dot) continue;
    // Projection of the centre of mass along n onto the face plane: inside the triangle?
    const Eigen::Vector3d p = com - n * n.dot(com - a);
    const bool inside = n.dot((b - a).cross(p - a)) >= 0 && n.dot((c - b).cross(p - b)) >= 0 &&
                        n.dot((a - c).cross(p - c)) >= 0;
    if (!inside) continue;
    best_dot = down;
    best_n = n;
  }
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(best_n, Eigen::Vector3d(0, 0, -1));
  for (auto& v : mesh->vertices) v = com + q * (v - com);
  return Eigen::AngleAxisd(q).angle();
}

double scale_to_size(Mesh* mesh, double size) {
  const Eigen::Vector3d ext = mesh->bbox_max() - mesh->bbox_min();
  const double s = size / ext.maxCoeff();
  for (auto& v : mesh->vertices) v *= s;
  return s;
}

void translate(Mesh* mesh, const Eigen::Vector3d& offset) {
  for (auto& v : mesh->vertices) v += offset;
}

void write_obj(const Mesh& mesh, const std::string& path, const std::string& comment) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  if (!comment.empty()) std::fprintf(f, "# %s\n", comment.c_str());
  for (const auto& v : mesh.vertices) std::fprintf(f, "v %.7g %.7g %.7g\n", v.x(), v.y(), v.z());
  const bool uv = mesh.has_uvs();
  if (uv) {
    for (const auto& t : mesh.uvs) std::fprintf(f, "vt %.6g %.6g\n", t.x(), t.y());
  }
  for (const auto& t : mesh.triangles) {
    if (uv) {
      std::fprintf(f, "f %d/%d %d/%d %d/%d\n", t[0] + 1, t[0] + 1, t[1] + 1, t[1] + 1, t[2] + 1, t[2] + 1);
    } else {
      std::fprintf(f, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("error writing " + path);
}

double signed_volume(const Mesh& mesh) {
  double v = 0.0;
  for (const auto& t : mesh.triangles) {
    v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6.0;
  }
  return v;
}

}  // namespace fg::assets
