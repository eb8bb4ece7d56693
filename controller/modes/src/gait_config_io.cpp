// Every GaitConfig field as a named, typed configuration key (fg::ConfigBinder), so a JSON file can
// override any gait parameter of a run without a rebuild: `mode_characterize --gait FILE`,
// `controller --gait FILE`. Keys are the field names, documented in model_q_executor.hpp. A key
// that is not a field, or a value of the wrong type, is an error naming the file.
#include "fg/modes/gait_config_io.hpp"

namespace fg::modes {

// A field added to (or removed from) GaitConfig changes its size: bind it below (under its own name),
// then update this number. The round-trip test checks that every bound key lands in its own field.
static_assert(sizeof(GaitConfig) == 1096, "GaitConfig changed: bind the new field in bind_gait()");

void bind_gait(fg::ConfigBinder& b, GaitConfig* g) {
  b.add("pair_open", &g->pair_open, "");
  b.add("pair_close_goal", &g->pair_close_goal, "");
  b.add("pair_current", &g->pair_current, "");
  b.add("pair_swing_current", &g->pair_swing_current, "");
  b.add("pair_release_current", &g->pair_release_current, "");
  b.add("regrasp_pair_current", &g->regrasp_pair_current, "");
  b.add("square_gain", &g->square_gain, "");
  b.add("square_tol", &g->square_tol, "");
  b.add("landing_band", &g->landing_band, "");
  b.add("square_timeout_s", &g->square_timeout_s, "");
  b.add("square_max_difference", &g->square_max_difference, "");
  b.add("square_accept", &g->square_accept, "");
  b.add("square_retreats", &g->square_retreats, "");
  b.add("pair_speed", &g->pair_speed, "");
  b.add("pair_open_s", &g->pair_open_s, "");
  b.add("pair_preapproach", &g->pair_preapproach, "");
  b.add("pair_open_to_preapproach", &g->pair_open_to_preapproach, "");
  b.add("palm_back_before_take", &g->palm_back_before_take, "");
  b.add("goal_roll_band", &g->goal_roll_band, "");
  b.add("regrasp_max_tilt", &g->regrasp_max_tilt, "");
  b.add("regrasp_swing_tol", &g->regrasp_swing_tol, "");
  b.add("regrasp_max_tilt_taken", &g->regrasp_max_tilt_taken, "");
  b.add("regrasp_tilt_resettles", &g->regrasp_tilt_resettles, "");
  b.add("resettle_min_depth", &g->resettle_min_depth, "");
  b.add("take_max_offset", &g->take_max_offset, "");
  b.add("take_max_depth", &g->take_max_depth, "");
  b.add("swing_slide_catch", &g->swing_slide_catch, "");
  b.add("grasp_pair_first", &g->grasp_pair_first, "");
  b.add("can_roll", &g->can_roll, "");
  b.add("can_regrasp", &g->can_regrasp, "");
  b.add("can_translate", &g->can_translate, "");
  b.add("finger_open", &g->finger_open, "");
  b.add("finger_approach_speed", &g->finger_approach_speed, "");
  b.add("finger_contact_current", &g->finger_contact_current, "");
  b.add("finger_squeeze", &g->finger_squeeze, "");
  b.add("finger_regrasp_squeeze", &g->finger_regrasp_squeeze, "");
  b.add("finger_current", &g->finger_current, "");
  b.add("finger_light_current", &g->finger_light_current, "");
  b.add("finger_max", &g->finger_max, "");
  b.add("finger_open_speed", &g->finger_open_speed, "");
  b.add("finger_release_speed", &g->finger_release_speed, "");
  b.add("settle_release_slow", &g->settle_release_slow, "");
  b.add("finger_free_current", &g->finger_free_current, "");
  b.add("palm_limit", &g->palm_limit, "");
  b.add("palm_speed", &g->palm_speed, "");
  b.add("palm_tol", &g->palm_tol, "");
  b.add("regrasp_palm_to_residual", &g->regrasp_palm_to_residual, "");
  b.add("place_before_pinch", &g->place_before_pinch, "");
  b.add("settle_palm_to_residual", &g->settle_palm_to_residual, "");
  b.add("servo_gain_z", &g->servo_gain_z, "");
  b.add("servo_gain_y", &g->servo_gain_y, "");
  b.add("roll_servo_gain_y", &g->roll_servo_gain_y, "");
  b.add("servo_rate", &g->servo_rate, "");
  b.add("servo_down_rate", &g->servo_down_rate, "");
  b.add("slip_velocity_span_s", &g->slip_velocity_span_s, "");
  b.add("slip_speed", &g->slip_speed, "");
  b.add("slip_catch_speed", &g->slip_catch_speed, "");
  b.add("slip_catch_step", &g->slip_catch_step, "");
  b.add("slip_catch_interval_s", &g->slip_catch_interval_s, "");
  b.add("servo_tol", &g->servo_tol, "");
  b.add("servo_check_window", &g->servo_check_window, "");
  b.add("servo_hold_s", &g->servo_hold_s, "");
  b.add("servo_timeout_s", &g->servo_timeout_s, "");
  b.add("servo_lower_timeout_s", &g->servo_lower_timeout_s, "");
  b.add("servo_accept", &g->servo_accept, "");
  b.add("slip_fast_current", &g->slip_fast_current, "");
  b.add("slip_floor_current", &g->slip_floor_current, "");
  b.add("slip_floor_hold_s", &g->slip_floor_hold_s, "");
  b.add("slip_floor_progress", &g->slip_floor_progress, "");
  b.add("z_floor_regrips", &g->z_floor_regrips, "");
  b.add("z_min_below_grasp", &g->z_min_below_grasp, "");
  b.add("z_min_below_settle", &g->z_min_below_settle, "");
  b.add("servo_min_below_contact", &g->servo_min_below_contact, "");
  b.add("axle_z", &g->axle_z, "");
  b.add("axle_z_light", &g->axle_z_light, "");
  b.add("axle_learn_rate", &g->axle_learn_rate, "");
  b.add("axle_learn_bound", &g->axle_learn_bound, "");
  b.add("settle_drop", &g->settle_drop, "");
  b.add("pinch_drag", &g->pinch_drag, "");
  b.add("pinch_drag_light", &g->pinch_drag_light, "");
  b.add("pinch_drag_learn_rate", &g->pinch_drag_learn_rate, "");
  b.add("swing_radius", &g->swing_radius, "");
  b.add("swing_radius_small", &g->swing_radius_small, "");
  b.add("swing_small_below", &g->swing_small_below, "");
  b.add("roll_max_step", &g->roll_max_step, "");
  b.add("swing_gain", &g->swing_gain, "");
  b.add("swing_gain_learn_rate", &g->swing_gain_learn_rate, "");
  b.add("swing_gain_from_landing", &g->swing_gain_from_landing, "");
  b.add("swing_radius_min", &g->swing_radius_min, "");
  b.add("swing_lower", &g->swing_lower, "");
  b.add("swing_timeout_s", &g->swing_timeout_s, "");
  b.add("swing_release_speed", &g->swing_release_speed, "");
  b.add("swing_rest_offset", &g->swing_rest_offset, "");
  b.add("roll_correct", &g->roll_correct, "");
  b.add("roll_correct_tol", &g->roll_correct_tol, "");
  b.add("roll_correct_band", &g->roll_correct_band, "");
  b.add("roll_correct_in_pinch", &g->roll_correct_in_pinch, "");
  b.add("roll_correct_square_tol", &g->roll_correct_square_tol, "");
  b.add("roll_correct_square_gain", &g->roll_correct_square_gain, "");
  b.add("roll_correct_approach_speed", &g->roll_correct_approach_speed, "");
  b.add("roll_by_fingers", &g->roll_by_fingers, "");
  b.add("finger_roll_squeeze", &g->finger_roll_squeeze, "");
  b.add("finger_roll_recentre", &g->finger_roll_recentre, "");
  b.add("finger_roll_done_band", &g->finger_roll_done_band, "");
  b.add("translate_palm_back", &g->translate_palm_back, "");
  b.add("translated_square_current", &g->translated_square_current, "");
  b.add("translated_hold_y", &g->translated_hold_y, "");
  b.add("translated_square_max", &g->translated_square_max, "");
  b.add("finger_roll_max_rise", &g->finger_roll_max_rise, "");
  b.add("roll_done_by_take", &g->roll_done_by_take, "");
  b.add("finger_roll_max_shift", &g->finger_roll_max_shift, "");
  b.add("finger_roll_current", &g->finger_roll_current, "");
  b.add("finger_roll_gain", &g->finger_roll_gain, "");
  b.add("finger_roll_rate", &g->finger_roll_rate, "");
  b.add("finger_roll_max_difference", &g->finger_roll_max_difference, "");
  b.add("finger_roll_stroke_s", &g->finger_roll_stroke_s, "");
  b.add("finger_roll_tol", &g->finger_roll_tol, "");
  b.add("finger_roll_min_stroke", &g->finger_roll_min_stroke, "");
  b.add("finger_roll_stall", &g->finger_roll_stall, "");
  b.add("finger_roll_pair_current", &g->finger_roll_pair_current, "");
  b.add("finger_roll_hold_current", &g->finger_roll_hold_current, "");
  b.add("finger_roll_release_speed", &g->finger_roll_release_speed, "");
  b.add("finger_roll_end_short", &g->finger_roll_end_short, "");
  b.add("z_sag_current", &g->z_sag_current, "");
  b.add("z_sag_hold_current", &g->z_sag_hold_current, "");
  b.add("z_sag_s", &g->z_sag_s, "");
  b.add("z_sag_open", &g->z_sag_open, "");
  b.add("z_sag_tol", &g->z_sag_tol, "");
  b.add("z_sag_floor", &g->z_sag_floor, "");
  b.add("z_sag_cycles", &g->z_sag_cycles, "");
  b.add("rest_angular_speed", &g->rest_angular_speed, "");
  b.add("rest_linear_speed", &g->rest_linear_speed, "");
  b.add("pose_timeout_s", &g->pose_timeout_s, "");
  b.add("drop_depth", &g->drop_depth, "");
  b.add("max_rotation", &g->max_rotation, "");
  b.add("max_translation", &g->max_translation, "");
  b.add("yaw_tol", &g->yaw_tol, "");
  b.add("yaw_from_hanging", &g->yaw_from_hanging, "");
  b.add("yaw_hang_tol", &g->yaw_hang_tol, "");
  b.add("yaw_hang_depth", &g->yaw_hang_depth, "");
  b.add("yaw_hang_max_tilt", &g->yaw_hang_max_tilt, "");
  b.add("pose_window", &g->pose_window, "");
}

GaitConfig load_gait_overrides(const std::string& path, const GaitConfig& base) {
  GaitConfig g = base;
  fg::ConfigBinder b;
  bind_gait(b, &g);
  b.load_file(path);
  return g;
}

nlohmann::json gait_to_json(const GaitConfig& base) {
  GaitConfig g = base;
  fg::ConfigBinder b;
  bind_gait(b, &g);
  return b.to_json();
}

}  // namespace fg::modes
