"""How much memory the learner's arrays take, estimated from the parameters alone.

:func:`memory_estimate` adds up the arrays :class:`~anmrehab.anm.evolution.ANM` holds and
makes for a task with ``n_input`` input points and ``n_out`` output samples, so that a run
too large for the machine is refused before any array is made. Per part:

- ``genomes``: every subnet's neurons (S × M neurons of G × G sites, 6 bytes a site: type,
  two MAP flags, readin line, readout), the elite and a copy made while mutating;
- ``spike cache``: one spike train per neuron (S × M × T bytes, T = ``window(n_input)``
  steps), the elite's and a copy;
- ``decoding``: the decoder's per-call buffers (16 bytes per neuron-step of the elite) and
  its outputs;
- ``automaton``: one neuron's simulation scratch (about 100 bytes a site);
- ``mutation``: the uniforms of one cycle (8 bytes × 5 per neuron) and the flags;
- ``masks``: the high-level neurons' masks.

The figure is a lower bound of the process's size (the interpreter and libraries come on
top); its purpose is to catch parameters that are off by orders of magnitude.
"""

from __future__ import annotations

from anmrehab.anm.mutation import UNIFORMS_PER_NEURON
from anmrehab.anm.params import ANMParams

__all__ = ["memory_estimate"]


def memory_estimate(params: ANMParams, n_input: int, n_out: int) -> dict[str, int]:
    """Bytes per part (see the module docstring) for a task of ``n_input`` input points and
    ``n_out`` output samples; ``sum(...values())`` is the total."""
    s, m = int(params.n_subnets), int(params.neurons_per_subnet)
    sites = int(params.grid) ** 2
    steps = int(params.window(int(n_input)))
    slots = max(int(d) for d in params.delays) + 1
    return {
        "genomes": 6 * sites * m * (s + 2),
        "spike cache": m * steps * (s + 2),
        "decoding": 16 * m * steps + 8 * int(n_out) * (4 + int(params.n_controls)),
        "automaton": sites * (9 * 8 + 3 + slots * 9) + 8 * 3 * int(n_input),
        "mutation": s * m * (8 * UNIFORMS_PER_NEURON + 1),
        "masks": int(params.n_high_level) * m * 2,
    }
