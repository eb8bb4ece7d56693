// Render-and-compare pose tracker (see tracker.hpp).
#include "fg/tracker_sim/tracker.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace fg::tracker_sim {

const char* to_string(TrackState s) {
  switch (s) {
    case TrackState::kInitializing: return "INITIALIZING";
    case TrackState::kTracking: return "TRACKING";
    case TrackState::kLost: return "LOST";
    case TrackState::kReinit: return "REINIT";
  }
  return "?";
}

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

bool is_rigid(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0;
}

// Update with xi = (omega, v) in camera axes, rotating about the object's origin (not the camera's: that
// would couple every rotation with a 0.4 m lever arm and condition the system badly).
Eigen::Isometry3d apply_update(const Vector6d& xi, const Eigen::Isometry3d& T) {
  const Eigen::Vector3d w = xi.head<3>();
  const double angle = w.norm();
  Eigen::Isometry3d out = T;
  if (angle > 1e-12) out.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * T.linear();
  out.translation() = T.translation() + xi.tail<3>();
  // Re-orthonormalise so rounding never accumulates.
  out.linear() = Eigen::Quaterniond(out.linear()).normalized().toRotationMatrix();
  return out;
}

// J = [p x d, d]: the derivative of d . (exp(xi) p) for a left-multiplied twist xi = (omega, v). Written out
// because GCC 12 flags Eigen's vectorised float cross product with a false -Warray-bounds.
inline void twist_row(const Eigen::Vector3f& p, const Eigen::Vector3f& d, Eigen::Matrix<float, 6, 1>& J) {
  J[0] = p.y() * d.z() - p.z() * d.y();
  J[1] = p.z() * d.x() - p.x() * d.z();
  J[2] = p.x() * d.y() - p.y() * d.x();
  J[3] = d.x();
  J[4] = d.y();
  J[5] = d.z();
}

inline Eigen::Vector3f bilinear(const cv::Mat3f& m, float x, float y) {
  const int x0 = static_cast<int>(x);
  const int y0 = static_cast<int>(y);
  const float fx = x - static_cast<float>(x0);
  const float fy = y - static_cast<float>(y0);
  const float* r0 = m.ptr<float>(y0) + 3 * x0;
  const float* r1 = m.ptr<float>(y0 + 1) + 3 * x0;
  const float w00 = (1 - fx) * (1 - fy);
  const float w01 = fx * (1 - fy);
  const float w10 = (1 - fx) * fy;
  const float w11 = fx * fy;
  return {r0[0] * w00 + r0[3] * w01 + r1[0] * w10 + r1[3] * w11, r0[1] * w00 + r0[4] * w01 + r1[1] * w10 + r1[4] * w11,
          r0[2] * w00 + r0[5] * w01 + r1[2] * w10 + r1[5] * w11};
}

double rotation_angle(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
}

}  // namespace

struct PoseTracker::Stats {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  int inliers = 0;
  int outliers = 0;  // valid, not gated, |r| above the inlier threshold
  int misses = 0;    // observation far behind the model (model predicts object where there is none)
  int occluded = 0;
  int holes = 0;
  int outside = 0;
  double sum_r2 = 0;
  // Lighting least squares over the depth inliers (upper triangle).
  Eigen::Matrix<double, 5, 5> light_AtA = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> light_Atb = Eigen::Matrix<double, 5, 1>::Zero();
  // Colour statistics over inliers, per channel: predicted m and observed I.
  double sw = 0;
  Eigen::Vector3d sm = Eigen::Vector3d::Zero(), si = Eigen::Vector3d::Zero(), smm = Eigen::Vector3d::Zero(),
                  sii = Eigen::Vector3d::Zero(), smi = Eigen::Vector3d::Zero();
};

PoseTracker::PoseTracker(ObjectMesh mesh, const PinholeCamera& cam, const Eigen::Isometry3d& T_H_C, TrackerConfig cfg)
    : mesh_(std::move(mesh)), cam_(cam), T_H_C_(T_H_C), T_C_H_(T_H_C.inverse()), cfg_(cfg) {
  validate_mesh(mesh_);
  if (!is_rigid(T_H_C)) throw std::invalid_argument("tracker: camera pose is not a rigid transform");
  if (cfg_.max_model_points < 50 || cfg_.iterations < 1 || cfg_.reinit_iterations < 2)
    throw std::invalid_argument("tracker: max_model_points >= 50 and iterations >= 1 required");
  radius_ = mesh_.bounding_radius();
  // Vertices bounding the silhouette: all of them up to a few thousand, else an even subsample (the margin
  // covers what a subsample misses).
  const size_t stride = std::max<size_t>(1, mesh_.vertices.size() / 3000);
  for (size_t i = 0; i < mesh_.vertices.size(); i += stride) roi_vertices_.push_back(mesh_.vertices[i]);
  build_hypotheses();
}

void PoseTracker::build_hypotheses() {
  hypotheses_.clear();
  axis_rotations_.clear();
  hypotheses_.push_back({Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()});
  const double angles[] = {30, -30, 60, -60, 90, -90, 180};
  // Turns about the hand's axes first (the modes turn the object about hand z and x, so a track lost
  // mid-action is most likely a turn about one of them), then about the camera's.
  const Eigen::Matrix3d R_C_H = T_C_H_.linear();
  for (double a : angles) {
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(a * M_PI / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      hypotheses_.push_back({R_C_H * R * R_C_H.transpose(), Eigen::Vector3d::Zero()});
    }
  }
  // Then the anchor's orientation shifted along each hand axis: a position prior can be off by more than
  // the wide fit travels (the cube sits on its stand 5 mm below tracker_sim's default prior; from there
  // the fit slid along the faces in view into a false lock in 2 of 60 stack runs). After the turns: a
  // re-acquisition starts from the last estimate's position (first: 150 frames for the 36 cases of
  // Tracker.ReacquiresACubeInTheRightTurn, against 119), and a first acquisition has time.
  for (int axis : {2, 0, 1}) {
    for (double s : {-1.0, 1.0}) {
      hypotheses_.push_back({Eigen::Matrix3d::Identity(), s * cfg_.reinit_offset_m * Eigen::Vector3d::Unit(axis)});
    }
  }
  for (double a : angles) {
    for (int axis = 0; axis < 3; ++axis) {
      hypotheses_.push_back(
          {Eigen::AngleAxisd(a * M_PI / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix(), Eigen::Vector3d::Zero()});
    }
  }
  // Global search set: the 24 proper rotations mapping axes to signed axes (box-like objects rest in them),
  // then uniformly random orientations from a fixed seed (spacing about 15 deg for 300).
  global_hypotheses_.clear();
  for (int perm = 0; perm < 6; ++perm) {
    static const int p[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) R(r, p[perm][r]) = (signs >> r) & 1 ? -1.0 : 1.0;
      if (R.determinant() > 0) axis_rotations_.push_back(R);
    }
  }
  global_hypotheses_ = axis_rotations_;
  std::mt19937_64 gen(12345);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int i = 0; i < cfg_.global_hypotheses; ++i) {
    const Eigen::Quaterniond q(nd(gen), nd(gen), nd(gen), nd(gen));
    global_hypotheses_.push_back(q.normalized().toRotationMatrix());
  }
}

Eigen::Matrix3d PoseTracker::hypothesis_rotation(size_t index) const {
  if (global_search_) return T_C_H_.linear() * global_hypotheses_[index % global_hypotheses_.size()];
  return hypotheses_[index % hypotheses_.size()].R * anchor_C_.linear();
}

void PoseTracker::initialize_search(const Eigen::Vector3d& prior_position_H) {
  if (!prior_position_H.allFinite()) throw std::invalid_argument("tracker: prior position is not finite");
  Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();
  prior.translation() = prior_position_H;
  initialize(prior);
  global_search_ = true;
}

void PoseTracker::initialize(const Eigen::Isometry3d& prior_pose_H) {
  if (!is_rigid(prior_pose_H)) throw std::invalid_argument("tracker: prior pose is not a rigid transform");
  anchor_C_ = T_C_H_ * prior_pose_H;
  estimate_C_ = anchor_C_;
  estimate_utime_ = 0;
  velocity_C_ = Eigen::Isometry3d::Identity();
  velocity_span_us_ = 0;
  state_ = TrackState::kInitializing;
  initialized_ = true;
  have_candidate_ = false;
  runners_up_.clear();
  global_search_ = false;
  next_hypothesis_ = 0;
  search_cycles_ = 0;
  top_hypotheses_.clear();
  good_reinit_frames_ = 0;
  bad_frames_ = 0;
}

double PoseTracker::prediction_spans(int64_t t) const {
  if (t <= 0 || estimate_utime_ <= 0 || velocity_span_us_ <= 0) return 1.0;
  const double spans = static_cast<double>(t - estimate_utime_) / static_cast<double>(velocity_span_us_);
  return std::clamp(spans, 0.0, cfg_.max_prediction_spans);
}

Eigen::Isometry3d PoseTracker::predict(double k) const {
  if (!(k > 0)) return estimate_C_;
  const Eigen::AngleAxisd aa(velocity_C_.linear());
  Eigen::Isometry3d v = Eigen::Isometry3d::Identity();
  v.linear() = Eigen::AngleAxisd(aa.angle() * k, aa.axis()).toRotationMatrix();
  // Rotate about the object's centre, then translate.
  const Eigen::Vector3d c = estimate_C_.translation();
  const Eigen::Vector3d dc = (velocity_C_ * c) - c;
  v.translation() = c + k * dc - v.linear() * c;
  return v * estimate_C_;
}

cv::Rect PoseTracker::requested_roi(int64_t capture_utime) const {
  if (!initialized_) return cam_.full();
  if (state_ == TrackState::kTracking) {
    // The predicted silhouette's bounding box (from the mesh's vertices) plus a margin: about a third of the
    // bounding sphere's square for a cube, and both camera and tracker cost scale with it.
    const Eigen::Isometry3d pred = predict(prediction_spans(capture_utime));
    const Eigen::Isometry3f T = pred.cast<float>();
    float x0 = 1e9F, y0 = 1e9F, x1 = -1e9F, y1 = -1e9F;
    for (const Eigen::Vector3f& v : roi_vertices_) {
      const Eigen::Vector3f p = T * v;
      if (p.z() < 0.05F) return sphere_roi(cam_, pred.translation(), radius_, cfg_.roi_margin_px);
      const float u = static_cast<float>(cam_.fx) * p.x() / p.z();
      const float w = static_cast<float>(cam_.fy) * p.y() / p.z();
      x0 = std::min(x0, u);
      x1 = std::max(x1, u);
      y0 = std::min(y0, w);
      y1 = std::max(y1, w);
    }
    const int m = cfg_.roi_margin_px;
    const cv::Rect r(static_cast<int>(std::floor(x0 + cam_.cx)) - m, static_cast<int>(std::floor(y0 + cam_.cy)) - m,
                     static_cast<int>(std::ceil(x1 - x0)) + 2 * m + 2, static_cast<int>(std::ceil(y1 - y0)) + 2 * m + 2);
    return r & cam_.full();
  }
  // Searching: a generous window around where the object was last seen.
  const cv::Rect r = sphere_roi(cam_, anchor_C_.translation(), 2.5 * radius_, cfg_.roi_margin_px);
  return r.empty() ? cam_.full() : r;
}

void PoseTracker::prepare_observation(const RgbdFrame& frame) {
  obs_roi_ = frame.roi & cam_.full();
  if (obs_roi_.width < 4 || obs_roi_.height < 4) {
    obs_roi_ = cv::Rect();
    return;
  }
  frame.colour(obs_roi_).convertTo(image_, CV_32F);
  cv::GaussianBlur(image_, image_, cv::Size(0, 0), cfg_.blur_sigma_px, cfg_.blur_sigma_px, cv::BORDER_REPLICATE);
  cv::Sobel(image_, grad_x_, CV_32F, 1, 0, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
  cv::Sobel(image_, grad_y_, CV_32F, 0, 1, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
}

void PoseTracker::sample_model(const Eigen::Isometry3d& T_C_O, const cv::Rect& read_roi) {
  samples_.clear();
  const cv::Rect roi = sphere_roi(cam_, T_C_O.translation(), radius_, 1) & read_roi;
  zbuf_.reset(cam_, roi);
  if (roi.area() <= 0) return;
  const Eigen::Isometry3f T = T_C_O.cast<float>();
  verts_C_.resize(mesh_.vertices.size());
  for (size_t i = 0; i < mesh_.vertices.size(); ++i) verts_C_[i] = T * mesh_.vertices[i];
  zbuf_.draw(verts_C_, mesh_.triangles, 0, mesh_.closed);
  int visible = 0;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const int* row = zbuf_.id().ptr<int>(y);
    for (int x = roi.x; x < roi.x + roi.width; ++x) visible += row[x] >= 0 ? 1 : 0;
  }
  if (visible == 0) return;
  const int budget = max_points_ > 0 ? max_points_ : cfg_.max_model_points;
  const int stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(visible) / budget))));
  const Eigen::Matrix3f R = T.linear();
  for (int y = roi.y + stride / 2; y < roi.y + roi.height; y += stride) {
    const int* row = zbuf_.id().ptr<int>(y);
    for (int x = roi.x + stride / 2; x < roi.x + roi.width; x += stride) {
      const int id = row[x];
      if (id < 0) continue;
      const int tri = id & kTriangleMask;
      const Eigen::Vector3i& t = mesh_.triangles[static_cast<size_t>(tri)];
      const cv::Vec2f bw = zbuf_.bary()(y, x);
      const Eigen::Vector3f b(1.0F - bw[0] - bw[1], bw[0], bw[1]);
      Sample s;
      s.p_O = b[0] * mesh_.vertices[static_cast<size_t>(t[0])] + b[1] * mesh_.vertices[static_cast<size_t>(t[1])] +
              b[2] * mesh_.vertices[static_cast<size_t>(t[2])];
      s.n_O = (b[0] * mesh_.normals[static_cast<size_t>(t[0])] + b[1] * mesh_.normals[static_cast<size_t>(t[1])] +
               b[2] * mesh_.normals[static_cast<size_t>(t[2])])
                  .normalized();
      const Eigen::Vector3f ray = (T * s.p_O).normalized();
      float cosv = (R * s.n_O).dot(ray);
      if (cosv > 0) {  // a visible surface faces the camera: fix normals a file got inverted
        s.n_O = -s.n_O;
      } else {
        cosv = -cosv;
      }
      const Eigen::Vector3f albedo = mesh_.albedo(tri, b[0], b[1], b[2]);
      s.albedo = Eigen::Vector3f(albedo[2], albedo[1], albedo[0]);
      // Grazing views: texture foreshortened and shading least certain.
      s.colour_weight = std::clamp((cosv - 0.25F) / 0.4F, 0.0F, 1.0F);
      samples_.push_back(s);
    }
  }
}

void PoseTracker::accumulate(const Eigen::Isometry3d& T_C_O, double occ_gate, double bg_gate, bool use_colour,
                             const RgbdFrame& frame, Stats& st) const {
  const Eigen::Matrix3f R = T_C_O.linear().cast<float>();
  const Eigen::Vector3f t = T_C_O.translation().cast<float>();  // also the centre of rotation
  const auto fx = static_cast<float>(cam_.fx);
  const auto fy = static_cast<float>(cam_.fy);
  const auto cx = static_cast<float>(cam_.cx);
  const auto cy = static_cast<float>(cam_.cy);
  const int rx0 = obs_roi_.x;
  const int ry0 = obs_roi_.y;
  const int rx1 = obs_roi_.x + obs_roi_.width;
  const int ry1 = obs_roi_.y + obs_roi_.height;
  const auto huber_d = static_cast<float>(cfg_.huber_depth_m);
  const auto huber_c = static_cast<float>(cfg_.huber_colour);
  const float wd = static_cast<float>(1.0 / (cfg_.depth_sigma_m * cfg_.depth_sigma_m));
  const float wc = static_cast<float>(1.0 / (cfg_.colour_sigma * cfg_.colour_sigma));
  const auto inlier = static_cast<float>(cfg_.inlier_m);
  const Eigen::Matrix<float, 5, 1> light = light_.cast<float>();
  // Accumulate in float 6x6 blocks per point; sum in double for stability.
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
  for (const Sample& s : samples_) {
    const Eigen::Vector3f p = R * s.p_O + t;
    const Eigen::Vector3f n = R * s.n_O;
    if (n.dot(p) >= 0 || p.z() < 0.05F) continue;  // turned away from the camera
    const float iz = 1.0F / p.z();
    const float u = fx * p.x() * iz + cx;
    const float v = fy * p.y() * iz + cy;
    const int ui = static_cast<int>(std::lround(u));
    const int vi = static_cast<int>(std::lround(v));
    if (ui < rx0 || ui >= rx1 || vi < ry0 || vi >= ry1) {
      ++st.outside;
      continue;
    }
    const uint16_t d = frame.depth_mm(vi, ui);
    if (d == 0) {
      ++st.holes;
      continue;
    }
    const float z_obs = static_cast<float>(d) * 0.001F;
    const float dz = z_obs - p.z();
    if (dz < -occ_gate) {
      ++st.occluded;
      continue;
    }
    if (dz > bg_gate) {
      ++st.misses;
      continue;
    }
    const Eigen::Vector3f q(z_obs * (static_cast<float>(ui) - cx) / fx, z_obs * (static_cast<float>(vi) - cy) / fy,
                            z_obs);
    const float r = n.dot(p - q);
    const float ar = std::abs(r);
    if (ar < inlier) {
      ++st.inliers;
      st.sum_r2 += static_cast<double>(r) * r;
    } else {
      ++st.outliers;
    }
    if (ar > 3.0F * huber_d) continue;  // far outliers (silhouette, contact pads) get no say at all
    const float w = (ar < huber_d ? 1.0F : huber_d / ar) * wd;
    Eigen::Matrix<float, 6, 1> J;
    const Eigen::Vector3f arm = p - t;
    twist_row(arm, n, J);
    const Eigen::Matrix<double, 6, 1> Jd = J.cast<double>();
    // A plain fixed-size outer product: Eigen unrolls it; rankUpdate on a 6x6 goes through its generic
    // kernel and cost 13 % of a frame (perf, tracker_eval).
    H.noalias() += (Jd * static_cast<double>(w)) * Jd.transpose();
    g.noalias() += Jd * static_cast<double>(w * r);

    // Photometric term at the exact projection (bilinear), only where depth confirmed the object.
    const float lx = u - static_cast<float>(rx0);
    const float ly = v - static_cast<float>(ry0);
    if (ar >= inlier || lx < 0 || ly < 0 || lx >= static_cast<float>(obs_roi_.width - 1) ||
        ly >= static_cast<float>(obs_roi_.height - 1))
      continue;
    const Eigen::Vector3f I = bilinear(image_, lx, ly);
    const float cosv = std::max(0.0F, -n.dot(p) * iz / std::sqrt(1.0F + (p.x() * p.x() + p.y() * p.y()) * iz * iz));
    const float shade = light[0] + light[1] * cosv + light[2] * n.x() + light[3] * n.y() + light[4] * n.z();
    const Eigen::Vector3f pred = s.albedo * shade;
    const Eigen::Vector3d md = pred.cast<double>();
    const Eigen::Vector3d id = I.cast<double>();
    {
      // One row per colour channel, albedo_c * [1, cos, n]: their normal equations sum to one outer product
      // weighted by sum_c albedo_c^2, and a right-hand side weighted by sum_c albedo_c * I_c.
      Eigen::Matrix<double, 5, 1> row;
      row << 1.0, cosv, n.x(), n.y(), n.z();
      const Eigen::Vector3d a = s.albedo.cast<double>();
      st.light_AtA.noalias() += (row * a.squaredNorm()) * row.transpose();
      st.light_Atb += row * a.dot(id);
    }
    st.sw += 1;
    st.sm += md;
    st.si += id;
    st.smm += md.cwiseProduct(md);
    st.sii += id.cwiseProduct(id);
    st.smi += md.cwiseProduct(id);
    if (!use_colour || s.colour_weight <= 0) continue;
    const Eigen::Vector3f gx = bilinear(grad_x_, lx, ly);
    const Eigen::Vector3f gy = bilinear(grad_y_, lx, ly);
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3f G(gx[c] * fx * iz, gy[c] * fy * iz, -(gx[c] * fx * p.x() + gy[c] * fy * p.y()) * iz * iz);
      const float rc = I[c] - pred[c];
      const float arc = std::abs(rc);
      const float w2 = (arc < huber_c ? 1.0F : huber_c / arc) * wc * s.colour_weight;
      twist_row(arm, G, J);
      const Eigen::Matrix<double, 6, 1> Jc = J.cast<double>();
      H.noalias() += (Jc * static_cast<double>(w2)) * Jc.transpose();
      g.noalias() += Jc * static_cast<double>(w2 * rc);
    }
  }
  st.H += H;
  st.g += g;
}

PoseTracker::Registration PoseTracker::register_pose(const Eigen::Isometry3d& start, int iterations, bool wide,
                                                     const RgbdFrame& frame, bool allow_colour) {
  Registration out;
  Eigen::Isometry3d T = start;
  sample_model(T, obs_roi_);
  const int depth_only = wide ? iterations / 2 : 0;
  light_ << 255.0 * cfg_.ambient, 255.0 * cfg_.diffuse, 0.0, 0.0, 0.0;
  const Eigen::Matrix<double, 5, 1> light_prior = light_;
  Stats st;
  for (int it = 0; it <= iterations; ++it) {
    if (wide && it == depth_only) sample_model(T, obs_roi_);  // the visible surface changed after a big move
    const bool coarse = it < depth_only;
    st = Stats();
    const double occ = coarse ? cfg_.reinit_gate_m : cfg_.occlusion_gate_m;
    const double bg = coarse ? cfg_.reinit_gate_m : cfg_.background_gate_m;
    accumulate(T, occ, bg, allow_colour && cfg_.use_colour && !coarse && it < iterations, frame, st);
    // Lighting (exposure, ring light, one unknown directional light) over the depth inliers; the ridge keeps
    // it near the ring-light model when the visible surface cannot tell the terms apart.
    if (st.sw > 20) {
      Eigen::Matrix<double, 5, 5> A = st.light_AtA;
      Eigen::Matrix<double, 5, 1> b = st.light_Atb;
      const double k = st.sw;
      const double ridge[5] = {1e-3, 1e-3, cfg_.light_ridge, cfg_.light_ridge, cfg_.light_ridge};
      for (int i = 0; i < 5; ++i) {
        A(i, i) += ridge[i] * k;
        b[i] += ridge[i] * k * (i < 2 ? light_prior[i] : 0.0);
      }
      const Eigen::Matrix<double, 5, 1> l = A.ldlt().solve(b);
      if (l.allFinite()) light_ = l;
    }
    if (it == iterations) break;  // final pass only measures
    if (st.inliers + st.outliers < 12) break;
    Matrix6d H = st.H;
    Vector6d gvec = st.g;
    // Weak motion prior toward the start pose (the prediction): directions the images cannot see (a smooth
    // object's spin in depth) stay where the motion model put them instead of following noise.
    const Eigen::AngleAxisd dr(T.linear() * start.linear().transpose());
    const Eigen::Vector3d dw = dr.angle() * dr.axis();
    const Eigen::Vector3d dt = T.translation() - start.translation();
    // Depth-only iterations cannot see a slide along a face seen alone: hold translation harder there.
    const double prior_t = coarse ? cfg_.coarse_prior_translation : cfg_.prior_translation;
    for (int k = 0; k < 3; ++k) {
      H(k, k) += cfg_.prior_rotation;
      H(k + 3, k + 3) += prior_t;
    }
    gvec.head<3>() += cfg_.prior_rotation * dw;
    gvec.tail<3>() += prior_t * dt;
    const double lambda = cfg_.damping * H.diagonal().maxCoeff() + 1e-9;
    H.diagonal().array() += lambda;
    const Vector6d xi = H.ldlt().solve(-gvec);
    if (!xi.allFinite()) break;
    // Clamp a single step (protects against a degenerate system).
    Vector6d step = xi;
    const double rot = step.head<3>().norm();
    if (rot > 0.2) step.head<3>() *= 0.2 / rot;
    const double tr = step.tail<3>().norm();
    if (tr > 0.01) step.tail<3>() *= 0.01 / tr;
    T = apply_update(step, T);
    if (!wide && rot < 1e-4 && tr < 1e-5) {  // 0.006 deg, 0.01 mm: converged
      st = Stats();
      accumulate(T, cfg_.occlusion_gate_m, cfg_.background_gate_m, false, frame, st);
      break;
    }
  }
  out.T_C_O = T;
  out.n_samples = static_cast<int>(samples_.size());
  out.n_inliers = st.inliers;
  out.n_occluded = st.occluded;
  out.residual_mm = st.inliers > 0 ? 1000.0 * std::sqrt(st.sum_r2 / st.inliers) : 0.0;
  const int contradict = st.misses + st.outliers;
  const double support = static_cast<double>(st.inliers) / std::max(1, st.inliers + contradict);
  const double visible = out.n_samples > 0
                             ? static_cast<double>(out.n_samples - st.occluded - st.outside) / out.n_samples
                             : 0.0;
  double colour_factor = 1.0;
  out.ncc = 1.0;
  if (st.sw > 20) {
    // Joint NCC over the three channels (each mean-removed).
    const Eigen::Vector3d mm = st.sm / st.sw;
    const Eigen::Vector3d mi = st.si / st.sw;
    const double var_m = (st.smm / st.sw - mm.cwiseProduct(mm)).sum();
    const double var_i = (st.sii / st.sw - mi.cwiseProduct(mi)).sum();
    const double cov = (st.smi / st.sw - mm.cwiseProduct(mi)).sum();
    // A textured model over a flat observation (a dark palm, a finger) is a mismatch, not "no information":
    // the sensor-noise floor in the denominator keeps that NCC near zero.
    if (var_m > 75.0) {
      out.ncc = cov / std::sqrt(var_m * (var_i + 12.0));
      colour_factor = std::clamp((out.ncc - 0.4) / 0.4, 0.0, 1.0);
    }
  }
  out.support = support;
  out.quality = support * std::clamp(visible / 0.3, 0.0, 1.0) * colour_factor;
  return out;
}

TrackResult PoseTracker::make_result(const Registration& r, bool accepted) const {
  TrackResult res;
  res.state = state_;
  res.pose_H = T_H_C_ * (state_ == TrackState::kInitializing && !accepted ? r.T_C_O : estimate_C_);
  res.quality = r.quality;
  res.residual_mm = r.residual_mm;
  res.n_inliers = r.n_inliers;
  res.n_samples = r.n_samples;
  res.n_occluded = r.n_occluded;
  res.colour_ncc = r.ncc;
  res.accepted = accepted;
  return res;
}

PoseTracker::Registration PoseTracker::search_global(const RgbdFrame& frame) {
  // Score a slice of the orientation set: a cheap depth-only fit (few samples and iterations) settles each
  // on the shape, then the quality's colour agreement tells which face is which; keep the best few and
  // refine them with the full registration after each sweep.
  Registration refined;
  max_points_ = cfg_.search_model_points;
  for (int k = 0; k < cfg_.global_scores_per_frame; ++k) {
    Eigen::Isometry3d start = anchor_C_;
    start.linear() = hypothesis_rotation(next_hypothesis_);
    const Registration r = register_pose(start, 6, true, frame, /*allow_colour=*/false);
    top_hypotheses_.emplace_back(r.quality, r.T_C_O);
    std::sort(top_hypotheses_.begin(), top_hypotheses_.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    if (static_cast<int>(top_hypotheses_.size()) > cfg_.global_keep) top_hypotheses_.resize(static_cast<size_t>(cfg_.global_keep));
    if (++next_hypothesis_ >= global_hypotheses_.size()) {
      next_hypothesis_ = 0;
      max_points_ = 0;
      for (const auto& h : top_hypotheses_) {
        const Registration r2 = register_pose(h.second, cfg_.reinit_iterations, true, frame);
        if (r2.quality > refined.quality || refined.n_samples == 0) refined = r2;
      }
      top_hypotheses_.clear();
      break;
    }
  }
  max_points_ = 0;
  return refined;
}

PoseTracker::Registration PoseTracker::disambiguate(const Registration& found, const RgbdFrame& frame) {
  auto turn_from_anchor = [&](const Registration& r) {
    return rotation_angle(r.T_C_O.linear() * anchor_C_.linear().transpose());
  };
  // Found near the last estimate (a start from a good prior, a short loss): the motion prior decides, and a
  // turn of it is not considered (colour alone once preferred a 180 deg turn of a cube's correct start).
  if (turn_from_anchor(found) < cfg_.disambiguate_min_turn_deg * M_PI / 180.0) return found;
  // The pose and each of its turns registered alike, so their colour matches compare fairly.
  std::vector<Registration> fits;
  for (const Eigen::Matrix3d& S : axis_rotations_) {
    Eigen::Isometry3d start = found.T_C_O;
    start.linear() = found.T_C_O.linear() * S;
    const Registration r = register_pose(start, cfg_.reinit_iterations, false, frame);
    if (r.n_inliers >= cfg_.min_inliers && r.support >= cfg_.reinit_min_support) fits.push_back(r);
  }
  if (fits.empty()) return found;
  double best_ncc = -1.0;
  for (const Registration& r : fits) best_ncc = std::max(best_ncc, r.ncc);
  // Colour decides; where it cannot (matches within 0.03, e.g. only plain faces in view), the turn
  // nearest the last estimate does.
  const Registration* best = &fits.front();
  double best_turn = 1e9;
  for (const Registration& r : fits) {
    if (r.ncc < best_ncc - 0.03) continue;
    const double turn = turn_from_anchor(r);
    if (turn < best_turn) {
      best_turn = turn;
      best = &r;
    }
  }
  return *best;
}

void PoseTracker::keep_runners_up(const Registration& best, std::vector<Registration> others) {
  runners_up_.clear();
  if (cfg_.search_candidates <= 1) return;
  std::sort(others.begin(), others.end(), [](const Registration& a, const Registration& b) { return a.quality > b.quality; });
  // Distinct from the best and from each other (5 deg or 3 mm apart), and a fit at all (a first fit is
  // coarse: the right pose's once scored 0.29 from the stand-side start, below a false lock's 0.52).
  auto distinct = [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.translation() - b.translation()).norm() > 0.003 ||
           rotation_angle(a.linear() * b.linear().transpose()) > 5.0 * M_PI / 180.0;
  };
  for (const Registration& r : others) {
    if (static_cast<int>(runners_up_.size()) + 1 >= cfg_.search_candidates) break;
    if (r.quality <= 0.0 || !distinct(r.T_C_O, best.T_C_O)) continue;
    bool is_new = true;
    for (const Eigen::Isometry3d& k : runners_up_) is_new = is_new && distinct(r.T_C_O, k);
    if (is_new) runners_up_.push_back(r.T_C_O);
  }
}

TrackResult PoseTracker::update(const RgbdFrame& frame) {
  if (!initialized_) throw std::logic_error("tracker: update() before initialize()");
  if (frame.depth_mm.rows != cam_.height || frame.depth_mm.cols != cam_.width || frame.colour.size() != frame.depth_mm.size())
    throw std::invalid_argument("tracker: frame size does not match the camera");
  prepare_observation(frame);

  if (state_ == TrackState::kTracking) {
    const double spans = prediction_spans(frame.capture_utime);
    const Eigen::Isometry3d pred = predict(cfg_.velocity_gain * spans);
    const Registration r = register_pose(pred, cfg_.iterations, false, frame);
    const Eigen::Isometry3d delta = r.T_C_O * estimate_C_.inverse();
    // The step limits bound how far the fit moved away from the prediction. After a gap (more than two
    // spans) the prediction is a guess, so the fit must also be as good as a re-acquisition's: a fit of
    // quality 0.40 was accepted 70 deg off after a 200 ms stall during a swing.
    const double step_m = (r.T_C_O.translation() - pred.translation()).norm();
    const double step_deg = rotation_angle((r.T_C_O * pred.inverse()).linear()) * 180.0 / M_PI;
    const double min_quality = spans > 2.0 ? std::max(cfg_.lost_quality, cfg_.reinit_quality) : cfg_.lost_quality;
    const bool bad = r.quality < min_quality || r.n_inliers < cfg_.min_inliers || step_m > cfg_.max_step_m ||
                     step_deg > cfg_.max_step_deg;
    if (!bad) {
      velocity_C_ = delta;
      velocity_span_us_ = frame.capture_utime > 0 && estimate_utime_ > 0 ? frame.capture_utime - estimate_utime_ : 0;
      estimate_C_ = r.T_C_O;
      estimate_utime_ = frame.capture_utime;
      bad_frames_ = 0;
      return make_result(r, true);
    }
    velocity_C_ = Eigen::Isometry3d::Identity();
    if (++bad_frames_ >= cfg_.lost_after_bad_frames) {
      state_ = TrackState::kLost;
      anchor_C_ = estimate_C_;
      have_candidate_ = false;
      runners_up_.clear();
      next_hypothesis_ = 0;
      search_cycles_ = 0;
      global_search_ = false;
      good_reinit_frames_ = 0;
    }
    return make_result(r, false);
  }

  // Searching (initialising or re-initialising): track the best candidate and try a few new hypotheses.
  if (state_ == TrackState::kLost) state_ = TrackState::kReinit;
  Registration best;
  bool have_best = false;
  std::vector<Registration> others;  // this frame's fits that did not win
  if (have_candidate_) {
    best = register_pose(candidate_C_, cfg_.iterations, false, frame);
    have_best = true;
  }
  const Eigen::Vector3d centre = anchor_C_.translation();
  // A candidate that qualified has had its axis turns compared: another pose replaces it only with a
  // clearly better colour match (a box's turns all fit the depth, so quality alone would flip between them).
  const bool settled = have_candidate_ && good_reinit_frames_ > 0 && cfg_.disambiguate_axes;
  auto better = [&](const Registration& r) {
    if (!have_best) return true;
    if (settled) return r.quality >= best.quality && r.ncc > best.ncc + 0.03;
    return r.quality > best.quality;
  };
  auto consider = [&](const Registration& r) {
    if (better(r)) {
      if (have_best) others.push_back(best);
      best = r;
      have_best = true;
    } else {
      others.push_back(r);
    }
  };
  for (const Eigen::Isometry3d& c : runners_up_) consider(register_pose(c, cfg_.iterations, false, frame));
  if (global_search_) {
    const Registration r = search_global(frame);
    if (r.n_samples > 0) consider(r);
  }
  for (int k = 0; k < (global_search_ ? 0 : cfg_.reinit_hypotheses_per_frame); ++k) {
    Eigen::Isometry3d start = anchor_C_;
    start.linear() = hypothesis_rotation(next_hypothesis_);
    start.translation() = centre + T_C_H_.linear() * hypotheses_[next_hypothesis_ % hypotheses_.size()].offset_H;
    const size_t count = global_search_ ? global_hypotheses_.size() : hypotheses_.size();
    if (++next_hypothesis_ >= count) {
      next_hypothesis_ = 0;
      // Two unsuccessful sweeps around the last estimate: widen to the global set.
      if (++search_cycles_ >= 2 && !global_search_) {
        global_search_ = true;
        top_hypotheses_.clear();
      }
    }
    consider(register_pose(start, cfg_.reinit_iterations, true, frame));
  }
  if (!have_best) return make_result(Registration{}, false);
  candidate_C_ = best.T_C_O;
  have_candidate_ = true;
  keep_runners_up(best, std::move(others));
  // Acquiring asks more than keeping: a pose that explains only part of what it should see (the rest
  // excused as occluded or missing) is not accepted.
  auto qualifies = [&](const Registration& r) {
    return r.quality >= cfg_.reinit_quality && r.n_inliers >= cfg_.min_inliers && r.support >= cfg_.reinit_min_support;
  };
  if (qualifies(best) && good_reinit_frames_ == 0 && cfg_.disambiguate_axes) {
    best = disambiguate(best, frame);
    candidate_C_ = best.T_C_O;
  }
  good_reinit_frames_ = qualifies(best) ? good_reinit_frames_ + 1 : 0;
  if (good_reinit_frames_ >= cfg_.reinit_good_frames) {
    state_ = TrackState::kTracking;
    global_search_ = false;
    runners_up_.clear();
    estimate_C_ = best.T_C_O;
    estimate_utime_ = frame.capture_utime;
    velocity_C_ = Eigen::Isometry3d::Identity();
    velocity_span_us_ = 0;
    bad_frames_ = 0;
    return make_result(best, true);
  }
  return make_result(best, false);
}

}  // namespace fg::tracker_sim
