#include "fg/modes/characterize.hpp"

#include "fg/modes/model_q_modes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace fg::modes {

namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d axis_of(Mode m) {
  switch (m) {
    case Mode::kRotZ: return Eigen::Vector3d::UnitZ();
    case Mode::kRotX: return Eigen::Vector3d::UnitX();
    case Mode::kTransY: return Eigen::Vector3d::UnitY();
    case Mode::kTransZ: return Eigen::Vector3d::UnitZ();
    default: return Eigen::Vector3d::Zero();
  }
}

bool is_rotation(Mode m) { return m == Mode::kRotZ || m == Mode::kRotX; }

// One simulated run: rig + executor, with truth bookkeeping for scoring.
class Session {
 public:
  Session(const CharacterizeOptions& o, uint64_t seed, const Variation& v, const fg::sim::Pose* start)
      : o_(o) {
    RigConfig rc;
    rc.object = o.object;
    rc.models_dir = o.models_dir;
    rc.scene_file = o.scene_file;
    rc.seed = seed;
    rc.noise_enabled = o.noise;
    if (o.min_latency_frames > 0) {
      rc.noise.min_latency_frames = o.min_latency_frames;
      rc.noise.max_latency_frames = std::max(o.min_latency_frames, o.max_latency_frames);
    }
    rc.variation = v;
    rc.gait = o.gait;
    rig_ = std::make_unique<SimRig>(rc);
    om_ = rig_->object_model();
    ex_ = std::make_unique<ModelQExecutor>(om_, rig_->gait_config());
    if (o.trace && o.log) {
      ex_->set_trace([this](const std::string& s) {
        // A phase's end also says where each pad grips the object (truth, for diagnosis only).
        o_.log("    # " + s + (s.find(" end ") != std::string::npos ? pad_contacts() : std::string()));
      });
    }
    if (start != nullptr) rig_->reset(*start);
    q_canon_ = truth_q();
  }

  SimRig& rig() { return *rig_; }
  ModelQExecutor& ex() { return *ex_; }

  Eigen::Quaterniond truth_q() const { return to_eigen(rig_->sim().object_state().pose.orientation); }
  Eigen::Vector3d truth_com() const {
    const auto s = rig_->sim().object_state();
    const Eigen::Vector3d p(s.pose.position[0], s.pose.position[1], s.pose.position[2]);
    return p + to_eigen(s.pose.orientation) * om_.com_in_object;
  }
  bool dropped() const { return rig_->sim().dropped(); }
  const Eigen::Quaterniond& canonical_q() const { return q_canon_; }

  // Height of each pad's contact with the object above its centre of mass, mm (truth; "-" without
  // contact). A pad that grips a round object below its centre pushes it up as it closes: the sphere's
  // creep up the pads (controller/modes/README.md, Known limits) shows here.
  std::string pad_contacts() const {
    const Eigen::Vector3d c = truth_com();
    std::string out = " | truth: pad contacts above the com";
    for (int f = 1; f <= 4; ++f) {
      fg::sim::Vec3 p{};
      char buf[32];
      if (rig_->sim().pad_contact_point(f, &p)) {
        std::snprintf(buf, sizeof buf, " %d:%+.1f", f, 1e3 * (p[2] - c.z()));
      } else {
        std::snprintf(buf, sizeof buf, " %d:-", f);
      }
      out += buf;
    }
    return out + " mm";
  }

  // What the frames of this run say it is doing (the block; then the step).
  void set_label(const std::string& label) { label_ = label; }

  // Every control tick from here on goes into *out (truth, estimate, mode), until set to nullptr.
  void record_into(std::vector<TracePoint>* out) { record_ = out; }

  // The rig's observer: a frame when one is due (o_.frames), captioned with the label and the phase; the
  // tick into the recording.
  std::function<void(const TickInfo&)> observer() {
    if (!o_.frames && record_ == nullptr) return {};
    return [this](const TickInfo& t) {
      if (o_.frames) o_.frames->maybe_capture(rig_->sim(), label_ + " | " + ex_->phase());
      if (record_ != nullptr) {
        TracePoint p;
        p.t = t.time;
        p.truth_q = to_eigen(t.truth.pose.orientation);
        p.truth_p = Eigen::Vector3d(t.truth.pose.position[0], t.truth.pose.position[1], t.truth.pose.position[2]);
        p.has_estimate = t.estimate.valid;
        p.est_q = t.estimate.orientation;
        p.est_p = t.estimate.position;
        p.mode = mode_;
        record_->push_back(p);
      }
    };
  }

  bool grasp(std::string* why) {
    const std::string block = label_;
    label_ = block + ": grasp";
    const StepResult r = rig_->grasp(*ex_, 15.0, observer());
    label_ = block;
    if (r.status != Status::kDone || dropped()) {
      if (why) *why = r.status == Status::kFailed ? r.failure : (dropped() ? "dropped" : "grasp timed out");
      return false;
    }
    q_start_ = truth_q();
    com_start_ = truth_com();
    return true;
  }

  StepRecord step(Mode m, double magnitude) {
    StepRecord s;
    s.object = o_.object;
    s.mode = m;
    s.requested = magnitude;
    const Eigen::Quaterniond q0 = truth_q();
    const Eigen::Vector3d c0 = truth_com();
    const double t0 = rig_->sim().time();
    const int64_t g0 = ex_->regrasps();
    Action a;
    a.mode = m;
    a.magnitude = magnitude;
    const std::string block = label_;
    char what[64];
    std::snprintf(what, sizeof(what), ": %s %+.1f %s", mode_name(m), is_rotation(m) ? magnitude / kDeg : magnitude * 1e3,
                  is_rotation(m) ? "deg" : "mm");
    label_ = block + what;
    mode_ = m;
    const StepResult r = rig_->act(*ex_, a, 60.0, observer());
    mode_ = Mode::kNone;
    label_ = block;
    s.duration = rig_->sim().time() - t0;
    s.twist = relative_twists(truth_q(), q0);
    s.dpos = truth_com() - c0;
    s.achieved = is_rotation(m) ? s.twist.dot(axis_of(m)) : s.dpos.dot(axis_of(m));
    s.ok = r.status == Status::kDone;
    s.dropped = dropped() || (r.status == Status::kFailed && r.failure.find("dropped") != std::string::npos);
    if (r.status == Status::kFailed) s.failure = r.failure;
    if (r.status == Status::kRunning) s.failure = "timed out";
    s.regrasps = ex_->regrasps() - g0;
    s.tilt_after = tilt_from_square(truth_q());
    s.tilt_xy = tilt_about_xy(truth_q());
    return s;
  }

  const Eigen::Vector3d& com_start() const { return com_start_; }

 private:
  const CharacterizeOptions& o_;
  std::unique_ptr<SimRig> rig_;
  std::unique_ptr<ModelQExecutor> ex_;
  ObjectModel om_;
  Eigen::Quaterniond q_canon_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_start_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d com_start_ = Eigen::Vector3d::Zero();
  std::string label_;
  std::vector<TracePoint>* record_ = nullptr;
  Mode mode_ = Mode::kNone;
};

void say(const CharacterizeOptions& o, const std::string& s) {
  if (o.log) o.log(s);
}

std::string fmt(const char* f, double a = 0, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), f, a, b, c, d);
  return buf;
}

std::string step_line(const StepRecord& s) {
  char buf[320];
  const bool rot = is_rotation(s.mode);
  const double k = rot ? 1.0 / kDeg : 1e3;
  std::snprintf(buf, sizeof(buf),
                "  %-6s asked %7.2f got %7.2f %s  twist(%.1f %.1f %.1f) deg  dpos(%.1f %.1f %.1f) mm  tilt %.1f deg (x %.1f y %.1f)  %.2f s%s%s",
                mode_name(s.mode), s.requested * k, s.achieved * k, rot ? "deg" : "mm ", s.twist.x() / kDeg,
                s.twist.y() / kDeg, s.twist.z() / kDeg, s.dpos.x() * 1e3, s.dpos.y() * 1e3, s.dpos.z() * 1e3,
                s.tilt_after / kDeg, s.tilt_xy.x() / kDeg, s.tilt_xy.y() / kDeg, s.duration, s.ok ? "" : "  FAILED: ", s.ok ? "" : s.failure.c_str());
  return buf;
}

// Runs a block: fresh session, grasp, then the steps; stops at the first failure. Appends the records.
struct BlockResult {
  std::vector<StepRecord> steps;
  std::vector<TracePoint> trajectory;  // with record: every control tick of the block
  bool grasped = false;
  bool dropped = false;
  int failures = 0;
};

BlockResult run_block(const CharacterizeOptions& o, const std::string& suite, const std::string& name,
                      const std::vector<std::pair<Mode, double>>& seq, uint64_t seed, int run = 0,
                      const Variation& v = {}, const fg::sim::Pose* start = nullptr, bool record = false) {
  BlockResult b;
  say(o, "block " + name);
  Session s(o, seed, v, start);
  s.set_label(name);
  if (record) s.record_into(&b.trajectory);
  std::string why;
  if (!s.grasp(&why)) {
    say(o, "  grasp FAILED: " + why);
    b.failures = 1;
    b.dropped = s.dropped();
    StepRecord rec;
    rec.suite = suite;
    rec.object = o.object;
    rec.seed = seed;
    rec.run = run;
    rec.index = -1;
    rec.failure = "grasp: " + why;
    rec.dropped = b.dropped;
    b.steps.push_back(rec);
    return b;
  }
  b.grasped = true;
  int i = 0;
  for (const auto& [m, mag] : seq) {
    StepRecord rec = s.step(m, mag);
    rec.suite = suite;
    rec.seed = seed;
    rec.run = run;
    rec.index = i++;
    say(o, step_line(rec));
    b.steps.push_back(rec);
    if (!rec.ok) {
      ++b.failures;
      b.dropped = b.dropped || rec.dropped;
      break;
    }
  }
  return b;
}

void accumulate(const std::vector<StepRecord>& steps, Mode m, double* pos, double* neg) {
  // Largest cumulative motion reached in each direction along consecutive steps of one mode.
  double cum = 0.0, lo = 0.0, hi = 0.0;
  for (const auto& s : steps) {
    if (s.mode != m || s.index < 0) continue;
    cum += s.achieved;
    hi = std::max(hi, cum);
    lo = std::min(lo, cum);
  }
  *pos = std::max(*pos, hi);
  // The negative run starts at the peak: what was reached going back from there.
  double peak = 0.0, back = 0.0;
  cum = 0.0;
  for (const auto& s : steps) {
    if (s.mode != m || s.index < 0) continue;
    cum += s.achieved;
    peak = std::max(peak, cum);
    back = std::max(back, peak - cum);
  }
  // Rotations: the run back from the peak counts as rotation in the negative direction. Translations:
  // the position reached below the start.
  const bool rot = m == Mode::kRotZ || m == Mode::kRotX;
  *neg = std::max(*neg, rot ? std::max(-lo, back) : -lo);
}

// A block's drops, failures, cumulative motion per mode and records, into the result.
void absorb_block(const BlockResult& b, CharacterizeResult* r) {
  r->drops += b.dropped ? 1 : 0;
  r->failures += b.failures;
  accumulate(b.steps, Mode::kRotZ, &r->yaw_pos, &r->yaw_neg);
  accumulate(b.steps, Mode::kRotX, &r->roll_pos, &r->roll_neg);
  accumulate(b.steps, Mode::kTransY, &r->y_pos, &r->y_neg);
  accumulate(b.steps, Mode::kTransZ, &r->z_pos, &r->z_neg);
  r->steps.insert(r->steps.end(), b.steps.begin(), b.steps.end());
}

// Simulated time per 90 deg of yaw and of roll, over the suite's completed steps of 80 deg or more.
void time_per_90(CharacterizeResult* r, const std::string& suite) {
  const double d90 = 90 * kDeg;
  double ty = 0, ny = 0, tr = 0, nr = 0;
  for (const auto& s : r->steps) {
    if (s.suite != suite || !s.ok || std::abs(s.requested) < 80 * kDeg) continue;
    if (s.mode == Mode::kRotZ) { ty += s.duration; ny += std::abs(s.achieved) / d90; }
    if (s.mode == Mode::kRotX) { tr += s.duration; nr += std::abs(s.achieved) / d90; }
  }
  r->yaw_s_per_90 = ny > 0 ? ty / ny : 0.0;
  r->roll_s_per_90 = nr > 0 ? tr / nr : 0.0;
}

Variation random_variation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Variation v;
  v.mass_scale = 1.0 + 0.15 * u(rng);
  v.object_friction_scale = 1.0 + 0.15 * u(rng);
  for (double& f : v.pad_friction_scale) f = 1.0 + 0.10 * u(rng);
  v.tendon_frictionloss = 0.1 * (1.0 + u(rng));  // 0-0.2 N
  return v;
}

// o.randomise: the variation of the run seeded `seed`, said in `name`; else none.
Variation run_variation(const CharacterizeOptions& o, uint64_t seed, std::string* name) {
  if (!o.randomise) return {};
  std::mt19937_64 rng(seed);
  const Variation v = random_variation(rng);
  char buf[160];
  std::snprintf(buf, sizeof(buf), " (mass x%.2f, friction x%.2f, pads x%.2f %.2f %.2f %.2f, tendon friction %.2f N)",
                v.mass_scale, v.object_friction_scale, v.pad_friction_scale[0], v.pad_friction_scale[1],
                v.pad_friction_scale[2], v.pad_friction_scale[3], v.tendon_frictionloss);
  *name += buf;
  return v;
}

fg::sim::Pose perturbed_start(const fg::sim::Pose& canonical, const Eigen::Quaterniond& dq, const Eigen::Vector3d& dp,
                              const ObjectModel& om) {
  // Rotate about the centre of mass, keep the centre of mass where the canonical start has it.
  const Eigen::Vector3d p0(canonical.position[0], canonical.position[1], canonical.position[2]);
  const Eigen::Quaterniond q0(canonical.orientation[0], canonical.orientation[1], canonical.orientation[2],
                              canonical.orientation[3]);
  const Eigen::Vector3d com = p0 + q0 * om.com_in_object + dp;
  const Eigen::Quaterniond q = (dq * q0).normalized();
  const Eigen::Vector3d p = com - q * om.com_in_object;
  fg::sim::Pose out;
  out.position = {p.x(), p.y(), p.z()};
  out.orientation = {q.w(), q.x(), q.y(), q.z()};
  return out;
}

}  // namespace

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::kRotZ: return "yaw";
    case Mode::kRotX: return "roll";
    case Mode::kTransY: return "y";
    case Mode::kTransZ: return "z";
    default: return "none";
  }
}

void run_steps_suite(const CharacterizeOptions& o, CharacterizeResult* r) {
  using M = Mode;
  const double d90 = 90 * kDeg;
  struct Block {
    std::string name;
    std::vector<std::pair<Mode, double>> seq;
  };
  std::vector<Block> blocks;
  // Yaw: each direction from a fresh canonical grasp (the pinch drifts along its axle by a few mm per
  // regrasp; five regrasps one way are within what the grasp tolerates, ten in a row are not always).
  {
    Block b{"yaw 5 x +90", {}};
    for (int i = 0; i < 5; ++i) b.seq.emplace_back(M::kRotZ, d90);
    blocks.push_back(b);
    Block c{"yaw 5 x -90", {}};
    for (int i = 0; i < 5; ++i) c.seq.emplace_back(M::kRotZ, -d90);
    blocks.push_back(c);
  }
  // Roll: each direction from a fresh canonical grasp too. (One block of +90 x5 then -90 x5 never got to
  // the sphere's negative rolls: its +90 rolls creep it up the pads until the second one stops, so the
  // worse direction read 0 deg for a hand that rolls it about 90 deg either way.)
  {
    Block b{"roll 5 x +90", {}};
    for (int i = 0; i < 5; ++i) b.seq.emplace_back(M::kRotX, d90);
    blocks.push_back(b);
    Block c{"roll 5 x -90", {}};
    for (int i = 0; i < 5; ++i) c.seq.emplace_back(M::kRotX, -d90);
    blocks.push_back(c);
  }
  {
    Block b{"yaw 6 x +5 then 6 x -5 deg", {}};
    for (int i = 0; i < 6; ++i) b.seq.emplace_back(M::kRotZ, 5 * kDeg);
    for (int i = 0; i < 6; ++i) b.seq.emplace_back(M::kRotZ, -5 * kDeg);
    blocks.push_back(b);
  }
  {
    Block b{"roll 4 x +15 then 4 x -15 deg", {}};
    for (int i = 0; i < 4; ++i) b.seq.emplace_back(M::kRotX, 15 * kDeg);
    for (int i = 0; i < 4; ++i) b.seq.emplace_back(M::kRotX, -15 * kDeg);
    blocks.push_back(b);
  }
  // Translations: y, then z, each from a fresh canonical grasp like the rotations (z once followed y in
  // the same hold and inherited the grip y left: its descent then stopped at the grip floor 4.9 mm below
  // the start on seed 1, where from the canonical grasp it reaches the asked 10 mm).
  for (const Mode m : {M::kTransY, M::kTransZ}) {
    Block b{std::string(m == M::kTransY ? "y" : "z") + " 2 x +5, 4 x -5, 2 x +5 mm", {}};
    for (const double d : {0.005, 0.005, -0.005, -0.005, -0.005, -0.005, 0.005, 0.005}) b.seq.emplace_back(m, d);
    blocks.push_back(b);
  }
  for (const auto& blk : blocks) absorb_block(run_block(o, "steps", blk.name, blk.seq, o.seed), r);
  time_per_90(r, "steps");
}

std::vector<std::pair<Mode, double>> random_sequence(uint64_t seed, int run, int steps) {
  std::mt19937_64 rng(seed * 100000 + static_cast<uint64_t>(run));
  std::uniform_int_distribution<int> mode(0, 3), sign(0, 1), rot(1, 36), ymm(2, 8), zmm(2, 6);
  std::vector<std::pair<Mode, double>> seq;
  for (int i = 0; i < steps; ++i) {
    const double sg = sign(rng) ? 1.0 : -1.0;
    switch (mode(rng)) {
      case 0: seq.emplace_back(Mode::kRotZ, sg * 5 * rot(rng) * kDeg); break;
      case 1: seq.emplace_back(Mode::kRotX, sg * 5 * rot(rng) * kDeg); break;
      case 2: seq.emplace_back(Mode::kTransY, sg * 1e-3 * ymm(rng)); break;
      default: seq.emplace_back(Mode::kTransZ, sg * 1e-3 * zmm(rng)); break;
    }
  }
  return seq;
}

void run_random_suite(const CharacterizeOptions& o, CharacterizeResult* r, int random_steps) {
  for (int run = 1; run <= o.randomised_runs; ++run) {
    const auto seq = random_sequence(o.seed, run, random_steps);
    std::string text;
    for (const auto& [m, v] : seq) {
      const bool rotation = is_rotation(m);
      text += (text.empty() ? "" : ",") + std::string(mode_name(m)) + ":" +
              fmt("%.0f", rotation ? v / kDeg : v * 1e3);
    }
    const uint64_t seed = o.seed * 100000 + static_cast<uint64_t>(run);
    std::string name = fmt("random sequence %.0f: ", run) + text;
    const Variation v = run_variation(o, seed, &name);
    const BlockResult b = run_block(o, "random", name, seq, seed, run, v);
    ++r->random_sequences;
    r->random_drops += b.dropped ? 1 : 0;
    r->random_failures += (b.failures > 0 && !b.dropped) ? 1 : 0;
    absorb_block(b, r);
  }
}

void run_sequence_suite(const CharacterizeOptions& o, CharacterizeResult* r) {
  std::string name = "sequence of " + std::to_string(o.sequence.size()) + " steps";
  const Variation v = run_variation(o, o.seed, &name);
  BlockResult b = run_block(o, "sequence", name, o.sequence, o.seed, 0, v, nullptr, true);
  r->trajectory = std::move(b.trajectory);
  absorb_block(b, r);
  time_per_90(r, "sequence");
}

bool parse_sequence(const std::string& text, std::vector<std::pair<Mode, double>>* out, std::string* why) {
  out->clear();
  auto bad = [why, out](const std::string& item, const std::string& what) {
    out->clear();
    if (why) *why = "bad sequence item '" + item + "': " + what;
    return false;
  };
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t colon = item.find(':');
    if (colon == std::string::npos) return bad(item, "expected MODE:VALUE[xN]");
    const std::string name = item.substr(0, colon);
    Mode m = Mode::kNone;
    if (name == "yaw") m = Mode::kRotZ;
    if (name == "roll") m = Mode::kRotX;
    if (name == "y") m = Mode::kTransY;
    if (name == "z") m = Mode::kTransZ;
    if (m == Mode::kNone) return bad(item, "mode must be yaw, roll, y or z");
    std::string rest = item.substr(colon + 1);
    int repeat = 1;
    const size_t x = rest.find('x');
    if (x != std::string::npos) {
      const std::string n = rest.substr(x + 1);
      size_t used = 0;
      try {
        repeat = std::stoi(n, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (n.empty() || used != n.size() || repeat < 1 || repeat > 100) return bad(item, "repeat count must be 1-100");
      rest = rest.substr(0, x);
    }
    double v = 0.0;
    size_t used = 0;
    try {
      v = std::stod(rest, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (rest.empty() || used != rest.size() || !std::isfinite(v) || v == 0.0) return bad(item, "value must be a non-zero number");
    const bool rot = m == Mode::kRotZ || m == Mode::kRotX;
    if (rot && std::abs(v) > 360.0) return bad(item, "rotations are at most 360 deg");
    if (!rot && std::abs(v) > 20.0) return bad(item, "translations are at most 20 mm");
    for (int i = 0; i < repeat; ++i) out->emplace_back(m, rot ? v * kDeg : v * 1e-3);
  }
  if (out->empty()) {
    if (why) *why = "empty sequence";
    return false;
  }
  if (out->size() > 500) {
    out->clear();
    if (why) *why = "at most 500 steps";
    return false;
  }
  return true;
}

void run_fig7_suite(const CharacterizeOptions& o, CharacterizeResult* r) {
  const int n = 11;
  const char axes[3] = {'x', 'y', 'z'};
  double rho_axis[3] = {0.5, 0.5, 0.5};
  for (int ai = 0; ai < 3; ++ai) {
    say(o, std::string("fig7: start orientation perturbed about ") + axes[ai] +
               ((o.gait ? *o.gait : gait_for(o.object)).grasp_pair_first ? " (placed on the stand; 1-2 take it)"
                                                   : " (placed on the stand; 3-4 take, transfer to 1-2)"));
    std::vector<std::pair<double, bool>> outcome;
    for (int k = 0; k < n; ++k) {
      const double p = -0.5 + k * (1.0 / (n - 1));
      Fig7Record rec;
      rec.object = o.object;
      rec.axis = axes[ai];
      rec.method = "stand";
      rec.perturbation = p;
      Session s(o, o.seed + 100 + k, Variation{}, nullptr);
      s.set_label(std::string("fig7 stand ") + axes[ai] + fmt(" %+.2f rad", p));
      Eigen::Vector3d ax = Eigen::Vector3d::Zero();
      ax[ai] = 1.0;
      const fg::sim::Pose start = perturbed_start(s.rig().canonical_start(), Eigen::Quaterniond(Eigen::AngleAxisd(p, ax)),
                                                  Eigen::Vector3d::Zero(), s.rig().object_model());
      s.rig().reset(start);
      // Twists relative to the canonical start orientation (identity in every scene).
      rec.before = relative_twists(s.truth_q(), Eigen::Quaterniond::Identity());
      std::string why;
      const bool ok = s.grasp(&why);
      rec.after = relative_twists(s.truth_q(), Eigen::Quaterniond::Identity());
      if (ok) s.rig().idle(s.ex(), 1.0);
      rec.success = ok && !s.dropped() && s.rig().sim().object_hand_contacts() > 0;
      if (!rec.success) rec.failure = ok ? "dropped while holding" : why;
      say(o, fmt("  p=%+.2f rad: reconfiguration x %+.3f y %+.3f z %+.3f rad", p, rec.after.x() - rec.before.x(),
                 rec.after.y() - rec.before.y(), rec.after.z() - rec.before.z()) +
                 (rec.success ? "" : "  FAILED: " + rec.failure));
      outcome.emplace_back(p, rec.success);
      r->fig7.push_back(rec);
    }
    // Largest |p| such that every perturbation of that size or smaller succeeded.
    double best = 0.0;
    for (double lim = 0.0; lim <= 0.5 + 1e-9; lim += 0.1) {
      bool all = true;
      for (const auto& [p, okp] : outcome) {
        if (std::abs(p) <= lim + 1e-9 && !okp) all = false;
      }
      if (all) best = lim;
    }
    rho_axis[ai] = best;
  }
  // The yaw gait's own hand-over: 1-2 -> 3-4 with the palm turned by p (slip to square for a cube).
  if (o.object == "cube") {
    say(o, "fig7: yaw perturbed by the palm, transfer 1-2 -> 3-4");
    for (int k = 0; k < n; ++k) {
      const double p = -0.5 + k * (1.0 / (n - 1));
      Fig7Record rec;
      rec.object = o.object;
      rec.axis = 'z';
      rec.method = "palm";
      rec.perturbation = p;
      Session s(o, o.seed + 200 + k, Variation{}, nullptr);
      s.set_label(fmt("fig7 palm z %+.2f rad", p));
      std::string why;
      bool ok = s.grasp(&why);
      if (ok && std::abs(p) > 1e-6) {
        const StepRecord st = s.step(Mode::kRotZ, p);
        ok = st.ok;
        if (!ok) why = st.failure;
      }
      rec.before = relative_twists(s.truth_q(), Eigen::Quaterniond::Identity());
      if (ok) {
        s.ex().begin_handover(s.rig().utime(), s.rig().estimate(), s.rig().status());
        const StepResult hr = s.rig().run(s.ex(), 10.0);
        ok = hr.status == Status::kDone;
        if (!ok) why = hr.failure;
        if (ok) s.rig().idle(s.ex(), 1.0);
      }
      rec.after = relative_twists(s.truth_q(), Eigen::Quaterniond::Identity());
      rec.success = ok && !s.dropped();
      if (!rec.success) rec.failure = why.empty() ? "dropped" : why;
      say(o, fmt("  p=%+.2f rad: yaw before %+.3f after %+.3f rad", p, rec.before.z(), rec.after.z()) +
                 (rec.success ? "" : "  FAILED: " + rec.failure));
      r->fig7.push_back(rec);
    }
  }
  // The band of yaw errors a hand-over keeps rather than squares (the palm series' largest |yaw| after).
  for (const auto& rec : r->fig7) {
    if (rec.method == "palm" && rec.success) r->yaw_keep_band = std::max(r->yaw_keep_band, std::abs(rec.after.z()));
  }
  r->rho_max = std::min({rho_axis[0], rho_axis[1], rho_axis[2]});
  r->rho_est = r->rho_max * (0.2 / 0.5);
  say(o, fmt("fig7: every transfer held up to |p| = %.1f (x) %.1f (y) %.1f (z) rad", rho_axis[0], rho_axis[1], rho_axis[2]));
}

void run_acceptance_suite(const CharacterizeOptions& o, CharacterizeResult* r) {
  run_steps_suite(o, r);
  // Mixed: yaw +90, roll +90, yaw -90, roll -90, three times, each magnitude closed on the estimate
  // (what Alg. 3 would ask: the rest of the way to the sequence's next target orientation).
  {
    say(o, "block mixed (yaw +90, roll +90, yaw -90, roll -90) x 3, closed on the pose estimate");
    Session s(o, o.seed + 7, Variation{}, nullptr);
    s.set_label("mixed");
    std::string why;
    if (!s.grasp(&why)) {
      ++r->failures;
      r->notes.push_back("mixed: grasp failed: " + why);
    } else {
      Eigen::Quaterniond target_est = s.rig().estimate().orientation;
      Eigen::Quaterniond target_truth = s.truth_q();
      int i = 0;
      bool ok = true;
      for (int rep = 0; rep < 3 && ok; ++rep) {
        const std::pair<Mode, double> seq[4] = {{Mode::kRotZ, 90 * kDeg}, {Mode::kRotX, 90 * kDeg},
                                                {Mode::kRotZ, -90 * kDeg}, {Mode::kRotX, -90 * kDeg}};
        for (const auto& [m, a] : seq) {
          const Eigen::Quaterniond dq(Eigen::AngleAxisd(a, axis_of(m)));
          target_est = (dq * target_est).normalized();
          target_truth = (dq * target_truth).normalized();
          const double mag = twist_angle(target_est * s.rig().estimate().orientation.inverse(), axis_of(m));
          StepRecord rec = s.step(m, mag);
          rec.suite = "mixed";
          rec.seed = o.seed + 7;
          rec.index = i++;
          say(o, step_line(rec));
          r->steps.push_back(rec);
          if (!rec.ok) {
            ok = false;
            ++r->failures;
            r->drops += rec.dropped ? 1 : 0;
            break;
          }
        }
      }
      if (ok) {
        r->mixed_final_error = s.truth_q().angularDistance(target_truth);
        say(o, fmt("  mixed final error %.1f deg", r->mixed_final_error / kDeg));
      }
    }
  }
  // Seeded randomised runs: mass, friction, tendon friction and the start pose varied a little.
  for (int run = 1; run <= o.randomised_runs; ++run) {
    const uint64_t seed = o.seed * 1000 + static_cast<uint64_t>(run);
    std::mt19937_64 rng(seed);
    const Variation v = random_variation(rng);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    RigConfig prc;
    prc.object = o.object;
    prc.scene_file = o.scene_file;
    prc.models_dir = o.models_dir;
    SimRig probe(prc);
    const Eigen::Quaterniond dq = Eigen::AngleAxisd(3 * kDeg * u(rng), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(2 * kDeg * u(rng), Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(2 * kDeg * u(rng), Eigen::Vector3d::UnitY());
    const Eigen::Vector3d dp(0.002 * u(rng), 0.002 * u(rng), 0.001 * u(rng));
    const fg::sim::Pose start = perturbed_start(probe.canonical_start(), dq, dp, probe.object_model());
    const std::vector<std::pair<Mode, double>> seq = {
        {Mode::kRotZ, 90 * kDeg}, {Mode::kRotX, 90 * kDeg}, {Mode::kRotZ, -90 * kDeg}, {Mode::kRotX, -90 * kDeg},
        {Mode::kRotZ, 5 * kDeg},  {Mode::kRotZ, 5 * kDeg},  {Mode::kRotX, 15 * kDeg},  {Mode::kRotX, -15 * kDeg},
        {Mode::kTransY, 0.005},   {Mode::kTransZ, -0.005},  {Mode::kRotZ, 30 * kDeg}};
    char name[160];
    std::snprintf(name, sizeof(name), "randomised run %d (seed %llu: mass x%.2f, friction x%.2f, tendon friction %.2f N)",
                  run, static_cast<unsigned long long>(seed), v.mass_scale, v.object_friction_scale,
                  v.tendon_frictionloss);
    BlockResult b = run_block(o, "randomised", name, seq, seed, run, v, &start);
    ++r->randomised_runs;
    if (b.dropped) ++r->randomised_drops;
    r->drops += b.dropped ? 1 : 0;
    r->failures += b.failures;
    r->steps.insert(r->steps.end(), b.steps.begin(), b.steps.end());
  }
  run_fig7_suite(o, r);
}

std::vector<ModeSummary> summarize(const std::vector<StepRecord>& steps, const std::string& suite) {
  std::vector<ModeSummary> out;
  auto find = [&](Mode m, double req) -> ModeSummary& {
    for (auto& s : out) {
      if (s.mode == m && std::abs(s.requested - req) < 1e-9) return s;
    }
    ModeSummary s;
    s.mode = m;
    s.requested = req;
    const bool rot = is_rotation(m);
    s.label = std::string(mode_name(m)) + fmt(rot ? " %+.0f deg" : " %+.0f mm", rot ? req / kDeg : req * 1e3);
    out.push_back(s);
    return out.back();
  };
  std::vector<std::vector<double>> vals;
  for (const auto& st : steps) {
    if (!suite.empty() && st.suite != suite) continue;
    if (st.index < 0) continue;
    ModeSummary& s = find(st.mode, st.requested);
    if (!st.ok) {
      ++s.failures;
      continue;
    }
    const bool rot = is_rotation(st.mode);
    Eigen::Vector3d off = rot ? st.twist : st.dpos;
    const Eigen::Vector3d ax = axis_of(st.mode);
    off -= off.dot(ax) * ax;
    const double k = static_cast<double>(s.n);
    s.mean = (s.mean * k + st.achieved) / (k + 1);
    s.mean_abs_error = (s.mean_abs_error * k + std::abs(st.achieved - st.requested)) / (k + 1);
    s.coupling = (s.coupling * k + off.norm()) / (k + 1);
    s.mean_duration = (s.mean_duration * k + st.duration) / (k + 1);
    s.mean_tilt = (s.mean_tilt * k + st.tilt_after) / (k + 1);
    s.stddev += st.achieved * st.achieved;  // second moment for now
    ++s.n;
  }
  for (auto& s : out) {
    if (s.n > 0) s.stddev = std::sqrt(std::max(0.0, s.stddev / s.n - s.mean * s.mean));
  }
  return out;
}

std::vector<AcceptanceLine> judge_acceptance(const CharacterizeResult& r) {
  std::vector<AcceptanceLine> out;
  auto line = [&](const std::string& criterion, bool met, const std::string& figure, bool of_issue = true) {
    out.push_back({criterion, met, of_issue, figure});
  };
  auto dropped_in = [&](const std::string& suite, Mode m) {
    int n = 0;
    for (const auto& st : r.steps) n += (st.suite == suite && st.mode == m && st.dropped) ? 1 : 0;
    return n;
  };
  const double full = 2.0 * M_PI - 1e-9;
  {
    int64_t regrasps = 0;
    for (const auto& st : r.steps) regrasps += (st.suite == "steps" && st.mode == Mode::kRotZ) ? st.regrasps : 0;
    const int drops = dropped_in("steps", Mode::kRotZ);
    line("yaw >= 360 deg each way through >= 4 regrasps, no drop",
         r.yaw_pos >= full && r.yaw_neg >= full && regrasps >= 4 && drops == 0,
         fmt("+%.1f / -%.1f deg, %.0f regrasps, %.0f drops", r.yaw_pos / kDeg, r.yaw_neg / kDeg,
             static_cast<double>(regrasps), drops));
  }
  {
    const int drops = dropped_in("steps", Mode::kRotX);
    line("roll >= 360 deg each way, no drop", r.roll_pos >= full && r.roll_neg >= full && drops == 0,
         fmt("+%.1f / -%.1f deg, %.0f drops", r.roll_pos / kDeg, r.roll_neg / kDeg, drops));
  }
  line("mixed (yaw +90, roll +90, yaw -90, roll -90) x 3: no drop, final error <= 5 deg",
       r.mixed_final_error >= 0.0 && r.mixed_final_error <= 5.0 * kDeg,
       r.mixed_final_error >= 0.0 ? fmt("final error %.1f deg", r.mixed_final_error / kDeg)
                                  : std::string("not completed"));
  // Mean |error| of every completed step of one size (either sign) in the given suites.
  auto small = [&](Mode m, double size, const std::vector<std::string>& suites, int* n) {
    double sum = 0.0;
    *n = 0;
    for (const auto& st : r.steps) {
      if (!st.ok || st.index < 0 || st.mode != m || std::abs(std::abs(st.requested) - size) > 1e-9) continue;
      if (std::find(suites.begin(), suites.end(), st.suite) == suites.end()) continue;
      sum += std::abs(st.achieved - st.requested);
      ++*n;
    }
    return *n > 0 ? sum / *n : 0.0;
  };
  {
    int n = 0;
    const double e = small(Mode::kRotZ, 5 * kDeg, {"steps", "randomised"}, &n);
    line("a 5 deg yaw step lands within 2.5 deg on average", n > 0 && e <= 2.5 * kDeg,
         fmt("mean |error| %.2f deg over %.0f steps", e / kDeg, n));
  }
  {
    int n = 0;
    const double e = small(Mode::kRotX, 15 * kDeg, {"randomised"}, &n);
    line("a 15 deg roll step lands within 7.5 deg on average", n > 0 && e <= 7.5 * kDeg,
         fmt("mean |error| %.2f deg over %.0f single steps (randomised runs: from a square and back)", e / kDeg, n));
  }
  line("at most 6 s of simulated time per 90 deg of yaw and of roll",
       r.yaw_s_per_90 > 0.0 && r.roll_s_per_90 > 0.0 && r.yaw_s_per_90 <= 6.0 && r.roll_s_per_90 <= 6.0,
       fmt("yaw %.2f s, roll %.2f s", r.yaw_s_per_90, r.roll_s_per_90));
  line("y and z translation >= 5 mm each way",
       std::min({r.y_pos, r.y_neg, r.z_pos, r.z_neg}) >= 0.005 - 1e-12,
       fmt("y +%.1f / -%.1f mm, z +%.1f / -%.1f mm", r.y_pos * 1e3, r.y_neg * 1e3, r.z_pos * 1e3, r.z_neg * 1e3));
  line("20 randomised runs, no drop", r.randomised_runs >= 20 && r.randomised_drops == 0,
       fmt("%.0f runs, %.0f with a drop", r.randomised_runs, r.randomised_drops));
  // Fig. 7's shape, as the paper states it: a yaw hand-over keeps small yaw errors and turns large ones
  // toward the minimum-energy pose (the palm series: 1-2 -> 3-4 with the palm turned by p).
  {
    double kept = 0.0, squared = 0.0;
    int n_small = 0, n_large = 0;
    for (const auto& f : r.fig7) {
      if (f.method != "palm" || !f.success) continue;
      const double p = std::abs(f.perturbation);
      if (p > 1e-6 && p <= 0.1 + 1e-9) {
        kept += std::abs(f.after.z() - f.before.z());
        ++n_small;
      } else if (p >= 0.4 - 1e-9) {
        squared += std::abs(f.before.z()) - std::abs(f.after.z());
        ++n_large;
      }
    }
    if (n_small > 0) kept /= n_small;
    if (n_large > 0) squared /= n_large;
    const bool shape = n_small > 0 && n_large > 0 && kept < 0.03 && squared > 0.15;
    line("the regrasp characterization (Fig. 7): a yaw hand-over keeps small errors, turns large ones toward "
         "square; prints rho",
         shape && r.rho_est > 0.0,
         r.fig7.empty()            ? std::string("not run")
         : n_small == 0 || !n_large ? fmt("no yaw hand-over series (the cube's); rho_est=%.2f rad", r.rho_est)
                                    : fmt("|p| <= 0.1 rad kept within %.3f rad, |p| >= 0.4 rad turned %.2f rad toward "
                                          "square; rho_est=%.2f rad",
                                          kept, squared, r.rho_est));
  }
  {
    int n = 0;
    const double e = small(Mode::kRotX, 15 * kDeg, {"steps"}, &n);
    line("15 deg roll steps chained, 4 each way, land within 7.5 deg on average", n > 0 && e <= 7.5 * kDeg,
         fmt("mean |error| %.2f deg over %.0f steps (a chain crosses 45 deg off a square, where 3-4 cannot take "
             "the cube: controller/modes/README.md)", e / kDeg, n),
         false);
  }
  {
    // Fig. 7a's roll and pitch: the paper's hand kept most of a start roll through the transfer.
    double taken = 0.0;
    int n = 0;
    for (const auto& f : r.fig7) {
      if (f.method != "stand" || !f.success || (f.axis != 'x' && f.axis != 'y')) continue;
      const double p = std::abs(f.perturbation);
      if (p < 0.05 || p > 0.3 + 1e-9) continue;
      const int k = f.axis == 'x' ? 0 : 1;
      taken += std::abs(f.after[k] - f.before[k]) / p;
      ++n;
    }
    if (n > 0) taken /= n;
    line("roll and pitch mostly kept through the transfer (Fig. 7a, the paper's hand)", n > 0 && taken < 0.5,
         n > 0 ? fmt("the transfer took out %.0f%% of a 0.1-0.3 rad start roll or pitch on average (3-4's pads square "
                     "it: controller/modes/README.md)",
                     100.0 * taken)
               : std::string("no roll or pitch series"),
         false);
  }
  return out;
}

bool write_steps_csv(const std::string& path, const std::vector<StepRecord>& steps, std::string* why) {
  std::ofstream f(path);
  if (!f) {
    if (why) *why = "cannot write " + path;
    return false;
  }
  f << "suite,object,seed,run,index,mode,requested,achieved,unit,twist_x_deg,twist_y_deg,twist_z_deg,dx_mm,dy_mm,dz_mm,"
       "duration_s,ok,dropped,regrasps,failure,tilt_deg,tilt_x_deg,tilt_y_deg\n";
  for (const auto& s : steps) {
    const bool rot = is_rotation(s.mode);
    const double k = rot ? 1.0 / kDeg : 1e3;
    std::string fail = s.failure;
    std::replace(fail.begin(), fail.end(), ',', ';');
    f << s.suite << ',' << s.object << ',' << s.seed << ',' << s.run << ',' << s.index << ',' << mode_name(s.mode) << ','
      << s.requested * k << ',' << s.achieved * k << ',' << (rot ? "deg" : "mm") << ',' << s.twist.x() / kDeg << ','
      << s.twist.y() / kDeg << ',' << s.twist.z() / kDeg << ',' << s.dpos.x() * 1e3 << ',' << s.dpos.y() * 1e3 << ','
      << s.dpos.z() * 1e3 << ',' << s.duration << ',' << (s.ok ? 1 : 0) << ',' << (s.dropped ? 1 : 0) << ','
      << s.regrasps << ',' << fail << ',' << s.tilt_after / kDeg << ',' << s.tilt_xy.x() / kDeg << ','
      << s.tilt_xy.y() / kDeg << '\n';
  }
  return static_cast<bool>(f);
}

bool write_fig7_csv(const std::string& path, const std::vector<Fig7Record>& recs, std::string* why) {
  std::ofstream f(path);
  if (!f) {
    if (why) *why = "cannot write " + path;
    return false;
  }
  f << "object,axis,method,perturbation_rad,before_x,before_y,before_z,after_x,after_y,after_z,reconf_x,reconf_y,"
       "reconf_z,success,failure\n";
  for (const auto& r : recs) {
    std::string fail = r.failure;
    std::replace(fail.begin(), fail.end(), ',', ';');
    const Eigen::Vector3d d = r.after - r.before;
    f << r.object << ',' << r.axis << ',' << r.method << ',' << r.perturbation << ',' << r.before.x() << ','
      << r.before.y() << ',' << r.before.z() << ',' << r.after.x() << ',' << r.after.y() << ',' << r.after.z() << ','
      << d.x() << ',' << d.y() << ',' << d.z() << ',' << (r.success ? 1 : 0) << ',' << fail << '\n';
  }
  return static_cast<bool>(f);
}

namespace {

// A small scatter panel: x and y ranges in data units, drawn into `img` at `area`.
struct Panel {
  cv::Rect area;
  double x0, x1, y0, y1;
  cv::Point map(double x, double y) const {
    const double u = (x - x0) / (x1 - x0), v = (y - y0) / (y1 - y0);
    return {area.x + static_cast<int>(u * area.width), area.y + area.height - static_cast<int>(v * area.height)};
  }
  void frame(cv::Mat& img, const std::string& title, const std::string& xl, const std::string& yl) const {
    cv::rectangle(img, area, cv::Scalar(0, 0, 0), 1);
    cv::line(img, map(x0, 0), map(x1, 0), cv::Scalar(200, 200, 200), 1);
    cv::line(img, map(0, y0), map(0, y1), cv::Scalar(200, 200, 200), 1);
    cv::putText(img, title, {area.x, area.y - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, xl, {area.x + area.width / 2 - 60, area.y + area.height + 30}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, yl, {area.x - 5, area.y + area.height + 48}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(80, 80, 80),
                1, cv::LINE_AA);
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.2f", x0);
    cv::putText(img, buf, {area.x - 10, area.y + area.height + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.35, {0, 0, 0}, 1);
    std::snprintf(buf, sizeof(buf), "%.2f", x1);
    cv::putText(img, buf, {area.x + area.width - 20, area.y + area.height + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.35, {0, 0, 0}, 1);
    std::snprintf(buf, sizeof(buf), "%.2f", y1);
    cv::putText(img, buf, {area.x - 38, area.y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.35, {0, 0, 0}, 1);
    std::snprintf(buf, sizeof(buf), "%.2f", y0);
    cv::putText(img, buf, {area.x - 38, area.y + area.height}, cv::FONT_HERSHEY_SIMPLEX, 0.35, {0, 0, 0}, 1);
  }
};

bool save_png(const std::string& path, const cv::Mat& img, std::string* why) {
  try {
    if (cv::imwrite(path, img)) return true;
  } catch (const cv::Exception& e) {
    if (why) *why = e.what();
    return false;
  }
  if (why) *why = "cannot write " + path;
  return false;
}

}  // namespace

bool plot_fig7(const std::string& path, const std::vector<Fig7Record>& recs, const std::string& title, std::string* why) {
  // Like the paper's Fig. 7(a): for each perturbation axis, the start rotation about that axis (blue
  // circle) and the rotation after the transfer (red square), against the perturbation; failures in black.
  const int W = 1200, H = 460;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {20, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const std::pair<char, std::string> panels[4] = {
      {'x', "x (roll), stand"}, {'y', "y (pitch), stand"}, {'z', "z (yaw), stand"}, {'p', "z (yaw), palm 1-2 -> 3-4"}};
  for (int i = 0; i < 4; ++i) {
    Panel pn{cv::Rect(70 + i * 285, 70, 230, 300), -0.55, 0.55, -0.8, 0.8};
    pn.frame(img, panels[i].second, "perturbation (rad)", "rotation about the axis (rad)");
    for (const auto& r : recs) {
      const bool palm = r.method == "palm";
      if ((panels[i].first == 'p') != palm) continue;
      if (!palm && r.axis != panels[i].first) continue;
      const int a = r.axis == 'x' ? 0 : r.axis == 'y' ? 1 : 2;
      const double b = std::clamp(r.before[a], -0.8, 0.8), f = std::clamp(r.after[a], -0.8, 0.8);
      const cv::Point pb = pn.map(r.perturbation, b), pf = pn.map(r.perturbation, f);
      cv::line(img, pb, pf, cv::Scalar(190, 190, 190), 1);
      cv::circle(img, pb, 5, cv::Scalar(200, 80, 0), 2, cv::LINE_AA);
      const cv::Scalar c = r.success ? cv::Scalar(0, 0, 220) : cv::Scalar(0, 0, 0);
      cv::rectangle(img, pf - cv::Point(4, 4), pf + cv::Point(4, 4), c, r.success ? cv::FILLED : 2);
    }
  }
  cv::putText(img, "blue circle: start (as placed on the stand / as held by 1-2 before the hand-over); red square: after the transfer; black: failed",
              {70, H - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  return save_png(path, img, why);
}

bool plot_steps(const std::string& path, const std::vector<StepRecord>& steps, const std::string& title, std::string* why) {
  // Asked vs achieved per step, one panel per mode (rotations in deg, translations in mm).
  const int W = 1200, H = 460;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {20, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const Mode modes[4] = {Mode::kRotZ, Mode::kRotX, Mode::kTransY, Mode::kTransZ};
  for (int i = 0; i < 4; ++i) {
    const bool rot = is_rotation(modes[i]);
    const double lim = rot ? 110.0 : 8.0;
    Panel pn{cv::Rect(70 + i * 285, 70, 230, 300), -lim, lim, -lim, lim};
    pn.frame(img, std::string(mode_name(modes[i])) + (rot ? " (deg)" : " (mm)"), "asked", "achieved (truth)");
    cv::line(img, pn.map(-lim, -lim), pn.map(lim, lim), cv::Scalar(180, 220, 180), 1);
    for (const auto& s : steps) {
      if (s.mode != modes[i] || s.index < 0) continue;
      const double k = rot ? 1.0 / kDeg : 1e3;
      const cv::Point p = pn.map(std::clamp(s.requested * k, -lim, lim), std::clamp(s.achieved * k, -lim, lim));
      cv::circle(img, p, 3, s.ok ? cv::Scalar(200, 80, 0) : cv::Scalar(0, 0, 220), s.ok ? cv::FILLED : 2, cv::LINE_AA);
    }
  }
  return save_png(path, img, why);
}

}  // namespace fg::modes
