"""Benchmark: one car's static axle loads as moving forces on the default bridge.

The default structure (slab track, 12,012 DOF) at the default time step; the cost is the
set-up (factorisation, Green's functions) and one structural solve per step.
Run: ``python benchmarks/one_car_moving_force.py [--repeat N]``.
"""

from _run_case import main

if __name__ == "__main__":
    main(
        "moving forces of one car, default bridge",
        changes={"train": {"n_cars": 1, "model": "moving_force"}},
    )
