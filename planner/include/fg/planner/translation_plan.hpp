// Alg. 2 TranslationPlan: one greedy step of sigma_T along the axis of largest deviation, restricted to
// the translation axes the hand has (Model Q: y and z; it cannot translate the object along x).
//
// As written in the paper the step is the full sigma_T even when the deviation is smaller (an overshoot
// the next call corrects); clamp_to_goal limits the step to the deviation. Ties go to x, then y, then z,
// as in the listing.
//
// A goal whose deviation along a missing axis exceeds unreachable_tolerance_m is reported as
// kUnreachable (with the axis and the amount), never silently planned along another axis.
#pragma once

#include <array>

#include <Eigen/Core>

namespace fg::planner {

struct TranslationConfig {
  std::array<bool, 3> available{{false, true, true}};  // x, y, z translation modes (Model Q: y, z)
  double unreachable_tolerance_m = 0.002;  // deviation along a missing axis that is still "there", m (>= 0)
  bool clamp_to_goal = false;              // step min(sigma_T, |gamma|) instead of sigma_T
};

enum class TranslationStatus {
  kStep,         // one step along `axis`
  kAtGoal,       // no deviation along any axis (or sigma_T = 0): nothing to do
  kUnreachable,  // the goal needs a translation along an axis the hand lacks
};

struct TranslationPlan {
  TranslationStatus status = TranslationStatus::kAtGoal;
  int axis = -1;                            // 0 x, 1 y, 2 z (kStep), else -1
  double delta = 0.0;                       // signed step along axis, m
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // T_s + delta e_axis (T_s when no step), m
  int missing_axis = -1;                    // kUnreachable: the axis the hand lacks, else -1
  double missing_m = 0.0;                   // kUnreachable: signed deviation along missing_axis, m
};

const char* to_string(TranslationStatus s);

// T_s, T_g in m; sigma_T >= 0 in m. Throws std::invalid_argument on non-finite input or sigma_T < 0.
TranslationPlan translation_plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal, double sigma_t,
                                 const TranslationConfig& cfg = {});

}  // namespace fg::planner
