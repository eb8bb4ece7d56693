#include "fg/sim/truth_replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <mujoco/mujoco.h>

#include "fg/common/health.hpp"
#include "fg/sim/mujoco_handlers.hpp"

namespace fg::sim {

namespace fs = std::filesystem;

TruthReplay::TruthReplay(const std::string& models_dir, const std::string& object) : object_(object) {
  install_headless_mujoco_handlers();
  const std::string path = (fs::path(models_dir) / ("scene_" + object + ".xml")).string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ReplayError("scene file not found: " + path);
  char error[1024] = "";
  m_ = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (m_ == nullptr) throw ReplayError("cannot load " + path + ": " + error);
  d_ = mj_makeData(m_);
  if (d_ == nullptr) {
    mj_deleteModel(m_);
    throw ReplayError("cannot allocate MuJoCo data for " + path);
  }
  object_body_ = mj_name2id(m_, mjOBJ_BODY, "object");
  if (object_body_ < 0) {
    mj_deleteData(d_);
    mj_deleteModel(m_);
    throw ReplayError(path + " has no body named 'object'");
  }
  // Cameras, lights and the world's own geoms from the model's reference configuration; after this only
  // geom frames change.
  mj_forward(m_, d_);
  for (int g = 0; g < m_->ngeom; ++g) {
    const int b = m_->geom_bodyid[g];
    if (b != 0 && b != object_body_) ++n_hand_;
  }
  n_hand_ = std::min(n_hand_, static_cast<int>(fglcm::sim_truth_t::MAX_GEOMS));
}

TruthReplay::~TruthReplay() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

void TruthReplay::show(const fglcm::sim_truth_t& t) {
  if (get_text(t.object_name) != object_) {
    throw ReplayError("the sample is of '" + get_text(t.object_name) + "', the scene of '" + object_ + "'");
  }
  if (t.num_geoms != n_hand_) {
    throw ReplayError("the sample has " + std::to_string(t.num_geoms) + " hand geoms, the scene " +
                      std::to_string(n_hand_));
  }
  auto finite = [](const double* v, int n) { return std::all_of(v, v + n, [](double x) { return std::isfinite(x); }); };
  if (!finite(t.object_position, 3) || !finite(t.object_orientation, 4)) throw ReplayError("non-finite object pose");
  for (int k = 0; k < t.num_geoms; ++k) {
    if (!finite(t.geom_position[k], 3) || !finite(t.geom_orientation[k], 4)) {
      throw ReplayError("non-finite pose of hand geom " + std::to_string(k));
    }
  }
  // The object body's frame, then each of its geoms at the model's offset from it.
  mjtNum q[4] = {t.object_orientation[0], t.object_orientation[1], t.object_orientation[2], t.object_orientation[3]};
  mju_normalize4(q);
  mjtNum body_mat[9];
  mju_quat2Mat(body_mat, q);
  int k = 0;
  for (int g = 0; g < m_->ngeom; ++g) {
    const int b = m_->geom_bodyid[g];
    if (b == 0) continue;
    if (b == object_body_) {
      mjtNum offset[3];
      mju_rotVecMat(offset, m_->geom_pos + 3 * g, body_mat);
      for (int i = 0; i < 3; ++i) d_->geom_xpos[3 * g + i] = t.object_position[i] + offset[i];
      mjtNum gq[4];
      mju_mulQuat(gq, q, m_->geom_quat + 4 * g);
      mju_quat2Mat(d_->geom_xmat + 9 * g, gq);
      continue;
    }
    if (k >= t.num_geoms) continue;  // beyond what the message carries (more than MAX_GEOMS): left as is
    for (int i = 0; i < 3; ++i) d_->geom_xpos[3 * g + i] = t.geom_position[k][i];
    mjtNum hq[4] = {t.geom_orientation[k][0], t.geom_orientation[k][1], t.geom_orientation[k][2],
                    t.geom_orientation[k][3]};
    mju_normalize4(hq);
    mju_quat2Mat(d_->geom_xmat + 9 * g, hq);
    ++k;
  }
}

}  // namespace fg::sim
