"""Score the identification on the blind measurements (issue 17): the confusion table of
docs/identify.md, per sensor set.

    python docs/identify/blind_test.py tests/data/identify/blind      # Markdown to stdout
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from railbridge.identify.api import design_channels, hypothesis_table, identify
from railbridge.identify.design import sensor_map
from railbridge.identify.measurement import read_measurement
from railbridge.identify.quasistatic import passage_of
from railbridge.params.loading import default_scenario

VERT = "bridge_midspan_vertical_acceleration[1]"
LAT = "bridge_midspan_lateral_acceleration[1]"
FX = "bearing_force[span1.fixed.x]"
DISP = "bridge_midspan_vertical_displacement[1]"
LOADED_Z = ("bearing_deformation[span1.fixed.z]", "bearing_deformation[span1.x_sliding.z]")
FAR_Z = ("bearing_deformation[span1.y_sliding.z]", "bearing_deformation[span1.xy_sliding.z]")
#: The sensor sets scored: what an owner might install. The fixed bearing's x force is a
#: force channel, so from the third set on the quasi-static features count too.
SENSOR_SETS = {
    "mid-span vertical": (VERT,),
    "mid-span vertical + lateral": (VERT, LAT),
    "mid-span vertical + lateral + fixed bearing x force": (VERT, LAT, FX),
    "the three + mid-span vertical displacement": (VERT, LAT, FX, DISP),
    "the three + loaded-side z bearing deformations": (VERT, LAT, FX, *LOADED_Z),
    "the three + all four z bearing deformations": (VERT, LAT, FX, *LOADED_Z, *FAR_Z),
}


def design_map(labels: tuple[str, ...], n_cars: int = 1):
    """The sensor set's identifiability map, made without any measurement (the modal part
    with equal signal-to-noise on every channel, the quasi-static part for the blind
    passages' train, as their train_n_cars says, at 5 % noise)."""
    table = hypothesis_table(default_scenario(), None)
    passage = passage_of(table.basis.scenario, 0.0, None, n_cars)
    return sensor_map(table, design_channels(list(labels)), passage=passage)


def expected(dmap, case: int, rate: float) -> str:
    """What the map says of a true (case, rate): identified, ≈ others, or not detected."""
    if case == 0:
        return "intact"
    ci, ri = dmap.cases.index(case), dmap.rates.index(rate)
    if not dmap.detected[ci, ri]:
        return "not detected"
    others = dmap.confused[ci][ri]
    return "≈ " + ", ".join(f"#{c}" for c in others) if others else "identified"


def score(folder: Path, labels: tuple[str, ...]) -> list[dict]:
    """One row per measurement: the truth, the map's expectation, the verdict and whether it
    is a success. An intact bridge must be reported intact. A damage must be reported with
    the truth in the case set and the rate's interval holding the truth — one case where the
    map says identified, a set where it says not identifiable; where the map says *not
    detected*, a verdict of intact is what it promised (counted apart, not as a success)."""
    truth = json.loads((folder / "truth.json").read_text(encoding="utf-8"))
    scenario = default_scenario()
    n_cars = read_measurement(folder / f"{min(truth)}.nc").n_cars or scenario.train.n_cars
    dmap = design_map(labels, n_cars)
    rows = []
    for name, true in sorted(truth.items()):
        m = read_measurement(folder / f"{name}.nc").select(labels)
        v = identify(m, scenario).verdict
        case, rate = true["case"], true["rate"]
        exp = expected(dmap, case, rate)
        lo, hi = v.rate_interval
        found = (not v.intact) and case in v.cases and lo <= rate <= hi
        if case == 0:
            outcome = "yes" if v.intact else "**false alarm**"
        elif found and (exp != "identified" or len(v.cases) == 1):
            outcome = "yes"
        elif exp == "not detected" and v.intact:
            outcome = "as the map says"
        else:
            outcome = "**no**"
        rows.append({"name": name, **true, "expected": exp, "verdict": v, "outcome": outcome})
    return rows


def _reported(v) -> str:
    if v.intact:
        return f"intact (P {v.p_intact:.2f})"
    cases = " or ".join(f"#{c}" for c in v.cases)
    lo, hi = v.rate_interval
    return f"{cases}, {v.rate_map:.0%} [{lo:.0%}, {hi:.0%}]"


def markdown(folder: Path) -> str:
    out = []
    for set_name, labels in SENSOR_SETS.items():
        rows = score(folder, labels)
        n_ok = sum(r["outcome"] == "yes" for r in rows)
        n_map = sum(r["outcome"] == "as the map says" for r in rows)
        damaged = [r for r in rows if r["case"] != 0]
        alone = sum(r["verdict"].cases == (r["case"],) for r in damaged)
        out += [
            f"### {set_name}: {n_ok} of {len(rows)} found, {n_map} not detected as the map "
            f"says, the damaged bearing named alone in {alone} of {len(damaged)}",
            "",
            "| truth | map | reported | success |",
            "|---|---|---|---|",
        ]
        for r in rows:
            truth = "intact" if r["case"] == 0 else f"#{r['case']} at {r['rate']:.0%}"
            out.append(
                f"| {truth} | {r['expected']} | {_reported(r['verdict'])} | {r['outcome']} |"
            )
        out.append("")
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", type=Path)
    print(markdown(ap.parse_args().folder))


if __name__ == "__main__":
    main()
