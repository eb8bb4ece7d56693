#include "fg/modes/model_q_modes.hpp"

namespace fg::modes {

ObjectModel object_model_for(const std::string& name) {
  ObjectModel m;
  m.name = name;
  m.yaw_period = name == "cube" ? M_PI / 2.0 : 0.0;
  return m;
}

GaitConfig gait_for(const std::string& name) {
  GaitConfig g;
  const double light_offset = g.axle_z_light - g.axle_z;
  if (name == "sphere" || name == "truck") g.axle_z = -0.118;
  if (name == "duck" || name == "bunny") g.axle_z = -0.126;
  g.axle_z_light = g.axle_z + light_offset;
  // 3-4 first lifts a cube into place; the sphere, duck and bunny are better pinched first by 1-2 at
  // their placement (3-4's slippery pads would squeeze them off their equator or cannot hold them).
  g.grasp_pair_first = name == "sphere" || name == "duck" || name == "bunny";
  if (name == "sphere") {
    // The sphere's scene gives the pads grippy contacts with it (a pad's friction depends on both
    // materials; models/scene_sphere.xml): 3-4 hold it alone, and it needs no slip (no square to slip
    // to), so the yaw hand-back happens where 3-4 took it, with no placement (a controlled slip down
    // grippy pads ran away and dropped it). Light pinch and 3-4 takes: every take and pinch drags the
    // sphere up the pads (1-2 mm per regrasp at these currents, 3-10 mm at the defaults). Its centre of
    // mass is on any pinch axle, so it is rolled by 3-4's differential, not swung.
    g.place_before_pinch = false;
    g.pair_current = 0.35;
    g.finger_light_current = 0.3;
    g.finger_regrasp_squeeze = 0.03;
    g.roll_by_fingers = true;
    // A fast release keeps the stroke (at 0.45 rad/s it dragged the -90 deg rolls back to +34..-16 deg
    // on seeds 1-6; at 2.5, 5 of 6 reached -90 and the +90 ones still did).
    g.finger_roll_release_speed = 2.5;
    g.translate_palm_back = false;
    // Its light takes grip below the cube's floor: at 0.13 A a z step stopped 2.2 mm down, at 0.06 A 3.4
    // mm; with no floor the first z -5 mm step ran away and dropped it (seed 1).
    g.slip_floor_current = 0.06;
    // A regrip at that floor and a second descent from the fresh take ran away and dropped it (seed 1,
    // the characterization's z block, 12 mm down).
    g.z_floor_regrips = 0;
    // Its rolls creep it up the pads (controller/modes/README.md, Known limits); a z step down lowers it
    // through 1-2's loosened pinch, and a roll at the creep bound ends short, so that the recovery's z
    // steps lower it and the roll goes on: random goals over SO(3), seeds 3101-3112 and 3201-3212,
    // through the stack: 24 of 24 reached (2 of 24 before: the rolls stopped at the bound, the z steps at
    // 3-4's grip floor). Its 3-4 lowering stays within 4 mm of the grasp's height (z_min_below_grasp).
    g.z_sag_current = 0.3;
    g.finger_roll_end_short = true;
    g.z_min_below_grasp = 0.004;
  }
  // The truck's placement by a controlled slip down 3-4's pads runs away at the tracker's latency (three
  // frames) and drops it before the first action; pinched where 3-4 hold it, it is grasped.
  if (name == "truck") g.place_before_pinch = false;
  // Their swings and yaw regrasps drop them; 3-4 cannot hold the duck or the bunny alone (the table in
  // controller/modes/README.md).
  if (name == "truck" || name == "duck" || name == "bunny") {
    g.can_roll = false;
    g.can_regrasp = false;
  }
  if (name == "duck" || name == "bunny") g.can_translate = false;
  // 1-2's differential lets a hard pinch squeeze the bunny along its axle, off its sloped flanks: at the
  // full 0.78 A it ended 31 mm along x and tilted 8.5-9.2 deg (seeds 1-6), which no yaw takes out; at
  // 0.4 A, 8-9 mm and 1.4-2.5 deg. 0.4 A still held it through a 1 N push down and a 0.004 N m roll
  // push (the full pinch lost it to that push); 0.3 A tilted it less but dropped it in both.
  if (name == "bunny") g.pair_current = 0.4;
  return g;
}

ModelQModesConfig model_q_config_for(const std::string& name) {
  ModelQModesConfig c;
  c.object = object_model_for(name);
  c.gait = gait_for(name);
  return c;
}

std::unique_ptr<ModeExecutor> make_model_q_executor(const ModelQModesConfig& config) {
  return std::make_unique<ModelQExecutor>(config.object, config.gait);
}

}  // namespace fg::modes
