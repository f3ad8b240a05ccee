"""A synthetic stand-in for the TRSP dataset, in the real layout and plainly marked synthetic.

The real recordings cannot be downloaded here, so ``anmrehab trsp synth`` writes::

    DIR/SYNTHETIC.json        seed, profile, generator version, the latent styles, a statement
    DIR/demographics.csv      invented age/sex/affected side/FMA-UE; not real people
    DIR/data_new/<SUBJ>/<TASK>/Joint_Positions.csv, Labels.csv

The model (:class:`SynthParams` holds every number, and docs/trsp.md its generated table):

* A seated person, whole Kinect v2 skeleton of 25 joints, built in a body frame (origin at
  SpineBase, X to the person's right, Y up, Z forward) and seen by a camera 2.3–2.7 m in front
  (camera space: x to the sensor's left = the person's right, y up, z = depth).
* Each trial is 5 repetitions recorded continuously with short rests. The hand follows a
  minimum-jerk reach out and back (Flash & Hogan 1985) with a personal reach length, path
  curvature, lift and velocity skew; the elbow comes from two-link inverse kinematics.
* Every healthy participant belongs to one of 4 latent *styles* (written to SYNTHETIC.json),
  so clustering has structure to find. Patients reach less and more slowly on their affected
  side, with tremor and natural compensation.
* Compensations: LnFwr leans the upper trunk 0.08–0.20 m forward during the outward phase,
  TrRot turns the trunk 10–25°, ShElev lifts the moving shoulder 3–6 cm; frame labels follow.
* Kinect-like jitter 5–15 mm (slightly correlated frame to frame) with rare spikes.

Everything is drawn from the seed through ``SeedSequence(seed, spawn_key=...)`` keyed by what is
drawn (study, styles, subject, trial), so a trial does not depend on the order of generation,
and the same seed writes byte-identical files.

One module per idea: :mod:`.params` (the constants), :mod:`.cohort` (who has which trials),
:mod:`.people` (styles, bodies, the camera, the random streams), :mod:`.timeline` (the
repetitions in time), :mod:`.body` (the hand's path and the skeleton), :mod:`.sensor` (the
camera transform and the noise), :mod:`.trials` (one trial in memory) and :mod:`.write`
(the tree on disk); :mod:`.cache` keeps the dataset it makes, read back, in the user's cache
folder (:func:`synthetic_dataset`), for the commands that learn on it.
"""

from anmrehab.data.trsp.synth.cache import synthetic_dataset
from anmrehab.data.trsp.synth.cohort import PROFILES, plan
from anmrehab.data.trsp.synth.params import PARAMS, SynthParams, synth_params_markdown
from anmrehab.data.trsp.synth.trials import SynthTrial, generate, synth_trial
from anmrehab.data.trsp.synth.write import GENERATOR_VERSION, STATEMENT, write_synthetic

__all__ = [
    "GENERATOR_VERSION",
    "PARAMS",
    "PROFILES",
    "STATEMENT",
    "SynthParams",
    "SynthTrial",
    "generate",
    "plan",
    "synth_params_markdown",
    "synth_trial",
    "synthetic_dataset",
    "write_synthetic",
]
