#include "fg/common/parse.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fg/common/cube_faces.hpp"

namespace fg {

std::vector<double> parse_numbers(const std::string& text, std::size_t expected, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      throw std::invalid_argument(what + ": '" + item + "' is not a number");
    }
    if (used != item.size() && item.find_first_not_of(" \t", used) != std::string::npos)
      throw std::invalid_argument(what + ": '" + item + "' is not a number");
    if (!std::isfinite(v)) throw std::invalid_argument(what + ": non-finite value");
    out.push_back(v);
  }
  if (expected > 0 && out.size() != expected)
    throw std::invalid_argument(what + ": expected " + std::to_string(expected) + " comma-separated numbers, got " +
                                std::to_string(out.size()));
  if (out.empty()) throw std::invalid_argument(what + ": no number");
  return out;
}

Eigen::Quaterniond parse_orientation(const std::string& text, const std::string& what) {
  if (text.size() == 1) {
    const auto face = cube_face_index(text[0]);
    if (!face) throw std::invalid_argument(what + " '" + text + "': a face must be one of A-F");
    return cube_face_orientation(*face);
  }
  const auto q = parse_numbers(text, 4, what + " orientation w,x,y,z");
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::fabs(n - 1.0) > 1e-3)
    throw std::invalid_argument(what + " orientation '" + text + "' is not a unit quaternion (norm " +
                                std::to_string(n) + ")");
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

}  // namespace fg
