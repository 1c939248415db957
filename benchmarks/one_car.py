"""Benchmark: the default run with one car (``train.n_cars = 1``).

Run: ``python benchmarks/one_car.py [--repeat N]``.
"""

from _run_case import main

if __name__ == "__main__":
    main("default run, one car", changes={"train": {"n_cars": 1}})
