// Text the command lines take: comma-separated numbers and orientations (a cube face letter or a unit
// quaternion). One parser for every process, so a --start or a --goal means the same to all of them.
#pragma once

#include <Eigen/Geometry>

#include <cstddef>
#include <string>
#include <vector>

namespace fg {

// Comma-separated finite numbers, exactly `expected` of them (0: any number). Throws std::invalid_argument
// naming `what` on an item that is not a number, a non-finite value or the wrong count.
std::vector<double> parse_numbers(const std::string& text, std::size_t expected, const std::string& what);

// A cube face letter A-F (cube_face_orientation) or a unit quaternion w,x,y,z (norm within 1e-3 of 1),
// normalised. Throws std::invalid_argument naming `what` ("goal", "start", ...).
Eigen::Quaterniond parse_orientation(const std::string& text, const std::string& what);

}  // namespace fg
