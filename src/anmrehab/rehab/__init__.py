"""Rehabilitation analyses of the Toronto data: clustering healthy participants (Fig. 12) and
matching patients to healthy compensatory movements (Table 20, Fig. 13). See docs/trsp.md."""

from anmrehab.rehab.clustering import (
    ClusterResult,
    cluster_healthy,
    cluster_movement,
    cluster_trajectories,
    distance_matrix,
    plot_dendrogram,
    silhouette,
    trajectory_distance,
)
from anmrehab.rehab.matching import MatchResult, match_patients, nan_euclidean, plot_heatmap

__all__ = [
    "ClusterResult",
    "MatchResult",
    "cluster_healthy",
    "cluster_movement",
    "cluster_trajectories",
    "distance_matrix",
    "match_patients",
    "nan_euclidean",
    "plot_dendrogram",
    "plot_heatmap",
    "silhouette",
    "trajectory_distance",
]
