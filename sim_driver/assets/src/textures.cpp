#include "fg/assets/textures.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "fg/common/cube_faces.hpp"

namespace fg::assets {

namespace {
const cv::Scalar kFaceColours[6] = {
    // BGR, light so the black letters read well.
    {150, 150, 245},  // A red
    {150, 235, 150},  // B green
    {245, 185, 140},  // C blue
    {140, 235, 245},  // D yellow
    {235, 150, 235},  // E magenta
    {235, 235, 140},  // F cyan
};
}  // namespace

cv::Mat cube_atlas(int cell) {
  cv::Mat atlas(2 * cell, 3 * cell, CV_8UC3);
  const auto& faces = fg::cube_faces();
  for (int i = 0; i < 6; ++i) {
    const cv::Rect r((i % 3) * cell, (i / 3) * cell, cell, cell);
    atlas(r).setTo(kFaceColours[i]);
    cv::rectangle(atlas, r, cv::Scalar(60, 60, 60), std::max(2, cell / 64));
    const std::string letter(1, faces[static_cast<size_t>(i)].letter);
    const double scale = cell / 40.0;
    const int thick = std::max(2, cell / 20);
    int base = 0;
    const cv::Size ts = cv::getTextSize(letter, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base);
    const cv::Point org(r.x + (cell - ts.width) / 2, r.y + (cell + ts.height) / 2);
    cv::putText(atlas, letter, org, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(20, 20, 20), thick, cv::LINE_AA);
  }
  return atlas;
}

Mesh cube_mesh(double edge) {
  Mesh m;
  const double h = edge / 2.0;
  const auto& faces = fg::cube_faces();
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d n = faces[static_cast<size_t>(i)].normal;
    const Eigen::Vector3d u = faces[static_cast<size_t>(i)].up;
    const Eigen::Vector3d r = u.cross(n);  // viewer's right when looking at the face from outside
    const int col = i % 3, row = i / 3;
    const int base = static_cast<int>(m.vertices.size());
    const double s[4] = {0, 1, 1, 0}, t[4] = {0, 0, 1, 1};
    for (int k = 0; k < 4; ++k) {
      m.vertices.push_back(h * (n + (2 * s[k] - 1) * r + (2 * t[k] - 1) * u));
      m.uvs.emplace_back((col + s[k]) / 3.0, 1.0 - (row + 1) / 2.0 + t[k] / 2.0);
    }
    // (s,t) = (0,0) (1,0) (1,1) (0,1) runs counter-clockwise seen from outside (r x u = n).
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  }
  return m;
}

Mesh uv_sphere(double radius, int rings, int segments) {
  Mesh m;
  for (int i = 0; i <= rings; ++i) {
    const double theta = M_PI * i / rings;  // from +z down
    for (int j = 0; j <= segments; ++j) {
      const double phi = 2.0 * M_PI * j / segments;
      m.vertices.emplace_back(radius * std::sin(theta) * std::cos(phi), radius * std::sin(theta) * std::sin(phi),
                              radius * std::cos(theta));
      m.uvs.emplace_back(static_cast<double>(j) / segments, 1.0 - static_cast<double>(i) / rings);
    }
  }
  const int w = segments + 1;
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const int a = i * w + j, b = a + 1, c = a + w, d = c + 1;
      if (i > 0) m.triangles.push_back({a, c, b});
      if (i < rings - 1) m.triangles.push_back({b, c, d});
    }
  }
  return m;
}

cv::Mat sphere_texture(int width, int height) {
  cv::Mat img(height, width, CV_8UC3);
  const cv::Scalar bands[6] = {{60, 60, 220}, {60, 200, 240}, {80, 200, 80},
                               {220, 160, 60}, {200, 80, 200}, {240, 240, 240}};
  // Six latitude bands, alternating light/dark meridian segments (12 around), and a few spots, so that
  // a rotation about any axis changes what a camera sees.
  for (int y = 0; y < height; ++y) {
    const int band = std::min(5, y * 6 / height);
    for (int x = 0; x < width; ++x) {
      const int seg = x * 12 / width;
      const double k = (seg + band) % 2 ? 1.0 : 0.55;
      const cv::Scalar c = bands[band] * k;
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2]));
    }
  }
  // One dark spot every 45 deg of longitude, at latitudes that no turn about the pole maps onto themselves
  // (the bands and meridians repeat every 60 deg; spots at mirrored latitudes made the whole texture
  // repeat every 180 deg, so a tracker could not tell a half turn).
  const int spot_row[8] = {1, 3, 2, 4, 3, 1, 4, 2};
  for (int i = 0; i < 8; ++i) {
    const cv::Point centre(i * width / 8 + width / 16, spot_row[i] * height / 5);
    cv::circle(img, centre, height / 25, cv::Scalar(20, 20, 20), cv::FILLED, cv::LINE_AA);
  }
  return img;
}

cv::Mat read_tga(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + path);
  const std::vector<unsigned char> buf((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (buf.size() < 18) throw std::runtime_error(path + ": too short for a TGA header");
  const int id_len = buf[0], cmap_type = buf[1], type = buf[2];
  const int width = buf[12] | (buf[13] << 8), height = buf[14] | (buf[15] << 8);
  const int bpp = buf[16], desc = buf[17];
  if (cmap_type != 0 || (type != 2 && type != 10) || (bpp != 24 && bpp != 32) || width <= 0 || height <= 0 ||
      width > 16384 || height > 16384) {
    throw std::runtime_error(path + ": only true-colour 24/32-bit TGA (types 2, 10) is supported");
  }
  const int bytes = bpp / 8;
  const size_t n = static_cast<size_t>(width) * height;
  std::vector<unsigned char> px(n * bytes);
  size_t pos = 18 + id_len;
  if (type == 2) {
    if (pos + px.size() > buf.size()) throw std::runtime_error(path + ": truncated pixel data");
    std::copy(buf.begin() + static_cast<long>(pos), buf.begin() + static_cast<long>(pos + px.size()), px.begin());
  } else {
    size_t out = 0;
    while (out < n) {
      if (pos >= buf.size()) throw std::runtime_error(path + ": truncated RLE data");
      const int header = buf[pos++];
      const int count = (header & 0x7f) + 1;
      if (out + count > n) throw std::runtime_error(path + ": RLE overrun");
      if (header & 0x80) {
        if (pos + bytes > buf.size()) throw std::runtime_error(path + ": truncated RLE packet");
        for (int k = 0; k < count; ++k, ++out) std::copy_n(&buf[pos], bytes, &px[out * bytes]);
        pos += bytes;
      } else {
        if (pos + static_cast<size_t>(count) * bytes > buf.size()) throw std::runtime_error(path + ": truncated raw packet");
        std::copy_n(&buf[pos], static_cast<size_t>(count) * bytes, &px[out * bytes]);
        pos += static_cast<size_t>(count) * bytes;
        out += count;
      }
    }
  }
  cv::Mat img(height, width, CV_8UC3);
  const bool top_origin = (desc & 0x20) != 0;
  for (int y = 0; y < height; ++y) {
    const int src_row = top_origin ? y : height - 1 - y;
    for (int x = 0; x < width; ++x) {
      const unsigned char* p = &px[(static_cast<size_t>(src_row) * width + x) * bytes];
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(p[0], p[1], p[2]);  // TGA stores BGR, as OpenCV does
    }
  }
  return img;
}

}  // namespace fg::assets
