// Scripted grasps: the canonical ways the simulated hand takes each object off its stand and holds it,
// as motor goals over time. Used by the tests, sim_bench and sim_render, and as the starting grasp of the
// mode library (issue 5). These are open-loop scripts; a controller does the same through HAND_COMMAND.
//
// Canonical hold ("pinch"): the rotary pair (fingers 1-2, one differential spool) pinches the object near
// its centre of mass, the centre of mass hanging a few mm below the pinch axle (a stable pendulum on the
// nearly torsion-free pads); fingers 3-4 open. Hand-over ("push pair"): fingers 3-4 close on the pinched
// object, then the rotary pair opens, leaving the object held by 3-4 alone (the regrasp of the yaw gait).
// All four: the pinch plus fingers 3-4 closed (the moment of a hand-over, and the steadiest hold of an
// irregular object: a differential pinch alone lets an off-centre object walk sideways).
#pragma once

#include <string>
#include <vector>

#include "fg/sim/hand_sim.hpp"
#include "fg/sim/motor_command.hpp"

namespace fg::sim {

enum class HoldPair { kRotaryPair, kPushPair, kAllFour };
const char* to_string(HoldPair pair);

struct GraspParams {
  double rotary_goal = 1.2;      // rad: past contact, so the current limit sets the pinch force
  double rotary_current = 0.78;  // A: 100 N of differential tension (about 4.7 N per pad)
  double push_goal = 1.5;        // rad
  double push_current = 0.30;    // A: 38 N of tendon tension (about 3.6 N per pad on the cube)
  double open_goal = -0.3;       // rad: tendon slack, finger at rest
  double speed = 3.0;            // rad/s profile velocity while closing
};

// The grasp that suits each object.
GraspParams grasp_params(const std::string& object);
// The holds that keep each object against gravity (tested): the cube, sphere and truck by either pair
// alone; the duck and the bunny, whose flanks are curved, by the rotary pair (fingers 3-4's pads are
// made slippery, friction 0.3, for the yaw gait's slip to square, and cannot hold them alone).
std::vector<HoldPair> suitable_holds(const std::string& object);

class ScriptedGrasp {
 public:
  ScriptedGrasp(const GraspParams& params, HoldPair final_pair);
  // Motor goals `t` seconds after the script started.
  HandGoals goals_at(double t) const;
  double pedestal_delay() const { return 0.5; }   // s after start to begin lowering the stand
  double settled_time() const;                     // s after start: the final pair holds alone, settled
  HoldPair final_pair() const { return pair_; }

 private:
  GraspParams p_;
  HoldPair pair_;
};

struct HoldResult {
  bool dropped = false;
  double slip_mm = 0.0;          // largest sliding distance of a holding pad over the object (integral of
                                 // the tangential relative speed at its contacts)
  bool contact_lost = false;     // a holding pad lost its contact during the hold
  double displacement_mm = 0.0;  // largest motion of the object (hand frame) during the hold
  double rotation_deg = 0.0;     // largest rotation of the object during the hold
  int contacts_end = 0;          // object-hand contacts at the end
  double sim_seconds = 0.0;
};

// Runs the scripted grasp from reset (the object at its scene placement, or at `start` if given), then
// holds for `hold_s` and measures slip from the settled time.
HoldResult run_hold_trial(HandSim* sim, HoldPair pair, double hold_s, const GraspParams& params,
                          const Pose* start = nullptr);
HoldResult run_hold_trial(HandSim* sim, HoldPair pair, double hold_s);

}  // namespace fg::sim
