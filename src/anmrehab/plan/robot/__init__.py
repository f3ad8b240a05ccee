"""The robot's side of a plan: into the arm's frame, inverse kinematics, timing, replay."""
