# SYNTHETIC DATA: a synthetic stand-in for the TRSP recordings (seed 0, profile full, generator_version 1); these results say nothing about real people; the patient's range of motion less its margin, and the plan's speed, acceleration and jerk limits (rad, rad/s, rad/s^2, rad/s^3)
joint_limits:
  shrug: {has_position_limits: true, min_position: -0.087266463, max_position: 0.610865238, has_velocity_limits: true,
    max_velocity: 0.523598776, has_acceleration_limits: true, max_acceleration: 1.047197551, has_jerk_limits: true,
    max_jerk: 6.981317008, has_effort_limits: false, max_effort: 0.0}
  swing: {has_position_limits: true, min_position: -0.436332313, max_position: 1.483529864, has_velocity_limits: true,
    max_velocity: 0.523598776, has_acceleration_limits: true, max_acceleration: 1.047197551, has_jerk_limits: true,
    max_jerk: 6.981317008, has_effort_limits: false, max_effort: 0.0}
  side_lift: {has_position_limits: true, min_position: -0.087266463, max_position: 1.483529864, has_velocity_limits: true,
    max_velocity: 0.523598776, has_acceleration_limits: true, max_acceleration: 1.047197551, has_jerk_limits: true,
    max_jerk: 6.981317008, has_effort_limits: false, max_effort: 0.0}
  up_lift: {has_position_limits: true, min_position: -0.436332313, max_position: 1.483529864, has_velocity_limits: true,
    max_velocity: 0.523598776, has_acceleration_limits: true, max_acceleration: 1.047197551, has_jerk_limits: true,
    max_jerk: 6.981317008, has_effort_limits: false, max_effort: 0.0}
  elbow: {has_position_limits: true, min_position: 0.087266463, max_position: 2.35619449, has_velocity_limits: true,
    max_velocity: 0.523598776, has_acceleration_limits: true, max_acceleration: 1.047197551, has_jerk_limits: true,
    max_jerk: 6.981317008, has_effort_limits: false, max_effort: 0.0}
  wrist: {has_position_limits: true, min_position: -1.221730476, max_position: 1.396263402, has_velocity_limits: true,
    max_velocity: 0.523598776, has_acceleration_limits: true, max_acceleration: 1.047197551, has_jerk_limits: true,
    max_jerk: 6.981317008, has_effort_limits: false, max_effort: 0.0}
  fingers: {has_position_limits: true, min_position: 0.0, max_position: 1.570796327, has_velocity_limits: true,
    max_velocity: 0.523598776, has_acceleration_limits: true, max_acceleration: 1.047197551, has_jerk_limits: true,
    max_jerk: 6.981317008, has_effort_limits: false, max_effort: 0.0}
