"""The files a robot or a robotics lab loads: trajectories, joint angles, the arm's model."""
