// Start/goal orientation pairs: the planner_bench case file format, seeded random pairs and the edge
// cases the completeness check covers.
//
// Case file: one case per line, start quaternion `w x y z` then goal quaternion `w x y z` (8 numbers,
// whitespace separated). Blank lines and lines starting with '#' are skipped. Every quaternion must be
// finite and unit to within 1e-3 (it is then normalised).
#pragma once

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "fg/planner/rotation.hpp"

namespace fg::planner {

struct CasePair {
  Quat start;
  Quat goal;
  std::string label;  // where the case came from (file line, edge-case family)
};

// Parses a case file. Returns false with a message naming the line on the first bad line.
bool parse_cases(std::istream& in, std::vector<CasePair>* out, std::string* error);

// Uniformly distributed (Haar) random orientation pairs from a seeded generator (std::mt19937_64).
std::vector<CasePair> random_pairs(std::size_t n, uint64_t seed);

// The 24 rotations that map a cube onto itself (signed permutation matrices with det +1).
std::vector<Quat> cube_orientations();

// Edge cases: identity, theta = 0 and pi exactly and nearly, 180 deg flips about many axes, all
// 24 x 24 pairs of cube orientations, goals at and near the RPY gimbal lock (pitch = +-90 deg).
std::vector<CasePair> edge_case_pairs();

}  // namespace fg::planner
