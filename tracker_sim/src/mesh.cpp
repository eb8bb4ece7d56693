// Object meshes: validation, procedural cube/sphere, Assimp loading, simplification.
#include "fg/tracker_sim/mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unordered_map>

namespace fg::tracker_sim {

double ObjectMesh::bounding_radius() const {
  float r2 = 0.0F;
  for (const auto& v : vertices) r2 = std::max(r2, v.squaredNorm());
  return std::sqrt(static_cast<double>(r2));
}

namespace {

Eigen::Vector3f sample_texture(const cv::Mat& tex, float u, float v) {
  // Bilinear, clamped at the borders; u,v in [0,1] with (0,0) the top-left corner.
  const float x = std::clamp(u * static_cast<float>(tex.cols) - 0.5F, 0.0F, static_cast<float>(tex.cols - 1));
  const float y = std::clamp(v * static_cast<float>(tex.rows) - 0.5F, 0.0F, static_cast<float>(tex.rows - 1));
  const int x0 = static_cast<int>(x);
  const int y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, tex.cols - 1);
  const int y1 = std::min(y0 + 1, tex.rows - 1);
  const float fx = x - static_cast<float>(x0);
  const float fy = y - static_cast<float>(y0);
  const auto* r0 = tex.ptr<cv::Vec3b>(y0);
  const auto* r1 = tex.ptr<cv::Vec3b>(y1);
  Eigen::Vector3f out;
  for (int c = 0; c < 3; ++c) {
    const float top = static_cast<float>(r0[x0][c]) * (1 - fx) + static_cast<float>(r0[x1][c]) * fx;
    const float bot = static_cast<float>(r1[x0][c]) * (1 - fx) + static_cast<float>(r1[x1][c]) * fx;
    out[2 - c] = (top * (1 - fy) + bot * fy) / 255.0F;  // BGR -> RGB
  }
  return out;
}

}  // namespace

Eigen::Vector3f ObjectMesh::albedo(int tri, float b0, float b1, float b2) const {
  const Material& m = materials[static_cast<size_t>(triangle_material[static_cast<size_t>(tri)])];
  if (m.texture < 0 || uvs.empty()) return m.colour;
  const Eigen::Vector3i& t = triangles[static_cast<size_t>(tri)];
  const Eigen::Vector2f uv = b0 * uvs[static_cast<size_t>(t[0])] + b1 * uvs[static_cast<size_t>(t[1])] +
                             b2 * uvs[static_cast<size_t>(t[2])];
  return m.colour.cwiseProduct(sample_texture(textures[static_cast<size_t>(m.texture)], uv.x(), uv.y()));
}

void validate_mesh(const ObjectMesh& mesh) {
  const std::string who = "mesh '" + mesh.name + "': ";
  if (mesh.vertices.empty() || mesh.triangles.empty()) throw std::invalid_argument(who + "no vertices or triangles");
  const auto nv = static_cast<int>(mesh.vertices.size());
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) throw std::invalid_argument(who + "non-finite vertex");
  }
  if (mesh.normals.size() != mesh.vertices.size()) throw std::invalid_argument(who + "normals size != vertices size");
  if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.vertices.size())
    throw std::invalid_argument(who + "uvs size != vertices size");
  if (mesh.triangle_material.size() != mesh.triangles.size())
    throw std::invalid_argument(who + "triangle_material size != triangles size");
  if (mesh.materials.empty()) throw std::invalid_argument(who + "no material");
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    if (t.minCoeff() < 0 || t.maxCoeff() >= nv) throw std::invalid_argument(who + "triangle index out of range");
    const int m = mesh.triangle_material[i];
    if (m < 0 || m >= static_cast<int>(mesh.materials.size()))
      throw std::invalid_argument(who + "material index out of range");
  }
  for (const auto& m : mesh.materials) {
    if (m.texture >= static_cast<int>(mesh.textures.size()))
      throw std::invalid_argument(who + "texture index out of range");
    if (m.texture >= 0) {
      const cv::Mat& t = mesh.textures[static_cast<size_t>(m.texture)];
      if (t.empty() || t.type() != CV_8UC3) throw std::invalid_argument(who + "texture is empty or not 8-bit BGR");
      if (mesh.uvs.empty()) throw std::invalid_argument(who + "textured material without uvs");
    }
  }
  const double r = mesh.bounding_radius();
  if (!(r > 1e-3 && r < 0.5)) throw std::invalid_argument(who + "bounding radius " + std::to_string(r) +
                                                          " m outside 1 mm .. 0.5 m (wrong units?)");
}

void compute_vertex_normals(ObjectMesh& mesh) {
  mesh.normals.assign(mesh.vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f n = (mesh.vertices[static_cast<size_t>(t[1])] - mesh.vertices[static_cast<size_t>(t[0])])
                                  .cross(mesh.vertices[static_cast<size_t>(t[2])] -
                                         mesh.vertices[static_cast<size_t>(t[0])]);
    for (int k = 0; k < 3; ++k) mesh.normals[static_cast<size_t>(t[k])] += n;
  }
  for (auto& n : mesh.normals) {
    const float len = n.norm();
    n = len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
  }
}

ObjectMesh make_lettered_cube(double edge_m, int tile_px) {
  struct Face {
    char letter;
    Eigen::Vector3f n;
    Eigen::Vector3f down;  // direction of the letter's "down" on the face
    cv::Scalar tint;       // BGR
  };
  const Face faces[6] = {
      {'A', {0, 0, -1}, {0, 1, 0}, {235, 205, 200}},  {'B', {1, 0, 0}, {0, 0, -1}, {200, 230, 200}},
      {'C', {0, 1, 0}, {0, 0, -1}, {200, 210, 240}},  {'D', {-1, 0, 0}, {0, 0, -1}, {200, 240, 240}},
      {'E', {0, -1, 0}, {0, 0, -1}, {240, 200, 235}}, {'F', {0, 0, 1}, {0, -1, 0}, {225, 225, 225}},
  };
  ObjectMesh mesh;
  mesh.name = "cube";
  mesh.closed = true;
  cv::Mat atlas(tile_px, tile_px * 6, CV_8UC3);
  const float h = static_cast<float>(edge_m / 2);
  for (int f = 0; f < 6; ++f) {
    const Face& face = faces[f];
    cv::Mat tile = atlas(cv::Rect(f * tile_px, 0, tile_px, tile_px));
    tile.setTo(face.tint);
    const int border = std::max(2, tile_px / 24);
    cv::rectangle(tile, cv::Rect(0, 0, tile_px, tile_px), cv::Scalar(60, 60, 60), border);
    const std::string text(1, face.letter);
    const double scale = tile_px / 36.0;
    const int thick = std::max(2, tile_px / 14);
    int base = 0;
    const cv::Size ts = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base);
    cv::putText(tile, text, cv::Point((tile_px - ts.width) / 2, (tile_px + ts.height) / 2), cv::FONT_HERSHEY_SIMPLEX,
                scale, cv::Scalar(30, 30, 30), thick, cv::LINE_AA);
    // Seen from outside, image-right x image-down points into the face: right = n x down.
    const Eigen::Vector3f right = face.n.cross(face.down);
    const int base_index = static_cast<int>(mesh.vertices.size());
    const float su[4] = {-1, 1, 1, -1};
    const float sv[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
      mesh.vertices.emplace_back(h * (face.n + su[k] * right + sv[k] * face.down));
      mesh.normals.push_back(face.n);
      mesh.uvs.emplace_back((static_cast<float>(f) + (su[k] + 1) / 2) / 6.0F, (sv[k] + 1) / 2);
    }
    // Wind so that (v1-v0) x (v2-v0) points along the outward normal.
    const Eigen::Vector3f c = (mesh.vertices[base_index + 1] - mesh.vertices[base_index])
                                  .cross(mesh.vertices[base_index + 2] - mesh.vertices[base_index]);
    if (c.dot(face.n) > 0) {
      mesh.triangles.emplace_back(base_index, base_index + 1, base_index + 2);
      mesh.triangles.emplace_back(base_index, base_index + 2, base_index + 3);
    } else {
      mesh.triangles.emplace_back(base_index, base_index + 2, base_index + 1);
      mesh.triangles.emplace_back(base_index, base_index + 3, base_index + 2);
    }
  }
  mesh.textures.push_back(atlas);
  mesh.materials.push_back(Material{{1, 1, 1}, 0});
  mesh.triangle_material.assign(mesh.triangles.size(), 0);
  return mesh;
}

ObjectMesh make_patterned_sphere(double radius_m, int lon_segments, int lat_rings) {
  ObjectMesh mesh;
  mesh.name = "sphere";
  mesh.closed = true;
  // Equirectangular texture: 8 x 4 patches of distinct hues with a dark dot in each, so any rotation changes
  // the image.
  const int tw = 256;
  const int th = 128;
  cv::Mat tex(th, tw, CV_8UC3);
  const int nu = 8;
  const int nv = 4;
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const int hue = ((i * 37 + j * 71) % 180);
      cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 150 + 25 * ((i + j) % 2), 230 - 50 * ((i + j) % 2)));
      cv::Mat bgr;
      cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
      const cv::Rect r(i * tw / nu, j * th / nv, tw / nu, th / nv);
      tex(r).setTo(bgr.at<cv::Vec3b>(0, 0));
      cv::circle(tex, cv::Point(r.x + r.width / 2 + (i % 3 - 1) * 5, r.y + r.height / 2 + (j % 2) * 4), 5,
                 cv::Scalar(30, 30, 30), cv::FILLED, cv::LINE_AA);
    }
  }
  mesh.textures.push_back(tex);
  mesh.materials.push_back(Material{{1, 1, 1}, 0});
  const auto r = static_cast<float>(radius_m);
  for (int j = 0; j <= lat_rings; ++j) {
    const double theta = M_PI * j / lat_rings;  // from +z pole
    for (int i = 0; i <= lon_segments; ++i) {
      const double phi = 2 * M_PI * i / lon_segments;
      const Eigen::Vector3f n(static_cast<float>(std::sin(theta) * std::cos(phi)),
                              static_cast<float>(std::sin(theta) * std::sin(phi)), static_cast<float>(std::cos(theta)));
      mesh.vertices.emplace_back(r * n);
      mesh.normals.push_back(n);
      mesh.uvs.emplace_back(static_cast<float>(i) / static_cast<float>(lon_segments),
                            static_cast<float>(j) / static_cast<float>(lat_rings));
    }
  }
  const int row = lon_segments + 1;
  for (int j = 0; j < lat_rings; ++j) {
    for (int i = 0; i < lon_segments; ++i) {
      const int a = j * row + i;
      const int b = a + 1;
      const int c = a + row;
      const int d = c + 1;
      if (j > 0) mesh.triangles.emplace_back(a, c, b);
      if (j < lat_rings - 1) mesh.triangles.emplace_back(b, c, d);
    }
  }
  mesh.triangle_material.assign(mesh.triangles.size(), 0);
  return mesh;
}

cv::Mat read_tga(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  unsigned char hdr[18];
  if (!in.read(reinterpret_cast<char*>(hdr), 18)) return {};
  const int id_len = hdr[0];
  const int type = hdr[2];
  const int w = hdr[12] | (hdr[13] << 8);
  const int h = hdr[14] | (hdr[15] << 8);
  const int bpp = hdr[16];
  const bool top_down = (hdr[17] & 0x20) != 0;
  if ((type != 2 && type != 10) || (bpp != 24 && bpp != 32) || w <= 0 || h <= 0 || w > 16384 || h > 16384) return {};
  in.seekg(18 + id_len);
  const int bytes = bpp / 8;
  std::vector<unsigned char> px(static_cast<size_t>(w) * static_cast<size_t>(h) * static_cast<size_t>(bytes));
  if (type == 2) {
    if (!in.read(reinterpret_cast<char*>(px.data()), static_cast<std::streamsize>(px.size()))) return {};
  } else {
    size_t i = 0;
    while (i < px.size()) {
      int c = in.get();
      if (c == EOF) return {};
      const size_t count = static_cast<size_t>((c & 0x7F) + 1);
      if (i + count * static_cast<size_t>(bytes) > px.size()) return {};
      if (c & 0x80) {
        unsigned char p[4];
        if (!in.read(reinterpret_cast<char*>(p), bytes)) return {};
        for (size_t k = 0; k < count; ++k)
          for (int b = 0; b < bytes; ++b) px[i++] = p[b];
      } else {
        if (!in.read(reinterpret_cast<char*>(px.data() + i), static_cast<std::streamsize>(count) * bytes)) return {};
        i += count * static_cast<size_t>(bytes);
      }
    }
  }
  cv::Mat out(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y) {
    const int src_row = top_down ? y : h - 1 - y;
    for (int x = 0; x < w; ++x) {
      const unsigned char* p = &px[(static_cast<size_t>(src_row) * static_cast<size_t>(w) + static_cast<size_t>(x)) *
                                   static_cast<size_t>(bytes)];
      out.at<cv::Vec3b>(y, x) = cv::Vec3b(p[0], p[1], p[2]);  // TGA stores BGR(A)
    }
  }
  return out;
}

namespace {

cv::Mat load_texture(const aiScene* scene, const std::filesystem::path& dir, const std::string& ref) {
  if (!ref.empty() && ref[0] == '*') {  // embedded
    const int idx = std::atoi(ref.c_str() + 1);
    if (idx < 0 || idx >= static_cast<int>(scene->mNumTextures)) return {};
    const aiTexture* t = scene->mTextures[idx];
    if (t->mHeight != 0) return {};
    cv::Mat buf(1, static_cast<int>(t->mWidth), CV_8UC1, t->pcData);
    return cv::imdecode(buf, cv::IMREAD_COLOR);
  }
  std::filesystem::path p = dir / ref;
  if (!std::filesystem::exists(p)) p = dir / std::filesystem::path(ref).filename();
  if (!std::filesystem::exists(p)) return {};
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".tga") return read_tga(p.string());
  return cv::imread(p.string(), cv::IMREAD_COLOR);
}

}  // namespace

ObjectMesh load_mesh_file(const std::string& path, const MeshLoadOptions& options) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("mesh file not found: " + path);
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                                  aiProcess_GenSmoothNormals | aiProcess_FlipUVs | aiProcess_SortByPType);
  if (scene == nullptr || scene->mNumMeshes == 0)
    throw std::runtime_error("cannot import mesh " + path + ": " + importer.GetErrorString());
  ObjectMesh mesh;
  mesh.name = std::filesystem::path(path).stem().string();
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::unordered_map<std::string, int> texture_index;
  std::vector<int> material_map(scene->mNumMaterials, -1);
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* am = scene->mMeshes[mi];
    if ((am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    int& mat = material_map[am->mMaterialIndex];
    if (mat < 0) {
      const aiMaterial* amat = scene->mMaterials[am->mMaterialIndex];
      Material m;
      aiColor4D c(0.7F, 0.7F, 0.7F, 1.0F);
      if (amat->Get(AI_MATKEY_BASE_COLOR, c) != AI_SUCCESS) amat->Get(AI_MATKEY_COLOR_DIFFUSE, c);
      m.colour = Eigen::Vector3f(c.r, c.g, c.b).cwiseMax(0.0F).cwiseMin(1.0F);
      aiString tex;
      if (amat->GetTexture(aiTextureType_BASE_COLOR, 0, &tex) == AI_SUCCESS ||
          amat->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS) {
        const std::string ref = tex.C_Str();
        auto it = texture_index.find(ref);
        if (it == texture_index.end()) {
          cv::Mat img = load_texture(scene, dir, ref);
          if (img.empty()) throw std::runtime_error("mesh " + path + ": cannot read texture '" + ref + "'");
          mesh.textures.push_back(img);
          it = texture_index.emplace(ref, static_cast<int>(mesh.textures.size()) - 1).first;
        }
        if (am->HasTextureCoords(0)) {
          m.texture = it->second;
          m.colour = Eigen::Vector3f(1, 1, 1);  // Collada/OBJ diffuse colour is a fallback when textured
          aiColor4D bc;
          if (amat->Get(AI_MATKEY_BASE_COLOR, bc) == AI_SUCCESS) m.colour = Eigen::Vector3f(bc.r, bc.g, bc.b);
        }
      }
      mesh.materials.push_back(m);
      mat = static_cast<int>(mesh.materials.size()) - 1;
    }
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      mesh.vertices.emplace_back(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z);
      mesh.normals.emplace_back(am->HasNormals() ? Eigen::Vector3f(am->mNormals[v].x, am->mNormals[v].y,
                                                                   am->mNormals[v].z)
                                                 : Eigen::Vector3f::UnitZ());
      mesh.uvs.emplace_back(am->HasTextureCoords(0)
                                ? Eigen::Vector2f(am->mTextureCoords[0][v].x, am->mTextureCoords[0][v].y)
                                : Eigen::Vector2f(0, 0));
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
      mesh.triangle_material.push_back(mat);
    }
  }
  if (mesh.triangles.empty()) throw std::runtime_error("mesh " + path + " has no triangles");
  if (!options.texture_path.empty()) {
    cv::Mat img = cv::imread(options.texture_path, cv::IMREAD_COLOR);
    if (img.empty()) throw std::runtime_error("mesh " + path + ": cannot read texture " + options.texture_path);
    mesh.textures.push_back(img);
    for (auto& m : mesh.materials) {
      if (m.texture < 0) {
        m.texture = static_cast<int>(mesh.textures.size()) - 1;
        m.colour = Eigen::Vector3f(1, 1, 1);
      }
    }
  } else if (options.default_colour.minCoeff() >= 0) {
    for (auto& m : mesh.materials) {
      if (m.texture < 0) m.colour = options.default_colour;
    }
  }
  if (mesh.textures.empty()) mesh.uvs.clear();
  for (auto& t : mesh.textures) {
    const int longest = std::max(t.cols, t.rows);
    if (options.max_texture_px > 0 && longest > options.max_texture_px) {
      const double f = static_cast<double>(options.max_texture_px) / longest;
      cv::resize(t, t, cv::Size(), f, f, cv::INTER_AREA);
    }
  }
  for (auto& n : mesh.normals) {
    const float len = n.norm();
    n = len > 1e-9F ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
  }
  if (options.normalise_to_size_m > 0) {
    Eigen::Vector3f lo = mesh.vertices[0];
    Eigen::Vector3f hi = mesh.vertices[0];
    for (const auto& v : mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Eigen::Vector3f centre = (lo + hi) / 2;
    const float scale = static_cast<float>(options.normalise_to_size_m) / (hi - lo).maxCoeff();
    for (auto& v : mesh.vertices) v = (v - centre) * scale;
  }
  if (options.max_triangles > 0 && static_cast<int>(mesh.triangles.size()) > options.max_triangles) {
    // Grow the clustering cell until the triangle budget holds (each pass is linear in the mesh size).
    double cell = 2.0 * mesh.bounding_radius() / 80.0;
    for (int pass = 0; pass < 8 && static_cast<int>(mesh.triangles.size()) > options.max_triangles; ++pass) {
      simplify_by_clustering(mesh, cell);
      cell *= 1.3;
    }
  }
  // Back faces may be culled when the winding agrees with the normals almost everywhere (a few slivers of a
  // scanned mesh do not matter; a file wound the other way, or inconsistently, renders both sides).
  int agree = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f n = (mesh.vertices[static_cast<size_t>(t[1])] - mesh.vertices[static_cast<size_t>(t[0])])
                                  .cross(mesh.vertices[static_cast<size_t>(t[2])] -
                                         mesh.vertices[static_cast<size_t>(t[0])]);
    const Eigen::Vector3f vn = mesh.normals[static_cast<size_t>(t[0])] + mesh.normals[static_cast<size_t>(t[1])] +
                               mesh.normals[static_cast<size_t>(t[2])];
    agree += n.dot(vn) > 0 ? 1 : 0;
  }
  mesh.closed = agree >= static_cast<int>(0.995 * static_cast<double>(mesh.triangles.size()));
  validate_mesh(mesh);
  return mesh;
}

void simplify_by_clustering(ObjectMesh& mesh, double cell_m) {
  struct KeyHash {
    size_t operator()(const std::array<int, 4>& k) const {
      return (static_cast<size_t>(k[0]) * 73856093U) ^ (static_cast<size_t>(k[1]) * 19349663U) ^
             (static_cast<size_t>(k[2]) * 83492791U) ^ (static_cast<size_t>(k[3]) * 2654435761U);
    }
  };
  // Cluster per material so texture seams and colour borders survive.
  std::unordered_map<std::array<int, 4>, int, KeyHash> cluster;
  std::vector<int> remap(mesh.vertices.size(), -1);
  std::vector<Eigen::Vector3f> sum;
  std::vector<Eigen::Vector3f> nsum;
  std::vector<Eigen::Vector2f> uv;
  std::vector<int> count;
  std::vector<int> vertex_material(mesh.vertices.size(), 0);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) vertex_material[static_cast<size_t>(mesh.triangles[t][k])] = mesh.triangle_material[t];
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& v = mesh.vertices[i];
    const std::array<int, 4> key{static_cast<int>(std::floor(v.x() / cell_m)),
                                 static_cast<int>(std::floor(v.y() / cell_m)),
                                 static_cast<int>(std::floor(v.z() / cell_m)), vertex_material[i]};
    auto it = cluster.find(key);
    if (it == cluster.end()) {
      it = cluster.emplace(key, static_cast<int>(sum.size())).first;
      sum.emplace_back(Eigen::Vector3f::Zero());
      nsum.emplace_back(Eigen::Vector3f::Zero());
      uv.emplace_back(mesh.uvs.empty() ? Eigen::Vector2f(0, 0) : mesh.uvs[i]);
      count.push_back(0);
    }
    remap[i] = it->second;
    sum[static_cast<size_t>(it->second)] += v;
    nsum[static_cast<size_t>(it->second)] += mesh.normals[i];
    ++count[static_cast<size_t>(it->second)];
  }
  std::vector<Eigen::Vector3i> tris;
  std::vector<int> tmat;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i n(remap[static_cast<size_t>(mesh.triangles[t][0])],
                            remap[static_cast<size_t>(mesh.triangles[t][1])],
                            remap[static_cast<size_t>(mesh.triangles[t][2])]);
    if (n[0] == n[1] || n[1] == n[2] || n[0] == n[2]) continue;
    tris.push_back(n);
    tmat.push_back(mesh.triangle_material[t]);
  }
  mesh.vertices.resize(sum.size());
  mesh.normals.resize(sum.size());
  for (size_t c = 0; c < sum.size(); ++c) {
    mesh.vertices[c] = sum[c] / static_cast<float>(count[c]);
    const float len = nsum[c].norm();
    mesh.normals[c] = len > 1e-9F ? Eigen::Vector3f(nsum[c] / len) : Eigen::Vector3f::UnitZ();
  }
  if (!mesh.uvs.empty()) mesh.uvs = uv;
  mesh.triangles = std::move(tris);
  mesh.triangle_material = std::move(tmat);
}

}  // namespace fg::tracker_sim
