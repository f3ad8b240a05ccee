"""Trajectories and datasets."""

from anmrehab.data.trajectory import Trajectory, read_csv, resample, validate_points, write_csv

__all__ = ["Trajectory", "read_csv", "resample", "validate_points", "write_csv"]
