"""A progressive rehabilitation plan for one patient (paper §4.2.2–4.2.3; docs/plan.md).

The sub-packages follow the data: ``request`` (the settings and the safety limits),
``source`` (the patient's and the healthy recordings, the match), ``learn`` (the stages, by
any registered learner), ``robot`` (inverse kinematics, limits, timing, replay), ``model``
(the plan and its stages), ``export`` (the files a robot or a lab loads) and ``views`` (what
people read). ``make`` runs them in order, ``write`` writes a plan's folder.
"""
