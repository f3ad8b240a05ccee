"""``docs/parameters.md``, generated from the schema (``python scripts/write_parameters_doc.py``;
a test keeps the file in step with the code): the ANM's parameters, every learner's options,
the command line's bounds, the environment variables and the files read back.
"""

from __future__ import annotations

import dataclasses
import typing

from tabulate import tabulate

from anmrehab.anm.params import MIN_NEURON_CHANCE, ANMParams
from anmrehab.baselines import REGISTRY
from anmrehab.plan.request.limits import JointLimitsFile, LimitsFile, WorkspaceFile
from anmrehab.plan.request.schema import UNITS
from anmrehab.plan.request.settings import PlanRequest, RecordingsSource, TRSPSource
from anmrehab.schema.base import allowed, field_types, is_validated
from anmrehab.schema.env import VARIABLES
from anmrehab.schema.files import Manifest, RunJson, RunRecord, StageRecord, SyntheticMarker
from anmrehab.schema.limits import LIMITS, LONG_WORK_H

__all__ = ["params_markdown"]


def _shown(v) -> str:
    if isinstance(v, bool) or v is None:
        return {True: "true", False: "false", None: "None"}[v]
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, str):
        return repr(v)
    if isinstance(v, tuple):
        return "[" + ", ".join(_shown(x) for x in v) + "]"
    if dataclasses.is_dataclass(v):
        return f"{type(v).__name__}()"
    return str(v)


def _default(f: dataclasses.Field):
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return None


def _table(rows, headers) -> str:
    return tabulate(rows, headers=headers, tablefmt="github", disable_numparse=True)


def _anm() -> list[str]:
    types_ = field_types(ANMParams)
    rows = [
        [
            f"`{f.name}`",
            f"`{_shown(f.default)}`",
            allowed(types_[f.name]),
            f.metadata["source"],
            f.metadata["doc"],
        ]
        for f in dataclasses.fields(ANMParams)
    ]
    return [
        "## ANM parameters (`ANMParams`, `--set NAME=VALUE`)",
        "",
        "Source: **paper** = Chen & Cheng 2024 states it; **lit** = the authors' earlier ANM "
        "papers; **default** = the paper is silent and this is our choice (see "
        "`docs/deviations.md`). `anmrehab learn --set NAME=VALUE` reads VALUE as JSON by the "
        "field's type, strictly (`1.9` is not a whole number, `maybe` not a boolean); a text "
        "field takes the word itself (`decode=time`), a list may be written without brackets "
        "(`delays=3,2,1`).",
        "",
        _table(rows, ["parameter", "default", "allowed", "source", "meaning"]),
        "",
        "Rules between fields: `n_readin` and `n_readout` are at most `grid`² (the sites); "
        "`p_empty` leaves a random neuron enough non-empty sites for its enzymes with a "
        f"chance of at least {MIN_NEURON_CHANCE:g} a draw (so that a population is drawn in "
        "reasonable time).",
    ]


def _learners() -> list[str]:
    rows = []
    for name, record in REGISTRY.items():
        cls = record.factory
        if not is_validated(cls):
            rows.append([f"`{name}`", "—", "", "", "no options"])
            continue
        types_ = field_types(cls)
        for f in dataclasses.fields(cls):
            rows.append(
                [
                    f"`{name}`",
                    f"`{f.name}`",
                    f"`{_shown(_default(f))}`",
                    allowed(types_[f.name]) + (" (above)" if f.name == "params" else ""),
                    f.metadata.get("doc", ""),
                ]
            )
    return [
        "## Learners' options (`anmrehab.baselines`)",
        "",
        _table(rows, ["learner", "option", "default", "allowed", "meaning"]),
    ]


def _plan() -> list[str]:
    rows = []
    for cls in (PlanRequest, TRSPSource, RecordingsSource):
        types_ = field_types(cls)
        for f in dataclasses.fields(cls):
            title = f.metadata.get("title")
            rows.append(
                [
                    f"`{cls.__name__}.{f.name}`",
                    f"`{title}`" if title else "—",
                    f"`{_shown(_default(f))}`" if _default(f) is not None or
                    f.default is None else "required",
                    allowed(types_[f.name]),
                    f.metadata.get("doc", ""),
                ]
            )  # fmt: skip
    keys = []
    for prefix, model in (("", LimitsFile), ("joints.NAME.", JointLimitsFile),
                          ("workspace.", WorkspaceFile)):  # fmt: skip
        hints = typing.get_type_hints(model, include_extras=True)
        for name in model.model_fields:
            if model is LimitsFile and name in ("joints", "workspace"):
                continue
            unit = UNITS.get(name, "")
            keys.append([f"`{prefix}{name}`", allowed(hints[name]), unit])
    return [
        "## A plan's settings (`anmrehab plan`, `PlanRequest`)",
        "",
        "Every setting of a plan, validated once and recorded in `plan.json` "
        "(`docs/plan.md`); a field with an option is refused naming that option.",
        "",
        _table(rows, ["field", "option", "default", "allowed", "meaning"]),
        "",
        "### The limits file (`--limits FILE`, TOML, YAML or JSON) and its options",
        "",
        "Every key optional; a number is in the unit below, or a string carries its own unit "
        '(`"0.5 rad/s"`, `"12 cm"`). The options `--max-speed`, `--max-acceleration`, '
        "`--max-jerk`, `--rom-margin`, `--tolerance`, `--rom NAME=LO:HI` and "
        "`--workspace AXIS=LO:HI` set the same keys. A file nesting deeper than its tables, or "
        "holding a number of thousands of digits, is refused as malformed.",
        "",
        _table(keys, ["key", "allowed", "unit"]),
    ]


def _limits() -> list[str]:
    rows = [[f"`{opt}`", f"{lim.lo:,}", f"{lim.hi:,}", lim.why] for opt, lim in LIMITS.items()]
    return [
        "## Command-line bounds",
        "",
        "Every count, size and seed of the command line has bounds (click's own types); a "
        "value outside them is refused in one line before any work.",
        "",
        _table(rows, ["option", "least", "most", "what it counts"]),
        "",
        f"Work estimated to take more than {LONG_WORK_H:g} hour (`learn` measures its first "
        "cycles; a reproduction or comparison measures one run's first cycles or evaluations) is "
        "refused, with the estimate, unless `--yes` is given.",
    ]


def _env() -> list[str]:
    rows = [
        [f"`{v.name}`", allowed(v.annotation) if v.annotation is not str else "see meaning",
         v.fallback, v.meaning]
        for v in VARIABLES.values()
    ]  # fmt: skip
    return [
        "## Environment variables",
        "",
        "A value that does not fit is reported in one line (`anmrehab: warning: …`) and the "
        "fallback is used; numba's and matplotlib's variables are checked before either is "
        "imported.",
        "",
        _table(rows, ["variable", "allowed", "unset or not fitting", "meaning"]),
    ]


def _model_rows(model) -> list[list[str]]:
    hints = typing.get_type_hints(model, include_extras=True)
    rows = []
    for name, info in model.model_fields.items():
        default = info.get_default(call_default_factory=True)
        required = "yes" if info.is_required() else f"no (`{_shown(default)}`)"
        rows.append([f"`{name}`", allowed(hints[name]), required])
    return rows


def _files() -> list[str]:
    out = [
        "## Files read back",
        "",
        "Each file the project wrote and reads again is checked field by field before use "
        "(fields a later version adds are kept); a file that does not fit is refused in one "
        "line naming the first problem (a finished-run record that does not fit is run again).",
    ]
    for title, model in (
        ("`run.json` (a learning run)", RunJson),
        ("`manifest.json` (a reproduction's folder)", Manifest),
        ("`runs/**/*.json` (a finished run)", RunRecord),
        ("each stage of a finished run", StageRecord),
        ("`SYNTHETIC.json` (the synthetic TRSP stand-in)", SyntheticMarker),
    ):
        out += [
            "",
            f"### {title}",
            "",
            _table(_model_rows(model), ["field", "allowed", "required"]),
        ]
    return out


def params_markdown() -> str:
    """The Markdown of ``docs/parameters.md``."""
    lines = [
        "# Parameters, options and limits",
        "",
        "Generated from the schema (`anmrehab.schema`, `anmrehab.anm.params.ANMParams`) by "
        "`python scripts/write_parameters_doc.py`; a test keeps this file in step with the "
        "code. Every value has a type and bounds, checked strictly (nothing is rounded or "
        "coerced); a value that does not fit is refused with one line saying what is wrong.",
        "",
        *_anm(),
        "",
        *_learners(),
        "",
        *_plan(),
        "",
        *_limits(),
        "",
        *_env(),
        "",
        *_files(),
        "",
    ]
    return "\n".join(lines)
