"""Score the identification on the blind measurements (issue 17): the confusion table of
docs/identify.md, per sensor set.

    python docs/identify/blind_test.py tests/data/identify/blind      # Markdown to stdout
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from railbridge.identify.api import identify
from railbridge.identify.measurement import read_measurement
from railbridge.params.loading import default_scenario

VERT = "bridge_midspan_vertical_acceleration[1]"
LAT = "bridge_midspan_lateral_acceleration[1]"
FX = "bearing_force[span1.fixed.x]"
#: The sensor sets scored: what an owner might install.
SENSOR_SETS = {
    "mid-span vertical": (VERT,),
    "mid-span vertical + lateral": (VERT, LAT),
    "mid-span vertical + lateral + fixed bearing x force": (VERT, LAT, FX),
}


def score(folder: Path, labels: tuple[str, ...]) -> list[dict]:
    """One row per measurement: the truth, the verdict and whether it is a success (the
    truth in the reported set, or intact as intact; the rate's interval holds the truth)."""
    truth = json.loads((folder / "truth.json").read_text(encoding="utf-8"))
    scenario = default_scenario()
    rows = []
    for name, true in sorted(truth.items()):
        m = read_measurement(folder / f"{name}.nc").select(labels)
        v = identify(m, scenario).verdict
        case, rate = true["case"], true["rate"]
        if case == 0:
            ok = v.intact
        else:
            lo, hi = v.rate_interval
            ok = (not v.intact) and case in v.cases and lo <= rate <= hi
        rows.append({"name": name, **true, "verdict": v, "success": ok})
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
        n_ok = sum(r["success"] for r in rows)
        out += [f"### {set_name}: {n_ok} of {len(rows)}", ""]
        out += ["| truth | reported | success |", "|---|---|---|"]
        for r in rows:
            truth = "intact" if r["case"] == 0 else f"#{r['case']} at {r['rate']:.0%}"
            out.append(
                f"| {truth} | {_reported(r['verdict'])} | {'yes' if r['success'] else '**no**'} |"
            )
        out.append("")
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", type=Path)
    print(markdown(ap.parse_args().folder))


if __name__ == "__main__":
    main()
