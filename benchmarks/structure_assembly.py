"""Benchmark: build, factor and solve the default track-bridge structure.

Prints the DOF count, the time to build the reduced system (assembly, reduction and the modal
solve for Rayleigh damping), the Newmark effective-stiffness factorisation, one solve, one
CSR mat-vec and the peak memory. Run: ``python benchmarks/structure_assembly.py [SCENARIO]``.
"""

from __future__ import annotations

import resource
import sys
import time

import numpy as np

from railbridge.params import load_scenario
from railbridge.solver.structural import StructuralNewmark
from railbridge.structure.model import build_structure


def main() -> None:
    scenario = load_scenario(sys.argv[1] if len(sys.argv) > 1 else None)
    t0 = time.perf_counter()
    structure = build_structure(scenario)
    t_build = time.perf_counter() - t0
    t0 = time.perf_counter()
    integ = StructuralNewmark(
        structure.mass, structure.damping, structure.stiffness, scenario.run.time_step_s
    )
    t_factor = time.perf_counter() - t0
    rhs = np.random.default_rng(0).standard_normal(structure.n_dofs)
    integ.solve(rhs)
    n_rep = 200
    t0 = time.perf_counter()
    for _ in range(n_rep):
        integ.solve(rhs)
    t_solve = (time.perf_counter() - t0) / n_rep
    t0 = time.perf_counter()
    for _ in range(n_rep):
        structure.stiffness @ rhs
    t_matvec = (time.perf_counter() - t0) / n_rep
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    full = structure.full
    print(f"DOFs: {full.dofmap.n_dofs} full, {structure.n_dofs} reduced")
    print(f"nnz K: {structure.stiffness.nnz}, K_eff factorisation: {integ.factor.name}")
    print(f"build (assembly + reduction + Rayleigh modes): {t_build:.3f} s")
    print(f"factorisation of K_eff (RCM + banded Cholesky): {t_factor:.3f} s")
    print(f"one solve: {t_solve * 1e3:.3f} ms")
    print(f"one CSR mat-vec: {t_matvec * 1e3:.3f} ms")
    print(f"peak memory (max RSS): {peak_mb:.0f} MB")


if __name__ == "__main__":
    main()
