// Shows a recorded SIM_TRUTH sample in a MuJoCo scene for rendering, so that a run's LCM log can be
// turned into pictures of the hand in motion after the fact.
//
// It owns its own model and data and never steps physics: it writes only the geom frames the renderer
// reads (geom_xpos, geom_xmat), the hand's from the message and the object's from the message's body pose
// and the model's geom offsets. The simulation that produced the log is not touched.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "fglcm/sim_truth_t.hpp"

struct mjModel_;
struct mjData_;

namespace fg::sim {

class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TruthReplay {
 public:
  // Loads scene_<object>.xml from models_dir; throws ReplayError if it is missing or does not load.
  TruthReplay(const std::string& models_dir, const std::string& object);
  ~TruthReplay();
  TruthReplay(const TruthReplay&) = delete;
  TruthReplay& operator=(const TruthReplay&) = delete;

  // Places every hand geom and the object as the message says. Throws ReplayError if the message does
  // not fit the model (another object, a different number of hand geoms) or holds non-finite values.
  void show(const fglcm::sim_truth_t& truth);

  const mjModel_* model() const { return m_; }
  const mjData_* data() const { return d_; }
  int hand_geoms() const { return n_hand_; }

 private:
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  std::string object_;
  int object_body_ = -1;
  int n_hand_ = 0;  // geoms on bodies other than the world and the object, in id order (as in SIM_TRUTH)
};

}  // namespace fg::sim
