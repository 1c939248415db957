"""Expanding a study into cases: resolved scenarios and their hashes.

Every case of a study is a complete, validated scenario, resolved *before* anything runs so
that a bad value is reported at once and not after an hour of computing. A case's identity
is the sha256 of ``railbridge <version>``, a fingerprint of the computing source code and
its resolved scenario TOML text (:func:`railbridge.params.scenario_to_toml`): equal scenarios
share one result file, and a result from another package version — or from an editable
install whose physics changed without a version bump — is never reused.
"""

from __future__ import annotations

import hashlib
import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from railbridge import __version__
from railbridge.errors import InputError
from railbridge.fingerprint import code_fingerprint
from railbridge.params import load_scenario, scenario_from_dict, scenario_to_toml
from railbridge.params.scenario import Scenario
from railbridge.study.spec import _DAMAGE_CASE_RE, Scalar, StudySpec

__all__ = [
    "MAX_STUDY_CASES",
    "Case",
    "StudyPlan",
    "case_hash",
    "coordinate_name",
    "count_cases",
    "plan_from_base",
    "plan_study",
    "resolve_case",
]

#: Most cases a study may have. Planning resolves and hashes every case (≈ 1 ms each) and a
#: coupled run costs ≈ 30 s of a core, so 100,000 cases are ≈ 35 core-days already; a larger
#: grid is refused at once rather than planned for minutes.
MAX_STUDY_CASES = 100_000


@dataclass(frozen=True)
class Case:
    """One case of a study: its varied values, resolved scenario and identity."""

    index: int
    values: tuple[tuple[str, Scalar], ...]  # (path, value) of every varied path
    scenario: Scenario
    scenario_toml: str
    hash: str

    @property
    def label(self) -> str:
        """Short human label, e.g. ``damage_case=3 damage_rate=0.4``."""
        return " ".join(
            f"{coordinate_name(p)}={v:g}"
            if _is_number(v) and not isinstance(v, int)
            else f"{coordinate_name(p)}={v}"
            for p, v in self.values
        )


@dataclass(frozen=True)
class StudyPlan:
    """A study expanded into its cases (in grid order) and its base scenario."""

    spec: StudySpec
    base: Scenario
    cases: tuple[Case, ...]

    @property
    def unique_hashes(self) -> tuple[str, ...]:
        """Distinct case hashes in first-appearance order (what actually has to run)."""
        return tuple(dict.fromkeys(c.hash for c in self.cases))

    def case_for(self, digest: str) -> Case:
        """The first case with hash ``digest``."""
        return next(c for c in self.cases if c.hash == digest)


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def coordinate_name(path: str) -> str:
    """Name of the combined file's coordinate for a varied path.

    ``damage.case3.rate`` -> ``rate_case3``, ``damage.case3.span2.rate`` ->
    ``rate_case3_span2``, any other path: dots become underscores
    (``damage.rate`` -> ``damage_rate``, ``train.speed_km_per_h`` -> ``train_speed_km_per_h``).
    """
    m = _DAMAGE_CASE_RE.match(path)
    if m:
        return f"rate_case{m.group(1)}" + (f"_span{m.group(2)}" if m.group(2) else "")
    return path.replace(".", "_")


def case_hash(scenario_toml: str) -> str:
    """sha256 (hex) of the package version, the code fingerprint and the scenario text."""
    text = f"railbridge {__version__}\ncode {code_fingerprint()}\n{scenario_toml}"
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _set_path(data: dict[str, Any], path: str, value: Any) -> None:
    """Set ``path`` in the scenario ``data``; a number addresses an entry of an array of
    tables (``trains.1.meet_at_m``: the first ``[[trains]]`` entry), which must exist."""
    parts = path.split(".")
    node: Any = data
    for depth, part in enumerate(parts[:-1]):
        if isinstance(node, dict) and parts[depth + 1].isdigit():
            node = node.setdefault(part, [])
        elif isinstance(node, list):
            k = int(part)
            if not 1 <= k <= len(node):
                table = ".".join(parts[:depth])
                raise InputError(
                    f"'{path}': the base scenario has {len(node)} [[{table}]] entries; "
                    f"allowed: {table}.1 … {table}.{len(node)}"
                )
            node = node[k - 1]
        else:
            node = node.setdefault(part, {})
    node[parts[-1]] = value


def _damage_entries(overrides: Mapping[str, Scalar]) -> list[dict[str, Any]]:
    """The [[damage]] list from a case's damage keys; rate 0 means no entry.

    Sorted by (span, case) so that the same damage always gives the same scenario text.
    """
    rates: dict[tuple[int, int], float] = {}
    if "damage.case" in overrides:
        rates[(1, int(overrides["damage.case"]))] = float(overrides["damage.rate"])
    for path, value in overrides.items():
        m = _DAMAGE_CASE_RE.match(path)
        if not m:
            continue
        key = (int(m.group(2) or 1), int(m.group(1)))
        if key in rates and rates[key] != float(value):
            raise ValueError(
                f"damage case {key[1]} on span {key[0]} is set by both damage.case and {path}"
            )
        rates[key] = float(value)
    return [
        {"case": case, "rate": rate, "span": span}
        for (span, case), rate in sorted(rates.items())
        if rate > 0.0
    ]


def resolve_case(base: Scenario, overrides: Mapping[str, Scalar], *, source: str) -> Scenario:
    """The base scenario with ``overrides`` (dotted path -> value) applied and validated.

    Raises
    ------
    InputError
        A value the scenario schema refuses (one line naming ``source`` and the key).
    """
    data = base.model_dump(mode="json", exclude_none=True)
    for path, value in overrides.items():
        if not path.startswith("damage."):
            _set_path(data, path, value)
    if any(p.startswith("damage.") for p in overrides):
        try:
            data["damage"] = _damage_entries(overrides)
        except ValueError as exc:
            raise InputError(f"{source}: {exc}") from None
    return scenario_from_dict(data, source=source)


def count_cases(spec: StudySpec) -> int:
    """Number of cases of ``spec`` (the product of its axes' lengths), without planning."""
    return math.prod(len(axis[0][1]) for axis in spec.axes())


def plan_study(spec: StudySpec, *, source: str = "study") -> StudyPlan:
    """Expand ``spec`` into validated cases (grid over axes, zip within an axis).

    Raises
    ------
    InputError
        The base scenario or any case is invalid (one line naming the case), or the study
        has more than :data:`MAX_STUDY_CASES` cases.
    """
    n_cases = count_cases(spec)
    if n_cases > MAX_STUDY_CASES:
        lengths = " × ".join(str(len(axis[0][1])) for axis in spec.axes())
        raise InputError(
            f"{source}: the study has {n_cases:,} cases ({lengths}); allowed: at most "
            f"{MAX_STUDY_CASES:,} (≈ {MAX_STUDY_CASES * 30 / 86400:.0f} core-days of runs); "
            "split it into smaller studies"
        )
    return plan_from_base(spec, load_scenario(spec.base), source=source)


def plan_from_base(spec: StudySpec, base: Scenario, *, source: str = "study") -> StudyPlan:
    """Expand ``spec`` over an already loaded ``base`` scenario (``spec.base`` unused): the
    cases of :func:`plan_study`, for callers that hold the base in memory (an assessment's
    coupled runs)."""
    axes = spec.axes()
    cases = []
    for index, combo in enumerate(itertools.product(*(range(len(a[0][1])) for a in axes))):
        values = tuple(
            (path, vals[i]) for axis, i in zip(axes, combo, strict=True) for path, vals in axis
        )
        overrides = {**spec.base_overrides, **dict(values)}
        label = " ".join(f"{p}={v}" for p, v in values)
        scenario = resolve_case(base, overrides, source=f"{source} [case {label}]")
        text = scenario_to_toml(scenario)
        cases.append(Case(index, values, scenario, text, case_hash(text)))
    return StudyPlan(spec=spec, base=base, cases=tuple(cases))
