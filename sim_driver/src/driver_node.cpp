#include "fg/sim/driver_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "fg/common/channels.hpp"
#include "fg/common/log.hpp"
#include "fg/sim/mujoco_handlers.hpp"
#include "fglcm/health_t.hpp"

namespace fg::sim {

namespace {
using fglcm::hand_status_t;
using fglcm::health_t;
}  // namespace

DriverNode::DriverNode(Bus& bus, HandSim& sim, const DriverOptions& options, MotorLink* link)
    : bus_(bus),
      sim_(sim),
      options_(options),
      filter_(options.limits),
      watchdog_(options.watchdog),
      link_(link),
      perturb_sub_(bus, channels::kPerturbation),
      health_(bus, health_t::PROC_SIM_DRIVER) {
  if (link_ == nullptr) {
    commands_.emplace(bus, channels::kHandCommand);
    commands_->set_callback([this](const fglcm::hand_command_t& m) { on_command(m); });
  }
  perturb_sub_.set_callback([this](const fglcm::perturbation_t& m) { on_perturbation(m); });
  period_us_ = std::max<int64_t>(1000, static_cast<int64_t>(std::llround(1e6 / options.status_rate_hz)));
  // On LCM the simulated servo bus powers up holding zero with torque on; behind a link the servos start
  // as the link says (a real XM430 powers up limp).
  commanded_ = link_ != nullptr ? link_->goals() : filter_.initial_goals();
  sim_.set_goals(commanded_);
  sim_utime_ = static_cast<int64_t>(std::llround(sim_.time() * 1e6));
  next_status_utime_ = sim_utime_;
  link_traffic_s_ = sim_.time();
  health_.ok();
}

void DriverNode::on_command(const fglcm::hand_command_t& m) {
  RawHandCommand raw;
  raw.utime = m.utime;
  raw.seq = m.seq;
  for (int i = 0; i < kNumMotors; ++i) {
    raw.goal_position[i] = m.goal_position[i];
    raw.torque_enable[i] = m.torque_enable[i];
    raw.current_limit[i] = m.current_limit[i];
    raw.profile_velocity[i] = m.profile_velocity[i];
  }
  HandGoals goals{};
  std::string why;
  const auto verdict = filter_.apply(raw, &goals, &why);
  if (verdict == CommandFilter::Verdict::kRejected) {
    if (filter_.rejected() <= 10 || filter_.rejected() % 1000 == 0) {
      FG_LOG_WARN("HAND_COMMAND seq %lld rejected: %s", static_cast<long long>(m.seq), why.c_str());
    }
    return;
  }
  if (verdict == CommandFilter::Verdict::kClamped && (filter_.clamped() <= 10 || filter_.clamped() % 1000 == 0)) {
    FG_LOG_WARN("HAND_COMMAND seq %lld: %s", static_cast<long long>(m.seq), why.c_str());
  }
  const bool first = filter_.accepted() == 1;
  commanded_ = goals;
  watchdog_.on_command(sim_.time());
  torque_off_applied_ = false;
  sim_.set_goals(commanded_);
  if (first && options_.pedestal_retract_delay_s >= 0.0) {
    sim_.schedule_pedestal_retraction(options_.pedestal_retract_delay_s);
    FG_LOG_INFO("first command: lowering the stand in %.2f s", options_.pedestal_retract_delay_s);
  }
}

void DriverNode::on_perturbation(const fglcm::perturbation_t& m) {
  Perturbation p;
  for (int i = 0; i < 3; ++i) {
    p.force[i] = m.force[i];
    p.torque[i] = m.torque[i];
  }
  p.duration = m.duration;
  std::string why;
  if (!sim_.perturb(p, &why)) {
    ++perturbations_rejected_;
    FG_LOG_WARN("PERTURBATION %lld rejected: %s", static_cast<long long>(m.id), why.c_str());
    return;
  }
  ++perturbations_applied_;
  FG_LOG_INFO("PERTURBATION %lld: force (%.2f %.2f %.2f) N torque (%.3f %.3f %.3f) N m for %.3f s",
              static_cast<long long>(m.id), p.force[0], p.force[1], p.force[2], p.torque[0], p.torque[1],
              p.torque[2], p.duration);
}

void DriverNode::apply_watchdog() {
  const auto before = watchdog_.state();
  const auto state = watchdog_.update(sim_.time());
  if (state == CommandWatchdog::State::kTorqueOff && !torque_off_applied_) {
    HandGoals off = commanded_;
    for (auto& g : off) g.torque_enable = false;
    sim_.set_goals(off);
    torque_off_applied_ = true;
  }
  // kStaleHold: the servos keep the last goals (already set), like a Dynamixel that stops taking writes.
  if (state != before && state != CommandWatchdog::State::kOk && state != CommandWatchdog::State::kStarting) {
    FG_LOG_WARN("no HAND_COMMAND for %.3f s: %s", watchdog_.silence(sim_.time()), to_string(state));
  }
}

void DriverNode::participant_dropped(const std::string& name) { dropped_participant_ = name; }

int8_t DriverNode::driver_state() const {
  if (sim_.diverged()) return hand_status_t::DRIVER_FAULT;
  switch (watchdog_.state()) {
    case CommandWatchdog::State::kStarting: return hand_status_t::DRIVER_STARTING;
    case CommandWatchdog::State::kOk: return hand_status_t::DRIVER_OK;
    case CommandWatchdog::State::kStaleHold: return hand_status_t::DRIVER_STALE_HOLD;
    case CommandWatchdog::State::kTorqueOff: return hand_status_t::DRIVER_TORQUE_OFF;
  }
  return hand_status_t::DRIVER_FAULT;
}

void DriverNode::exchange_with_link_before() {
  commanded_ = link_->goals();
  sim_.set_goals(commanded_);
  const bool torque =
      std::any_of(commanded_.begin(), commanded_.end(), [](const ServoGoal& g) { return g.torque_enable; });
  if (torque && !link_torque_seen_) {
    // The servo-bus counterpart of the first accepted command: the driver has taken the hand.
    link_torque_seen_ = true;
    if (options_.pedestal_retract_delay_s >= 0.0) {
      sim_.schedule_pedestal_retraction(options_.pedestal_retract_delay_s);
      FG_LOG_INFO("first servo torque on: lowering the stand in %.2f s", options_.pedestal_retract_delay_s);
    }
  }
  const int64_t traffic = link_->traffic();
  if (traffic != link_traffic_) {
    link_traffic_ = traffic;
    link_traffic_s_ = sim_.time();
  }
}

void DriverNode::update_health() {
  const bool link_silent = link_ != nullptr && sim_.time() - link_traffic_s_ > options_.watchdog.hold_after_s;
  if (sim_.diverged()) {
    health_.set(health_t::SEV_FAULT, kHealthDiverged, "MuJoCo diverged (state reset by MuJoCo): run invalid");
  } else if (!dropped_participant_.empty()) {
    health_.set(health_t::SEV_FAULT, kHealthParticipant, "lockstep participant dropped: " + dropped_participant_);
  } else if (sim_.dropped()) {
    health_.set(health_t::SEV_WARN, kHealthDropped, "object dropped");
  } else if (link_silent) {
    health_.set(health_t::SEV_WARN, kHealthNoCommand, "servo bus: no instruction from the driver");
  } else if (watchdog_.state() == CommandWatchdog::State::kTorqueOff) {
    health_.set(health_t::SEV_WARN, kHealthTorqueOff, "no command: torque off");
  } else if (watchdog_.state() == CommandWatchdog::State::kStaleHold) {
    health_.set(health_t::SEV_WARN, kHealthNoCommand, "no command: holding last goals");
  } else if (rtf_ > 0.0 && rtf_ < 0.9) {
    health_.set(health_t::SEV_WARN, kHealthSlow, "real-time factor below 0.9");
  } else {
    health_.ok();
  }
  const int64_t accepted = (commands_ ? commands_->accepted() : 0) + perturb_sub_.accepted();
  health_.set_counts(accepted, commands_rejected() + perturbations_rejected(), overruns_);
}

void DriverNode::tick(int64_t stack_utime, bool publish_truth) {
  if (link_ == nullptr) apply_watchdog();  // behind a link, the servos' own bus watchdog does this
  if (sim_utime_ >= next_status_utime_) {
    status_times_.push_back(stack_utime);
    while (!status_times_.empty() && status_times_.front() <= stack_utime - 1000000) status_times_.pop_front();
    if (link_ == nullptr) bus_.publish(channels::kHandStatus, make_status(stack_utime));
    ++status_seq_;
    while (next_status_utime_ <= sim_utime_) next_status_utime_ += period_us_;
  }
  // Truth at the ticks the caller asks for: in real time every tick (the status rate); in lockstep the
  // ticks a participant (the camera) is due at, which must render the state of that very instant.
  if (publish_truth) bus_.publish(channels::kSimTruth, make_truth(stack_utime));
  update_health();
  health_.tick(stack_utime);
}

void DriverNode::advance_to(int64_t utime) {
  if (utime <= sim_utime_) return;
  if (link_ != nullptr) exchange_with_link_before();
  sim_.advance_to(utime * 1e-6);
  sim_utime_ = utime;
  if (link_ != nullptr) link_->report(sim_.read_servos());
}

fglcm::hand_status_t DriverNode::make_status(int64_t stack_utime) const {
  hand_status_t s{};
  s.utime = stack_utime;
  s.seq = status_seq_;
  s.last_command_seq = filter_.accepted() > 0 ? filter_.last_seq() : -1;
  const auto r = sim_.read_servos();
  for (int i = 0; i < kNumMotors; ++i) {
    s.present_position[i] = r[i].position;
    s.present_velocity[i] = r[i].velocity;
    s.present_current[i] = r[i].current;
    s.hardware_error[i] = 0;
    s.torque_enabled[i] = r[i].torque_enabled;
  }
  s.driver_state = driver_state();
  s.commands_rejected = commands_rejected();
  s.commands_clamped = commands_clamped();
  s.bus_errors = sim_.divergences();
  // Statuses over the last second of stack time (this one included); nominal until a second has passed.
  const bool full_second = !status_times_.empty() && status_times_.back() - status_times_.front() >= 900000;
  s.bus_rate_hz = full_second ? static_cast<double>(status_times_.size()) : 1e6 / static_cast<double>(period_us_);
  return s;
}

fglcm::sim_truth_t DriverNode::make_truth(int64_t stack_utime) const {
  fglcm::sim_truth_t t{};
  t.utime = stack_utime;
  t.step = sim_.steps();
  const std::string& name = sim_.object_name();
  std::memset(t.object_name, 0, sizeof(t.object_name));
  std::memcpy(t.object_name, name.data(), std::min(name.size(), sizeof(t.object_name) - 1));
  const ObjectState o = sim_.object_state();
  for (int i = 0; i < 3; ++i) {
    t.object_position[i] = o.pose.position[i];
    t.object_linvel[i] = o.linear_velocity[i];
    t.object_angvel[i] = o.angular_velocity[i];
  }
  for (int i = 0; i < 4; ++i) t.object_orientation[i] = o.pose.orientation[i];
  t.object_dropped = o.dropped;
  const auto geoms = sim_.hand_geoms();
  const int n = std::min<int>(static_cast<int>(geoms.size()), fglcm::sim_truth_t::MAX_GEOMS);
  t.num_geoms = n;
  for (int g = 0; g < n; ++g) {
    t.geom_type[g] = static_cast<int8_t>(geoms[g].type);
    for (int i = 0; i < 3; ++i) {
      t.geom_size[g][i] = geoms[g].size[i];
      t.geom_position[g][i] = geoms[g].pose.position[i];
    }
    for (int i = 0; i < 4; ++i) t.geom_orientation[g][i] = geoms[g].pose.orientation[i];
    t.geom_group[g] = static_cast<int8_t>(geoms[g].group);
  }
  t.sim_warnings = sim_.sim_warnings() + mujoco_warning_count();
  t.realtime_factor = rtf_;
  return t;
}

}  // namespace fg::sim
