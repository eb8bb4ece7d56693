#include "fg/controller/goal.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fg/common/cube_faces.hpp"
#include "fg/common/parse.hpp"

namespace fg::controller {

Goal parse_orientation_goal(const std::string& text, const char* what) {
  Goal g;
  if (text.size() == 1) {
    const auto face = cube_face_index(text[0]);
    if (!face) throw std::invalid_argument(std::string(what) + " '" + text + "': a face must be one of A-F");
    g.face = *face;
    g.orientation = cube_face_orientation(*face);
    g.label = std::string(1, static_cast<char>('A' + *face));
    return g;
  }
  g.orientation = fg::parse_orientation(text, what);
  g.label = "q(" + text + ")";
  return g;
}

std::vector<Goal> parse_face_sequence(const std::string& text) {
  std::vector<Goal> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.size() != 1 || !cube_face_index(item[0]))
      throw std::invalid_argument("sequence '" + text + "': '" + item + "' is not a face A-F");
    out.push_back(parse_orientation_goal(item));
  }
  if (out.empty()) throw std::invalid_argument("sequence is empty");
  return out;
}

Eigen::Vector3d parse_position(const std::string& text) {
  const auto p = fg::parse_numbers(text, 3, "position x,y,z");
  if (std::fabs(p[0]) > 0.5 || std::fabs(p[1]) > 0.5 || std::fabs(p[2]) > 0.5)
    throw std::invalid_argument("position '" + text + "' is more than 0.5 m from the palm");
  return {p[0], p[1], p[2]};
}

Eigen::Vector3d parse_translation(const std::string& text) {
  const auto p = fg::parse_numbers(text, 3, "translation x,y,z");
  if (p[0] != 0.0) throw std::invalid_argument("translation '" + text + "': x must be 0 (the Model Q translates in y and z only)");
  if (std::hypot(p[1], p[2]) > 0.03) throw std::invalid_argument("translation '" + text + "' is more than 30 mm");
  return {p[0], p[1], p[2]};
}

}  // namespace fg::controller
