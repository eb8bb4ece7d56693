// The Model Q's safe modes (the paper's robot.mode_action(), section VI.2) as a non-blocking state
// machine: yaw by the palm rotary joint with "slip to square" finger-gait regrasps between the opposing
// pairs, roll by a gravity-swing ratchet on a low-torsion pinch axle, y and z translation by fingers 3-4,
// plus the initial grasp and the settle step. Inputs are the tracker's pose estimate and motor status
// only; nothing here knows about a simulator.
//
// Grasp states (fingers 1-2 = the rotary pair on the palm joint, fingers 3-4 = the individually driven
// pair):
//   pair     1-2 pinch, 3-4 open. "Settled" when the centre of mass hangs settle_drop below the pinch axle
//            (the state yaw runs from); "hanging" after a roll swing (centre of mass swing_radius below;
//            yaw may start from there too).
//   fingers  3-4 hold, 1-2 open: the palm can turn freely; 3-4 place the object by feedback (tendon sum
//            lifts it, tendon difference shifts it in y).
//   both     all four fingers hold (the end state of a translation).
//
// Yaw: with 1-2 pinching, the object turns with the palm (continuous within +-palm_limit). Past the limit
// the object is handed to 3-4 at the palm limit, slips on 3-4's moderate-friction pads into the next
// square pose (for objects with square faces), the palm returns to the measured yaw residual while 3-4
// hold its height, 1-2 close squarely, 3-4 open; the remaining yaw comes from the palm, by feedback.
// Roll: 3-4 take the object, 1-2 open, 3-4 put the centre of mass swing_radius from where the pinch axle
// will be, in the direction whose fall toward straight-below-the-axle is the wanted roll; 1-2 pinch
// lightly; 3-4 open slowly and gravity swings the object on the nearly frictionless axle until its centre
// of mass hangs below it. Large rolls are split into several swings of at most roll_max_step.
// Translation: 3-4 take the object, 1-2 open, 3-4 move the centre of mass by the step (feedback), 1-2
// re-pinch (both pairs hold).
#pragma once

#include <deque>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "fg/modes/mode_executor.hpp"
#include "fg/modes/pose_tracker.hpp"

namespace fg::modes {

// What the executor knows a priori about the object (from its CAD model, like the tracker).
struct ObjectModel {
  std::string name = "cube";
  Eigen::Vector3d com_in_object = Eigen::Vector3d::Zero();  // centre of mass in the object frame, m
  // Yaw symmetry of the faces the pairs grip: pi/2 for a cube (slip to square applies; the palm returns
  // to the yaw residual modulo this), 0 for none (the palm returns to 0 after a regrasp).
  double yaw_period = M_PI / 2.0;
};

struct GaitConfig {
  // Rotary pair (motor 0, differential spool), rad of spool / A / rad/s.
  double pair_open = -0.20;          // slack tendon: the fingers spring open
  double pair_close_goal = 1.20;     // beyond any contact: the current limit sets the pinch force
  double pair_current = 0.78;        // full pinch (about 100 N of differential tension)
  double pair_swing_current = 0.25;  // light pinch while the object swings on the axle
  double pair_release_current = 0.40;  // pinch while 3-4 let go (lowered to the swing current after)
  // 1-2 pinch of the yaw hand-back while 3-4 let go (0: pair_current; never above it). The cube slides
  // along the differential pair's axle as its weight moves to 1-2, pitching it, and more so the harder
  // they pinch; too light a pinch lets it sag down the pads instead. Twelve +90 deg regrasps in a row
  // (seeds 1-6): at the full pinch the pitch grew 3-17 deg and the cube dropped at the 5th-8th; at 0.4 A
  // it settled at 4-5 deg, at 0.35 at 2-3 deg, no drop; at 0.3 it sagged about 1 mm per regrasp and
  // dropped at the 6th-8th (0.25: the 4th).
  double regrasp_pair_current = 0.35;
  // Squaring a tilted cube in 3-4's grip before 1-2 let go (3-4 differential, 1-2 still pinching).
  double square_gain = 0.4;          // rad of 3-4 half-difference per (rad of tilt error * s)
  double square_tol = 0.07;          // rad
  double landing_band = 0.28;        // rad (16 deg): roll landings stay this close to a square (3-4
                                     // square a tilt of up to about 30 deg reliably; swings land +-6 deg)
  double square_timeout_s = 2.0;
  double square_max_difference = 0.30;  // rad of 3-4 half-difference
  double square_accept = 0.21;       // rad left at the timeout that is still safe to let go with
  int square_retreats = 1;           // per action: at that timeout, 3-4 let go and 1-2 keep the cube (the
                                     // job plans on from there); beyond it, or at 0, the action fails
  double pair_speed = 3.0;
  double pair_open_s = 0.35;         // time for the opened fingers to clear the object
  double pair_preapproach = 0.15;    // rad of spool short of the last light pinch's stop: 1-2 wait there
                                     // while 3-4 place the object for a swing (0: they wait open)
  // Before a swing, 1-2 open only to that pre-approach position (they came back to it from fully open
  // anyway), if the object has turned only about the pinch axle since that light pinch (its extent
  // along the axle is the same): the placement starts sooner.
  bool pair_open_to_preapproach = true;
  // A roll or a translation with the palm turned farther than this from zero (the object square to 1-2,
  // so this far off square to 3-4) first turns the palm back with 1-2 still pinching, the object with it
  // (the action then includes that yaw back); 3-4 then take it square. Taken as it was, 3-4 squeezed a
  // cube 40 deg off square out of the hand (yaw 40 deg, then roll 90: dropped, seed 1; at 30 deg it
  // slipped square), and 5 of 40 random mode sequences dropped it in a y or z step after a yaw that
  // left the palm at 40-50 deg (`--sequence "yaw:35,z:3,yaw:-45,y:3" --seed 16`). rad.
  double palm_back_before_take = 0.26;
  // Whether a y or z step turns the palm back first (palm_back_before_take). Not for the sphere: 3-4 take
  // it as it is, and the palm turned back with 1-2 pinching took the yaw with it (yawed 20 deg, then 5 mm
  // of y: 21.7 deg off; without: 1.1-1.9 deg). The truck's take squares it to 3-4 either way (12-43 deg
  // off after 15-40 deg yaws), so it keeps it and a translated goal of its must stay within the limit
  // (translate_reach_distance).
  bool translate_palm_back = true;
  // A roll to a square asked of a cube in 3-4's hold more than translated_hold_y off the axle in y (after
  // a y translation) squares it there: 1-2 pinch at this current, 3-4 square it, both keep it (A; 0: the
  // roll swings as any other, hanging the cube back under the axle).
  double translated_square_current = 0.25;
  double translated_hold_y = 0.004;  // m
  double translated_square_max = 0.26;  // rad: larger rolls swing (18 mm of y tilts the cube 8 deg)
  // The goals a cube can be brought to (hold_distance): square orientations at any yaw, and rolled at
  // most this far (rad) from square about 1-2's axle. The landing band holds such a roll, but a later
  // regrasp or take squares it again, so it has to come last with only palm strokes after it, an order
  // the z-x-z plans do not keep: goals rolled 16 deg (the nearest held orientations to 10 random goals,
  // seeds 1001-1010, through the stack) were reached twice and dropped five times; at 0 the same 10
  // goals' nearest square orientations are reached as face goals are.
  double goal_roll_band = 0.0;
  // A yaw regrasp does not start with the cube tilted about the pinch axle more than this (rad): the
  // action fails, 1-2 still pinching. No landing leaves it there; a push can. Pushed with 0.004-0.010
  // N m during the stroke (seeds 1-3), the takes dropped 1 of 3 cubes 20-25 deg off square and 8 of 13
  // at 25-45 deg (scripts/fig9b.sh seeds 17 and 19: 39-42 deg, dropped; seed 20: 21.9 deg, went on).
  double regrasp_max_tilt = 0.44;
  double regrasp_swing_tol = 0.09;       // rad: newest frame this far from the window's mean = swinging
  // After 3-4's close at the palm limit (where they cannot square it), 1-2 do not let go of a cube tilted
  // about the pinch axle more than this (rad): the close pushes a pushed cube farther off square. A
  // 0.005 N m roll torque during the stroke swung the cube 80 deg, 11 deg off the next square, which
  // passed regrasp_max_tilt; the close pushed it to 25 deg and it fell as 1-2 opened.
  double regrasp_max_tilt_taken = 0.30;
  // Either tilt check (regrasp_max_tilt, regrasp_max_tilt_taken) first undoes the stroke and settles
  // the cube again (3-4 square it in their take with the palm at zero), this many times per yaw action;
  // then the action fails, the cube held.
  int regrasp_tilt_resettles = 1;
  // No resettle of a cube whose centre of mass is less than this (m) below the full axle (after a take
  // it hangs 2-4 mm below): a push had lifted one 2.6 mm above it, and the resettle's lowering dropped it
  // (scripts/fig9b.sh --seed 7 --torque 0.006 --force 0.75); the action fails, the cube held. (Not a
  // check on every take: 1.5 times the pushes leave many a cube 2-4 mm above the axle, and taken from
  // there it went on; such a check stopped 8 of 10 runs.)
  double resettle_min_depth = 0.0;
  // 3-4 do not take an object whose centre of mass is farther than this (m) from the palm axis, for a
  // yaw regrasp (judged at the palm limit), or along 1-2's axle (x), for a translation: the action fails
  // first, 1-2 still pinching. Off centre, 3-4 took it off centre and it pivoted out of the hand: a
  // sphere moved 13.7 mm in y and then yawed -110 deg (`--object sphere --seed 30 --sequence
  // "roll:55,y:-8,z:4,y:-2,yaw:-110"`), a truck whose pinch had drifted 17.6 mm along x then moved in z
  // (`--object truck --seed 8 --sequence "y:-2,z:5,yaw:45,z:2"`). No mode recentres x. At 8 mm a
  // pushed Fig. 9b run (seed 13, 8.8 mm off) stopped that reaches the goal; 9.6 mm went on in a sphere's
  // random sequence.
  double take_max_offset = 0.010;
  // 1-2 do not let go for 3-4 to hold the object alone when its centre of mass hangs farther than this
  // (m) below the full pinch axle: 3-4's pads then meet a cube near its top edges. A pushed roll left
  // the cube 17.8 mm below (scripts/fig9b.sh --seed 6 --torque 0.006 --force 0.75), and the next z
  // step's take dropped it; rolls from a 14-16 mm swing radius (--gait '{"swing_radius": 0.014}'), at
  // 14.7 mm 3 of 3 takes held, at 16.1 mm 3 of 3 dropped it. Translations go down to 15 mm
  // (settle_drop + z_min_below_settle) in 3-4's hold. Tried: 3-4 first lift it, 1-2 pinching at 0.25
  // or 0.40 A: the cube slid down between 1-2's pads, 5 of 6 dropped. 0 = no check.
  double take_max_depth = 0.0155;
  // A swing ends at once, for the full re-pinch, when the centre of mass is this much (m) farther below
  // the light axle than the swing radius: it slides down the light pinch (pushed). A 0.006 N m roll
  // torque for 0.3 s as the swing began (+, seeds 1-3) and 0.009 N m (-) dropped the cube from the light
  // pinch 6 of 6 times; caught, 6 of 6 were held, 18-25 mm low (0.009 N m +: still dropped, also at 2-3
  // mm). --suite acceptance seed 25 is unchanged. 0 = never.
  double swing_slide_catch = 0.005;
  // Initial grasp: 3-4 first (then the settle hands the object to 1-2), or 1-2 first for objects 3-4
  // cannot hold alone or squeeze off their equator (sphere, duck, bunny), placed at the pinch height.
  bool grasp_pair_first = false;
  // What the object's gait can do without dropping it. An action it cannot do is refused when it begins
  // (kFailed, nothing moves, the grasp held), so the controller stops with the object in the hand. The
  // truck, duck and bunny drop in swings and in yaw regrasps, and 3-4 cannot hold the duck or the bunny
  // alone (controller/modes/README.md, "The other objects"): a roll goal dropped each of them (seed 1).
  bool can_roll = true;
  bool can_regrasp = true;     // yaw past the palm's range (else only palm strokes within +-palm_limit)
  bool can_translate = true;   // y and z (3-4 hold the object alone)
  // Fingers 3-4 (motors 1, 2), rad of spool / A / rad/s.
  double finger_open = -0.05;
  double finger_approach_speed = 1.5;
  double finger_contact_current = 0.20;  // present current above this = touching the object
  double finger_squeeze = 0.08;          // goal beyond the contact position
  double finger_regrasp_squeeze = 0.20;  // firmer take for the yaw hand-over (the object slips square)
  double finger_current = 0.90;          // current cap while 3-4 hold and place the object
  double finger_light_current = 0.0;     // current cap of 3-4 in yaw jobs (0 = finger_current)
  double finger_max = 1.4;               // no contact before this = nothing to grip
  double finger_open_speed = 2.5;
  double finger_release_speed = 0.45;    // rad/s of the tendon sum in the coordinated release
  bool settle_release_slow = true;       // settle / yaw regrasp: coordinated release (else open at once)
  double finger_free_current = 0.10;     // A: below this (and past contact) a finger is off the object
  // Palm rotary joint (motor 3), rad.
  double palm_limit = 0.925;             // 53 deg, inside the 55 deg hard stops
  double palm_speed = 2.0;
  double palm_tol = 0.006;
  bool regrasp_palm_to_residual = true;   // yaw regrasp: palm back to the object's yaw residual (else 0)
  // Settle and yaw regrasp: 3-4 put the centre of mass under the axle at the settle height before 1-2
  // (re-)pinch (lowering it by a controlled slip down their pads). Off for objects 3-4 grip firmly (a
  // slip down grippy pads runs away) and that need no settling (a sphere: its centre of mass is on any
  // pinch axle): 1-2 then pinch it where 3-4 hold it.
  bool place_before_pinch = true;
  // Settle: the palm turns to the object's yaw residual while 3-4 hold it, so that 1-2 pinch it
  // squarely (else at zero, a few degrees off square, held by friction). A yaw stroke from a square
  // pinch brings the object to the full palm limit past its square, clear of the 45 deg where the
  // slip to square at the regrasp could go either way.
  bool settle_palm_to_residual = true;
  // 3-4 placement servo (integral law on the tendon sum s and half-difference d: g3 = s + d, g4 = s - d).
  double servo_gain_z = 90.0;            // rad of s per (m of z error * s)
  double servo_gain_y = 110.0;           // rad of d per (m of y error * s); y falls as d grows
  double roll_servo_gain_y = 65.0;       // the same while placing off the axle for a swing (there 3-4's
                                         // difference also tilts the cube, which moves the aim: at 110
                                         // the y loop rang at 2-3 Hz, +-1 mm, at the 3-frame latency)
  double servo_rate = 0.8;               // rad/s cap on s and d rates
  double servo_down_rate = 0.04;         // rad/s cap on a falling s (slip-controlled lowering)
  double slip_velocity_span_s = 0.20;    // window of the centre-of-mass velocity estimate
  double slip_speed = 0.003;             // m/s down: creeping down the pads, stop loosening
  double slip_catch_speed = 0.012;       // m/s down: sliding too fast, tighten a little
  double slip_catch_step = 0.015;        // rad of s added to catch
  double slip_catch_interval_s = 0.15;
  double servo_tol = 0.0006;             // m, on the mean of servo_check_window frames
  int servo_check_window = 8;
  double servo_hold_s = 0.12;
  double servo_timeout_s = 2.5;
  double servo_lower_timeout_s = 8.0;    // a placement that must succeed (may need a slow lowering)
  double servo_accept = 0.0025;          // m: still good enough for it at that timeout
  double slip_fast_current = 0.24;       // A: 3-4 grip this strong is far from slipping
  // A: mean 3-4 present current below which lowering stops (a slip-controlled descent of the cube to 10
  // mm below its start ran away at 0.06-0.11 A, within 0.1 s, and dropped it on 4 of 10 seeds; at 0.12
  // 3 of 9 still dropped it, at 0.14 z steps stopped 4-5 mm down)
  double slip_floor_current = 0.13;
  double slip_floor_hold_s = 1.5;        // s at that floor without a new low: a translation ends there, short
  double slip_floor_progress = 0.0003;   // m: a new low (on the servo's check mean) at the floor
  // A z step down that stopped at the grip floor regrips and goes on, up to this many times (1-2 pinch,
  // 3-4 let go and take afresh, 1-2 open): the fresh take can slip further (the paper's "regripping").
  int z_floor_regrips = 1;
  // No translation takes the centre of mass lower than this below the settled height (axle_z -
  // settle_drop): the target is clamped there and the step ends short. In random 12-step sequences
  // three z steps down in a row took the cube 10 mm below it in 3-4's hold, and the next one slid it
  // out (`--suite random --random-steps 12 --seed 3`, sequences 26 and 87). The acceptance suite's z
  // steps go 8-10.5 mm down.
  double z_min_below_settle = 0.011;
  // No z step goes lower than this below the height the grasp left the object at (0: no such bound).
  // The sphere's 3-4 lowering stops at its grip floor about 3 mm down; with its physics varied
  // (mode_characterize --randomise, --sequence roll:-90,z:-5x3, seeds 1-6) the first step went 4.4-5.6
  // mm down and the second, from there, dropped it in 3 of 6 runs.
  double z_min_below_grasp = 0.0;
  double servo_min_below_contact = 0.10;  // s never goes below contact - this (grip kept)
  // Geometry (hand frame), m.
  // The pads sit lower under a light pinch (the distal links curl less): one axle height per pinch.
  double axle_z = -0.1234;               // default axle height, full pinch, 50 mm wide object
  double axle_z_light = -0.1258;         // default axle height, light (swing) pinch
  double axle_learn_rate = 0.5;          // weight of a swing's axle estimate
  double axle_learn_bound = 0.005;       // learned axle stays within this of the default
  double settle_drop = 0.004;            // centre of mass below the axle when settled
  double pinch_drag = 0.0027;            // initial estimate of how far a full 1-2 pinch lifts the object
  double pinch_drag_light = 0.0005;      // the same for a light pinch
  double pinch_drag_learn_rate = 0.5;    // weight of each pinch's measured lift
  // Centre of mass off the axle before a swing, and so below it after: near the settle height, so that
  // a yaw can start from that hang (yaw_from_hanging; from 9 mm it dropped the cube in 7 of 8 mixed
  // sequences, 3-4 taking it too low at the palm limit). Roll errors and times are unchanged.
  double swing_radius = 0.005;
  // Small swings (asked below swing_small_below) from swing_radius_small instead (0: never): the
  // gravity torque that overcomes the axle's static torsion grows with the radius, so they land nearer
  // their aim (at 5 mm a 15 deg swing often stalled 7-12 deg short).
  double swing_radius_small = 0.0;
  double swing_small_below = 0.70;       // rad (40 deg)
  // Roll.
  double roll_max_step = 1.66;           // rad (95 deg) per swing
  double swing_gain = 0.93;              // landed / asked swing angle, first guess (learned)
  double swing_gain_learn_rate = 0.3;
  // Learn the gain from where the object lands once 1-2 pinch fully again (what the next swing's aim is
  // judged by), not from where the swing came to rest: a swing can stall on the axle's static torsion
  // with the centre of mass within swing_rest_offset of under it (seen at 59-63 of 91-100 deg asked) and
  // the full re-pinch then carries it on by 25-30 deg.
  bool swing_gain_from_landing = true;
  double swing_radius_min = 0.003;       // m: closest the centre of mass is put to the axle
  bool swing_lower = true;               // always swing from swing_radius (lowering by controlled slip
                                         // when needed); false: from the depth it already hangs at
  double swing_timeout_s = 2.5;
  double swing_release_speed = 0.7;      // rad/s of 3-4's tendon sum as they let the object swing (0: finger_release_speed)
  double swing_rest_offset = 0.003;      // m: a swing is over when the centre of mass rests this close to
                                         // straight under the axle
  // Final correction of a roll whose target is a square (objects with square faces): a landing more
  // than roll_correct_tol off the target, with the target within roll_correct_band of a square, is
  // squared, by 3-4 while 1-2 keep their pinch (roll_correct_in_pinch) or by a settle (3-4 take, which
  // squares the tilt, 1-2 re-pinch under the centre of mass). The swing's landing scatters by several
  // degrees at the tracker's latency; the squaring is feedback.
  bool roll_correct = true;
  double roll_correct_tol = 0.024;       // rad (1.4 deg; at 2.9 one mixed sequence of 8 ended 5.2 deg off,
                                         // at 1.7 with the gain learned from the landing one of 23 ended 3.3)
  double roll_correct_band = 0.09;       // rad (5.2 deg)
  bool roll_correct_in_pinch = true;     // squared by 3-4 while 1-2 keep pinching (else by a settle)
  double roll_correct_square_tol = 0.02;   // rad (1.1 deg): tolerance of that squaring
  double roll_correct_square_gain = 1.2;   // its gain (square_gain's 0.4 left 1 deg for 2 s)
  // rad/s of 3-4 closing on the hanging cube for that squaring (0: finger_approach_speed). 2.5 for every
  // 3-4 close dropped the cube in 1 of 20 randomised runs (a z step, a small roll); for the roll's take
  // as well it knocked the cube in yaw (7.3 deg off-axis in 15 deg rolls, was 4.9); here it saves 0.3 s
  // per 90 deg of roll.
  double roll_correct_approach_speed = 2.5;
  // Roll by 3-4's differential instead of the swing (objects whose centre of mass stays on the pinch
  // axle, a sphere): 1-2 pinch, 3-4 close and stroke their half-difference toward the wanted roll (by
  // feedback on the estimate), 3-4 open; repeated.
  bool roll_by_fingers = false;
  double finger_roll_squeeze = 0.15;         // rad of 3-4 goal beyond contact before a stroke
  double finger_roll_recentre = 0.0025;      // m: |y| of the centre of mass that 3-4 first put back
  double finger_roll_max_rise = 0.016;       // m: centre of mass above the axle estimate: strokes stop
  double finger_roll_max_shift = 0.006;      // m: |y| of the centre of mass where strokes stop
  double finger_roll_current = 0.3;          // A: 3-4 current cap in a finger roll
  double finger_roll_gain = 3.0;             // rad/s of half-difference per rad of roll error
  double finger_roll_rate = 0.4;             // rad/s cap
  double finger_roll_max_difference = 0.15;  // rad of half-difference: the end of a stroke
  double finger_roll_stroke_s = 3.0;
  double finger_roll_tol = 0.02;             // rad
  double finger_roll_done_band = 0.05;      // rad: this close to its goal, a roll with no room for another
                                             // stroke (crept to the bounds below) ends done, not failed
  double finger_roll_min_stroke = 0.05;      // rad: cycles allowed = 3 + |roll| / this
  double finger_roll_stall = 0.01;           // rad: a stroke with less progress made none
  double finger_roll_pair_current = 0.78;    // A: 1-2 pinch while 3-4 stroke (it must hold the object in
                                             // y; a 0.25 A pinch let the push shove it out sideways)
  double finger_roll_hold_current = 0.78;    // A: 1-2 pinch while 3-4 let go (its torsional friction keeps
                                             // the roll: with none, the release dragged it all back)
  // rad/s of the tendon sum in a finger roll's release (0: finger_release_speed). A slow release drags
  // the object back: at 0.45 the sphere's -90 deg rolls from the grasp ended at +34 to -16 deg (seeds
  // 1-6), at 2.5 five of six reached -90 (mode_characterize --object sphere --sequence roll:-90).
  double finger_roll_release_speed = 0.0;
  // A finger roll that reaches the creep bounds above (up or sideways) after its first stroke ends
  // there, short, instead of failing: the step reports what it got, and the controller's recovery
  // lowers the object (z_sag_current) or moves it back in y and plans the rest (a roll that can make no
  // progress that way is stopped by the controller's no-progress count). Failed there, 4 of
  // 12 random sphere goals stopped (seeds 3103, 3105, 3108, 3111, through the stack); ended short, with
  // the z steps below, all 12 were reached, and 12 of 12 more (seeds 3201-3212; 0 of 12 before).
  bool finger_roll_end_short = false;
  // A z step down of an object that 1-2 alone hold and that its own weight lowers through their
  // loosened pinch (the sphere, which creeps up the pads; 3-4's slip-controlled lowering stops at their
  // grip floor, about 3 mm down): 1-2 loosen to z_sag_current until the centre of mass is at the target,
  // the pair has opened z_sag_open or z_sag_s has passed, and pinch again at z_sag_hold_current;
  // repeated while it goes down (0.3 mm a cycle at least, z_sag_cycles at most). Never below z_sag_floor
  // above the height the grasp left it at: after a roll that had not crept (-90 deg from the grasp) the
  // second loosening dropped 2 of 8 spheres with their physics varied, from 3.7 mm below it. A step that
  // starts at that floor or below it, or with 3-4 holding the object (after a y or z step: 1-2's pinch
  // first lifted it 2.1 mm), lowers by 3-4 as for the other objects. 0: off.
  double z_sag_current = 0.0;
  double z_sag_hold_current = 0.78;
  double z_sag_s = 0.5;
  double z_sag_open = 0.25;       // rad
  double z_sag_tol = 0.0005;      // m
  double z_sag_floor = 0.001;     // m above the grasp's height
  int z_sag_cycles = 12;
  // A roll cycle whose take (3-4 closing and squaring the cube, 1-2 still pinching) has already turned
  // it, the cycle's way, further than landing_band (only a push leaves a cube that far off a square) and
  // to within this of the cycle's target swings no more: 1-2 pinch it afresh where 3-4 hold it and 3-4
  // let go, and the roll's correction in the pinch takes out the rest (rad; 0: always swing; half the
  // landing band). A push had swung the cube 50 deg on 1-2's axle, the take squared it to where the roll
  // was going, and the needless swing's placement lowered it in 3-4's hold at the slip limit for 1.8 s,
  // where a 0.5 N push dropped it (scripts/fig9b.sh --seed 45). Taken over more than half the cycle's
  // roll instead, it ended 15 deg steps that began off a square short of their aim (acceptance seed 1:
  // 3.62 deg mean error against 2.92).
  double roll_done_by_take = 0.14;
  // Rest detection from the pose estimates.
  double rest_angular_speed = 0.30;      // rad/s
  double rest_linear_speed = 0.010;      // m/s
  // Safety.
  double pose_timeout_s = 1.0;           // no valid pose for this long = failure
  double drop_depth = 0.030;             // centre of mass this far below the axle = dropped
  double max_rotation = 4.0 * M_PI;      // rad, largest |magnitude| of one rotation action
  double max_translation = 0.020;        // m, largest |magnitude| of one translation action
  double yaw_tol = 0.015;                // rad: regrasp stage is done when the rest is below this
  // Yaw straight from the hang a roll leaves (1-2 pinching, centre of mass swing_radius below the
  // axle), without a settle first (3-3.5 s: a yaw right after a roll took 8 s, now 4.7-5.1), since the
  // regrasp at the palm limit places the object at the settle height anyway. Only if the palm alone
  // does the yaw, or the object's yaw is off square by less than yaw_hang_tol against the stroke: the
  // slip to square at the limit needs it well past 45 deg from its last square (at 5 deg against, 3-4
  // took it at 47 deg and dropped it). Only with place_before_pinch (the regrasp's placement).
  bool yaw_from_hanging = true;
  double yaw_hang_tol = 0.035;           // rad (2 deg)
  double yaw_hang_depth = 0.003;         // m: and only hanging at most this far below the settled height
  // ... and only with the cube square about the pinch axle within this: a roll that landed off square
  // (a small one, or one kept in the landing band) is squared by the settle first. Skipped, 3-4 took a
  // cube rolled 17 deg at the palm limit and dropped it (`--sequence "roll:15,yaw:90,roll:-15,yaw:-90,
  // roll:20,yaw:-90"`, seeds 1, 3 and 4).
  double yaw_hang_max_tilt = 0.09;       // rad (5 deg)
  int pose_window = 5;                   // frames averaged for a measurement
};

// Counters of rejected inputs (bad pose frames, bad motor status, invalid actions).
struct InputRejects {
  int64_t bad_pose = 0;
  int64_t bad_status = 0;
  int64_t bad_action = 0;
};

// The orientations the Model Q's modes leave a cube held in: 1-2 pinch two opposite faces, their axle
// horizontal, so some face normal lies in the hand's x-y plane (no mode tilts it out: neither pinch
// axle turns the cube about hand y); rolled about that axle at most roll_band from a square (at most
// the gait's landing band: 3-4 cannot take a cube tilted near 45 deg), yawed anyhow (palm, regrasps).
// That is Rz(yaw) Rx(roll) S, S one of the cube's 24 symmetries, |roll| <= roll_band. Returns the
// distance (rad) of R from that set, as the pitch and the roll beyond the band of the best S
// (sqrt(pitch^2 + excess^2): the geodesic distance to the set for small values), and the nearest
// member if asked.
double cube_hold_distance(const Eigen::Quaterniond& orientation, double roll_band, Eigen::Quaterniond* nearest = nullptr);
// The distance (rad) of R from the cube's 24 square orientations (every face along a hand axis: no
// yaw, roll or pitch off square), and the nearest one if asked.
double cube_square_distance(const Eigen::Quaterniond& orientation, Eigen::Quaterniond* nearest = nullptr);

enum class GraspState { kOpen, kPair, kFingers, kBoth };
const char* to_string(GraspState g);

class ModelQExecutor : public ModeExecutor {
 public:
  explicit ModelQExecutor(const ObjectModel& object = {}, const GaitConfig& config = {});

  void begin_grasp(int64_t utime, const PoseEstimate& pose, const MotorStatus& motors) override;
  void begin_action(const Action& action, int64_t utime, const PoseEstimate& pose,
                    const MotorStatus& motors) override;
  StepResult step(int64_t utime, const PoseEstimate& pose, const MotorStatus& motors) override;
  MotorCommand hold(const MotorStatus& motors) const override;
  int64_t regrasps() const override { return regrasps_; }
  // For a cube (yaw_period > 0): cube_hold_distance with goal_roll_band; else 0.
  double hold_distance(const Eigen::Quaterniond& orientation, Eigen::Quaterniond* nearest = nullptr) const override;
  // With can_roll: hold_distance. Without: the start turned about hand z, by palm strokes within
  // +-palm_limit, or by any yaw with can_regrasp.
  double reach_distance(const Eigen::Quaterniond& start, const Eigen::Quaterniond& goal,
                        Eigen::Quaterniond* nearest = nullptr) const override;
  std::string reach_limits() const override;
  double translate_reach_distance(const Eigen::Quaterniond& start, const Eigen::Quaterniond& goal,
                                  Eigen::Quaterniond* nearest = nullptr) const override;
  std::string translate_reach_limits() const override;
  // Rolls with can_roll, translations with can_translate; yaw always.
  bool has_mode(Mode mode) const override;
  // A cube's, squared in 3-4's hold (plan_square_in_hold); not the sphere's finger rolls (they recentre).
  bool rolls_in_place() const override {
    return object_.yaw_period > 0.0 && cfg_.translated_square_current > 0.0 && has_mode(Mode::kRotX);
  }
  // For a cube: cube_square_distance. A y or z step ends in 3-4's hold with the palm at zero (turned
  // back first, 1-2 pinching, when it is turned: palm_back_before_take), the cube slipped square to
  // their pads; whatever yaw the palm gave it is gone. Else 0.
  double translate_hold_distance(const Eigen::Quaterniond& orientation,
                                 Eigen::Quaterniond* nearest = nullptr) const override;
  std::string translate_hold_limits() const override;

  // Extensions beyond the lead's interface (used by tools and tests).
  bool busy() const { return busy_; }
  GraspState grasp_state() const { return grasp_; }
  bool settled() const { return settled_; }
  // Current pinch-axle height estimates (full / light pinch), m.
  double axle_z(bool light = false) const { return light ? axle_light_z_ : axle_z_; }
  double pinch_drag(bool light) const { return pinch_drag_[light ? 1 : 0]; }
  int64_t swings() const { return swings_; }
  int64_t floor_stops() const { return floor_stops_; }  // lowerings stopped at the grip floor
  double swing_gain() const { return swing_gain_; }
  const InputRejects& rejects() const { return rejects_; }
  const GaitConfig& config() const { return cfg_; }
  const ObjectModel& object() const { return object_; }
  // Starts a settle step on its own (the object ends settled under the pinch axle).
  void begin_settle(int64_t utime, const PoseEstimate& pose, const MotorStatus& motors);
  // Hands the object from 1-2 to 3-4 (the regrasp of the yaw gait, without moving the palm): 3-4 take
  // it, 1-2 let go; it ends held by 3-4. Used by the regrasp characterization (Fig. 7).
  void begin_handover(int64_t utime, const PoseEstimate& pose, const MotorStatus& motors);
  const std::string& phase() const { return phase_name_; }
  // Optional trace of decisions and phase ends (for tools; never needed for control).
  void set_trace(std::function<void(const std::string&)> trace) override { trace_ = std::move(trace); }

 private:
  struct Phase {
    std::string name;
    double min_s = 0.0;
    double max_s = 5.0;
    bool timeout_fails = false;
    std::function<void()> enter;
    std::function<bool()> tick;  // true = done (checked once min_s has passed)
  };

  enum class Job { kNone, kGrasp, kSettle, kHandover, kYaw, kRoll, kTransY, kTransZ };

  // Input handling.
  bool accept_pose(const PoseEstimate& pose);
  bool accept_motors(const MotorStatus& motors);
  void start(Job job, int64_t utime, const PoseEstimate& pose, const MotorStatus& motors);
  void fail(const std::string& why);
  // A yaw regrasp's take found the cube pushed far off square: the stroke is undone and the cube
  // settled again (up to regrasp_tilt_resettles times per action), or the action fails.
  void resettle_or_fail(const std::string& why);

  // Planning of the next phases of the running job; false when the job is complete.
  bool plan_next();
  void plan_palm_back_before_take(const std::string& what);
  void plan_settle();
  void plan_close_fingers(double squeeze, double speed = 0.0);  // speed 0: finger_approach_speed
  // to_preapproach: only as far as the pre-approach position (pair_open_to_preapproach), else fully.
  // before_open: a phase of the caller's, run after the take's checks, just before 1-2 let go.
  // take_checks: 3-4 square the cube and the depth check runs first (off: they have just run).
  void plan_open_pair(bool to_preapproach = false, Phase* before_open = nullptr, bool take_checks = true);
  // learn: the swing's light pinch and the full pinch learn their lift and stop (not the yaw hand-back's
  // lighter pinch: it lifts less, and the object sags in it as 3-4 let go).
  void plan_close_pair(double current, bool learn = true);
  void plan_loosen_pair(double current);
  // 3-4 (closed on the object, 1-2 pinching, palm at zero) turn it square about the pinch axle by their
  // difference; must_reach: fail at the timeout unless within square_accept (1-2 are to let go next).
  void plan_square_in_grip(double tol, double gain, bool must_reach);
  void plan_open_fingers(double speed);
  // Coordinated release onto the 1-2 pinch: the 3-4 tendon sum falls, their difference is kept (the
  // object is not pushed sideways); the pinch goes to after_current once 3-4 are off. speed 0:
  // finger_release_speed.
  void plan_release_fingers(double pinch_current, double after_current, double speed = 0.0);
  void plan_palm(std::function<double()> target, const std::string& name);
  void plan_servo(std::function<Eigen::Vector2d()> target, const std::string& name, double tol, bool must_reach,
                  bool long_timeout, double gain_y = 0.0);  // gain_y 0: servo_gain_y
  void plan_wait_rest(const std::string& name, double min_s, double max_s);
  void plan_mark_settled();  // a phase that records the settled state (centre of mass under the axle)
  void plan_yaw_regrasp();
  void plan_roll_cycle(double cycle_target);
  void learn_swing_gain(double turned, const char* what);  // from a swing's turn (swing_asked_ known)
  void plan_palm_rezero();
  bool plan_next_finger_roll();
  bool plan_next_sag();
  double sag_floor() const;  // lowest centre-of-mass height a sag goes to (-inf before a grasp)
  bool plan_roll_correction(double rem);
  bool plan_square_in_hold();
  static constexpr int kSquaredInHold = 77;  // a roll job's stage once squared in 3-4's hold
  // rad: 3-4's difference turns the object about hand x only with the palm this near zero (squaring).
  static constexpr double kSquarePalmTol = 0.05;
  double finger_current() const;  // 3-4's current cap for the running job

  // Measurements from the pose history.
  Eigen::Vector3d com() const;                 // windowed mean, hand frame
  Eigen::Quaterniond orientation() const;      // windowed mean
  bool have_pose() const { return !history_.empty(); }
  bool resting() const;                        // at rest on the frames since the phase began
  double yaw_residual() const;                 // object yaw modulo its period, rad
  double roll_residual() const;                // object tilt about x modulo its period, rad
  double tilt_about_pinch_axle() const;       // the roll residual about 1-2's axle (palm-turned x), rad
  double tilt_about_pinch_axle(const Eigen::Quaterniond& q) const;  // the same for one orientation
  // The larger of the newest frame's and the window mean's (a swing shows first in the newest);
  // spread: how far apart they are (swinging).
  double worst_tilt_about_pinch_axle(double* spread = nullptr) const;
  // A yaw job may start from the hang a roll leaves, without a settle (yaw_from_hanging).
  bool yaw_from_hang_ok() const;
  void checkpoint();                           // accumulate measured progress since the last call
  double palm() const { return motors_.position[3]; }
  Eigen::Vector2d settle_target() const;

  void set_pair(double goal, double current, double speed);
  void set_fingers(double g3, double g4, double current, double speed);
  void set_palm(double goal);

  ObjectModel object_;
  GaitConfig cfg_;
  MotorCommand cmd_{};
  MotorStatus motors_{};
  bool have_motors_ = false;
  PoseHistory history_;
  int64_t now_ = 0;
  int64_t last_valid_pose_ = 0;
  double dt_ = 0.0;

  // Job state.
  Job job_ = Job::kNone;
  bool busy_ = false;
  bool failed_ = false;
  std::string failure_;
  Action action_{};
  int stage_ = 0;
  bool measured_ = false;
  int64_t measure_from_ = 0;
  double progress_ = 0.0;           // measured rotation (about the job's axis) or translation so far
  Eigen::Quaterniond checkpoint_q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d start_com_ = Eigen::Vector3d::Zero();
  int cycles_ = 0;
  int square_retreats_ = 0;        // this action's retreats from a tilt 3-4 could not square
  int max_cycles_ = 0;
  int stalls_ = 0;
  double yaw_rem_open_loop_ = 0.0;  // yaw left to do after a palm stroke planned open loop

  std::deque<Phase> phases_;
  bool phase_entered_ = false;
  int64_t phase_start_ = 0;
  std::string phase_name_;

  // Phase-local state.
  bool contact_[2] = {false, false};
  double contact_pos_[2] = {0.0, 0.0};
  int64_t contact_time_ = 0;
  double servo_s_ = 0.0, servo_d_ = 0.0;
  int64_t servo_ok_since_ = -1;
  int64_t servo_floor_since_ = -1;
  double servo_floor_low_ = 0.0;
  int64_t last_catch_ = 0;
  Eigen::Vector2d servo_err_ = Eigen::Vector2d::Zero();
  double fingers_contact_mean_ = 0.0;
  // Swing bookkeeping (for the axle estimate).
  Eigen::Vector3d swing_com0_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond swing_q0_ = Eigen::Quaterniond::Identity();
  double cycle_target_ = 0.0;
  double swing_aim_ = 0.0;       // aim (without bias) when the light pinch closed
  double swing_asked_ = 0.0;     // aim including the friction allowance
  double swing_rho_ = 0.0;       // distance of the centre of mass from the axle at the pinch, m
  double swing_gain_ = 1.0;      // learned landed / asked ratio
  Eigen::Vector3d servo_start_com_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond cycle_q0_ = Eigen::Quaterniond::Identity();

  // Hand state.
  GraspState grasp_ = GraspState::kOpen;
  GraspState plan_grasp_ = GraspState::kOpen;  // grasp state after the phases planned so far
  bool pair_loose_planned_ = false;
  bool loosen_needed_ = false;
  bool settled_ = false;
  // The last roll ended pinched where 3-4 held the cube (roll_done_by_take), not hanging as a swing leaves
  // it: the next yaw settles first (from there, a yaw taken as from a hang dropped it at the palm limit,
  // scripts/fig9b.sh --seed 48). Cleared by that settle, or by a swing (a true hang).
  bool settle_before_yaw_ = false;
  int yaw_resettles_ = 0;      // pushed-cube recoveries of the running yaw (regrasp_tilt_resettles)
  bool yaw_resettle_ = false;  // the next yaw stage settles first (a recovery)
  double axle_z_ = 0.0;
  double axle_light_z_ = 0.0;
  double repinch_z0_ = 0.0;
  double pinch_drag_[2] = {0.0, 0.0};  // learned lift of a full [0] / light [1] pinch from 3-4's hold, m
  double pinch_z0_ = 0.0;
  std::optional<double> pair_light_contact_;  // spool position where the last light 1-2 pinch stopped
  Eigen::Quaterniond pair_light_q_ = Eigen::Quaterniond::Identity();  // object orientation then
  int64_t regrasps_ = 0;
  int64_t swings_ = 0;
  int64_t floor_stops_ = 0;
  double grasp_com_z_ = std::numeric_limits<double>::quiet_NaN();  // where the grasp left the object
  double sag_last_z_ = 0.0;                                          // z at the last sag cycle's start
  bool z_by_sag_ = false;                                            // this z step lowers by loosening 1-2
  int64_t floor_stops_at_start_ = 0;  // floor_stops_ when the running job began
  InputRejects rejects_;
  std::function<void(const std::string&)> trace_;
  void trace(const std::string& what) const;
};

}  // namespace fg::modes
