"""The Artificial World reproduction (Tables 3–11), one module per experiment:

- :mod:`.movements`: the movements by name and the arm tasks they make;
- :mod:`.perpetual`: Table 3, every movement learned from scratch;
- :mod:`.adaptive` (and :mod:`.adaptive_figures`): Tables 4–7, chains from 4 to 3, 2 and 1 DOF;
- :mod:`.transfer`: Table 8, with against without transfer learning;
- :mod:`.cross_task`: Tables 9–11, switching to a same-DOF movement;
- :mod:`.reproduce`: the plan, the report and :func:`~.reproduce.reproduce_world`
  (``anmrehab reproduce world``).

(This package imports none of its modules.)
"""
