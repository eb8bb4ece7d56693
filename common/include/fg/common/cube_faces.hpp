// The lettered cube's faces and what "face X" means as a goal (docs/ARCHITECTURE.md "Cube faces").
//
// Body frame of the cube: origin at its centre. Outward normals: A = -z, B = +x, C = +y, D = -x,
// E = -y, F = +z. The letter on each face is drawn upright along the face's `up` direction.
// Goal "face X" is the orientation in which face X points down (hand -z, away from the palm, toward the
// camera's side of the hand) with its letter's up direction along hand +x. Face A down with up = body +x
// is the identity orientation.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Geometry>

namespace fg {

struct CubeFace {
  char letter;
  Eigen::Vector3d normal;  // outward normal, body frame
  Eigen::Vector3d up;      // letter's up direction, body frame (perpendicular to normal)
};

const std::array<CubeFace, 6>& cube_faces();
// 'A'..'F' (case-insensitive) -> index 0..5, or nullopt.
std::optional<int> cube_face_index(char letter);
// The goal orientation for "face X" (see above).
Eigen::Quaterniond cube_face_orientation(int index);
// The face pointing most nearly down (hand -z) in orientation q, and its angle from straight down (rad).
int cube_face_down(const Eigen::Quaterniond& q, double* angle_from_down = nullptr);

// An object starts resting on a stand under the open hand (sim_driver's scenes, and the rig): its tilt
// there (rad) is, for the cube, the down face's angle from straight down, and for the other objects
// (stood on the face their meshes rest on) the angle of body -z from hand -z; yaw is free.
double resting_tilt(const Eigen::Quaterniond& q, bool cube);
// The largest such tilt a start may have: at 20 deg the cube settled on the stand and the task went
// on; at 30 deg, about a face edge or a diagonal, it tumbled off before the grasp (lockstep, seed 1).
inline constexpr double kMaxStartTiltDeg = 15.0;
// Why object `object` cannot start at q on the stand (its tilt beyond kMaxStartTiltDeg), or "" if it can.
std::string start_tilt_problem(const Eigen::Quaterniond& q, const std::string& object);

}  // namespace fg
