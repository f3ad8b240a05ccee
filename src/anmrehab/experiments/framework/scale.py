"""Named scales and their registry: one way to say how long every experiment runs.

A suite declares its scale as a frozen dataclass deriving from :class:`Scale` (its own cycle
counts beside ``name``, ``description``, ``overrides`` and ``default_seeds``, and the class
attribute ``suite``). One :class:`ScaleRegistry` holds every suite's scales
(:data:`anmrehab.experiments.scales.SCALES`); it finds one by suite and name and suggests the
closest name for a typo. :meth:`Scale.params` is the code's current ANM defaults (the
experiment's base configuration) with the scale's overrides; :meth:`Scale.to_dict` is what a
run folder records.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import fields
from typing import ClassVar

from anmrehab.anm import ANMParams
from anmrehab.errors import OptionError

__all__ = ["Scale", "ScaleRegistry", "SuiteScales", "reduced_anm"]


def reduced_anm(neurons_per_subnet: int) -> tuple[tuple[str, object], ...]:
    """The overrides of a smoke scale: a reduced ANM for tests (4 subnets of
    ``neurons_per_subnet`` neurons, 4 high-level neurons, blocks of 4 cycles)."""
    return (
        ("n_subnets", 4),
        ("neurons_per_subnet", neurons_per_subnet),
        ("n_high_level", 4),
        ("block", 4),
    )


def _plain(value):
    """A value as JSON would read it back: tuples as lists, objects by their ``to_dict``."""
    if hasattr(value, "to_dict"):
        return value.to_dict()
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    return value


class Scale:
    """What every scale has; subclasses are frozen dataclasses with these fields:

    ``name``, ``description``, ``overrides`` (``(field, value)`` pairs of
    :class:`~anmrehab.anm.ANMParams`; none at quick and paper scale) and ``default_seeds``
    (the seeds when ``--seeds`` is not given).
    """

    #: The suite a scale belongs to ("world", "toronto", "compare").
    suite: ClassVar[str] = ""
    name: str
    description: str
    overrides: tuple[tuple[str, object], ...]
    default_seeds: int
    #: Derived figures :meth:`to_dict` records beside the fields (names of properties).
    recorded_properties: tuple[str, ...] = ()

    def base_params(self) -> ANMParams:
        """The experiment's configuration before the overrides (the code's defaults)."""
        return ANMParams()

    def params(self) -> ANMParams:
        """The ANM parameters: :meth:`base_params` with this scale's overrides."""
        return self.base_params().replace(**dict(self.overrides))

    def to_dict(self) -> dict:
        out = {}
        for f in fields(self):
            value = getattr(self, f.name)
            out[f.name] = dict(value) if f.name == "overrides" else _plain(value)
        for name in self.recorded_properties:
            out[name] = getattr(self, name)
        return out


class SuiteScales(Mapping):
    """One suite's scales by name (a read-only mapping); :meth:`get_scale` explains an
    unknown name."""

    def __init__(self, suite: str, scales: Iterable[Scale]):
        self.suite = suite
        self._scales = {s.name: s for s in scales}

    def __getitem__(self, name: str) -> Scale:
        return self._scales[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._scales)

    def __len__(self) -> int:
        return len(self._scales)

    def get_scale(self, name: str | Scale) -> Scale:
        """The scale called ``name`` (a scale of this suite is returned as it is), or
        :class:`OptionError` naming the closest one."""
        if isinstance(name, Scale):
            if name.suite != self.suite:
                raise OptionError(f"a {name.suite} scale is no scale of the {self.suite} suite")
            return name
        try:
            return self._scales[name]
        except KeyError:
            close = difflib.get_close_matches(str(name), list(self._scales), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise OptionError(
                f"--scale {name!r}: unknown scale{hint} (choose from {', '.join(self._scales)})"
            ) from None


class ScaleRegistry:
    """Every suite's scales: ``registry.suite("world")`` is that suite's
    :class:`SuiteScales`, ``registry.get_scale("world", "quick")`` one scale."""

    def __init__(self, scales: Iterable[Scale]):
        by_suite: dict[str, list[Scale]] = {}
        for sc in scales:
            if not sc.suite:
                raise ValueError(f"scale {sc.name!r}: its class names no suite")
            by_suite.setdefault(sc.suite, []).append(sc)
        self._suites = {name: SuiteScales(name, scs) for name, scs in by_suite.items()}
        for name, suite in self._suites.items():
            if len(suite) != len(by_suite[name]):
                raise ValueError(f"the {name} suite names a scale twice")

    @property
    def suites(self) -> tuple[str, ...]:
        return tuple(self._suites)

    def suite(self, suite: str) -> SuiteScales:
        """The scales of ``suite`` (:class:`KeyError` for a suite that has none)."""
        return self._suites[suite]

    def get_scale(self, suite: str, name: str | Scale) -> Scale:
        """Scale ``name`` of ``suite`` (see :meth:`SuiteScales.get_scale`)."""
        return self._suites[suite].get_scale(name)
