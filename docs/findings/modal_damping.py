"""Frequency and modal damping ratio of the first vertical girder mode, intact and damaged.

    python docs/findings/modal_damping.py

zeta = phi^T C phi / (2 omega phi^T M phi) with the undamped mode phi (classical-damping
estimate), for the loop law (default) and the linear law (no bearing damping), intact and
with z damage #3, #5, #7 at 80 %. Used in docs/findings.md.
"""

from __future__ import annotations

import numpy as np

from railbridge.fem import Dof, energy_fractions, lowest_modes
from railbridge.fem.parts import NodeKind
from railbridge.params import default_scenario, scenario_from_dict
from railbridge.structure.model import build_structure

_CASES = {"intact": [], "#3 80 %": [3], "#5 80 %": [5], "#7 80 %": [7]}


def first_vertical(data: dict) -> tuple[float, float]:
    """(f1 in Hz, modal damping ratio) of the first mode dominated by girder bending."""
    st = build_structure(scenario_from_dict(data))
    modes = lowest_modes(st.stiffness, st.mass, 8)
    girder_z = st.group_dofs(NodeKind.GIRDER, Dof.UZ)
    i = int(np.flatnonzero(energy_fractions(modes.shapes, st.mass, girder_z) > 0.5)[0])
    phi, w = modes.shapes[:, i], modes.angular_frequencies_rad_per_s[i]
    zeta = (phi @ (st.damping @ phi)) / (2.0 * w * (phi @ (st.mass @ phi)))
    return float(modes.frequencies_Hz[i]), float(zeta)


def main() -> None:
    base = default_scenario().model_dump(mode="json", exclude_none=True)
    for law in ("loop", "linear"):
        for label, cases in _CASES.items():
            data = dict(base)
            data["bearings"] = {**base["bearings"], "law": law}
            data["damage"] = [{"case": c, "rate": 0.8} for c in cases]
            f1, zeta = first_vertical(data)
            print(f"{law:6s} {label:8s} f1 = {f1:.3f} Hz  zeta1 = {100 * zeta:.2f} %")


if __name__ == "__main__":
    main()
