// Task goals: a cube face (A-F), a sequence of faces, or any orientation (w,x,y,z) with an optional
// position. Parsing is strict: anything else is an error naming what was wrong.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace fg::controller {

struct Goal {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // hand frame
  std::optional<Eigen::Vector3d> position;                          // hand frame, m
  // A translation from the workspace centre (T_center: where the grasp left the object), hand frame, m,
  // made once the orientation is reached (the paper's Fig. 8: A to B, then 1.8 cm along -y). x must be
  // 0: the Model Q has no x translation. The controller resolves it into `position`, keeping x.
  std::optional<Eigen::Vector3d> offset;
  int face = -1;                                                    // 0..5 for a face goal
  std::string label;                                                // "B", "q(0.7,0,0.7,0)"
};

// "A".."F" (any case) or "w,x,y,z" (normalised if within 1e-3 of unit, else an error).
// Throws std::invalid_argument with a message on bad input, naming it as `what` ("goal", "start").
Goal parse_orientation_goal(const std::string& text, const char* what = "goal");
// "F,A,B" (faces only). Throws std::invalid_argument.
std::vector<Goal> parse_face_sequence(const std::string& text);
// "x,y,z" in metres. Throws std::invalid_argument.
Eigen::Vector3d parse_position(const std::string& text);
// "0,y,z" in metres, at most 30 mm: a translation the Model Q can make (y and z only). Throws
// std::invalid_argument.
Eigen::Vector3d parse_translation(const std::string& text);

}  // namespace fg::controller
