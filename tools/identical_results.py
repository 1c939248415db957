"""Run a fixed set of cases and compare their outputs with an earlier set (issue 26).

A refactor that must not change any number runs this before and after::

    python tools/identical_results.py make /tmp/before     # on the old commit
    python tools/identical_results.py make /tmp/after      # on the new one
    python tools/identical_results.py compare /tmp/before /tmp/after

``roundtrip DIR`` makes the ``assess_default`` case again with the bearing damping's speed
sent through the km/h round trip that issue 26 removed (v → v·3.6 km/h → /3.6): compared
with a set made before issue 26, it is identical, which shows that round trip to be the only
change of the assessment's numbers.

``make`` runs each case through the command line, as a user would, into its own folder.
``compare`` opens every NetCDF file of both sets and requires ``xarray.Dataset.identical``
(values, coordinates, attributes; only ``railbridge_version`` is left out, it names the
code) and equal JSON; it prints one line per file and exits 1 on any difference. Cached
cases of an assessment (``cases/<hash>.nc``) are named by a hash of the code, so they are
matched by their ``train`` attribute instead of their name.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

#: name -> (scenario TOML text or None for the built-in case, command after "railbridge")
CASES: dict[str, tuple[str | None, list[str]]] = {
    "default": (None, ["run", "-o", "{out}/result.nc", "--quiet"]),
    "ballasted_one_car_d3_40": (
        '[train]\nn_cars = 1\n[track]\nmodel = "ballasted"\n'
        "[[damage]]\ncase = 3\nrate = 0.4\nspan = 1\n",
        ["run", "{scenario}", "-o", "{out}/result.nc", "--quiet"],
    ),
    "two_span_no_track": (
        '[bridge]\nn_spans = 2\n[track]\nmodel = "none"\n[train]\nn_cars = 2\n',
        ["run", "{scenario}", "-o", "{out}/result.nc", "--quiet"],
    ),
    "sprung_mass": (
        '[train]\nmodel = "sprung_mass"\nvehicle = "yang_yau_1997"\nn_cars = 2\n',
        ["run", "{scenario}", "-o", "{out}/result.nc", "--quiet"],
    ),
    "hslm_a1_moving_force": (
        '[train]\nmodel = "moving_force"\nvehicle = "hslm_a1"\n[track]\nmodel = "none"\n',
        ["run", "{scenario}", "-o", "{out}/result.nc", "--quiet"],
    ),
    "assess_default": (
        None,
        ["assess", "-o", "{out}/assessment", "--trains", "hslm_a1,hslm_a4", "--quiet"],
    ),
    "identify_committed": (
        None,
        [
            "identify",
            "tests/data/identify/case3_rate80.nc",
            "--out-dir",
            "{out}/identification",
        ],
    ),
}

#: Attributes that name the code, not the numbers: the version, and the cache hash of an
#: assessment case (it includes the code fingerprint).
_IGNORED_ATTRS = ("railbridge_version", "assess_case_hash")


def make(root: Path) -> None:
    root.mkdir(parents=True, exist_ok=True)
    for name, (toml, args) in CASES.items():
        out = root / name
        if (out / "stdout.txt").exists():  # made by an earlier call: kept
            continue
        out.mkdir(exist_ok=True)
        scenario = out / "scenario.toml"
        if toml is not None:
            scenario.write_text("schema_version = 1\n" + toml, encoding="utf-8")
        cmd = ["railbridge"] + [a.format(out=out, scenario=scenario) for a in args]
        t0 = time.perf_counter()
        done = subprocess.run(cmd, capture_output=True, text=True, check=False)
        (out / "stdout.txt").write_text(done.stdout, encoding="utf-8")
        print(f"{name}: exit {done.returncode}, {time.perf_counter() - t0:.1f} s", flush=True)
        if done.returncode != 0:
            (out / "stdout.txt").unlink()
            print(done.stderr, file=sys.stderr)
            raise SystemExit(1)


def _nc_identical(a: Path, b: Path) -> str | None:
    import xarray as xr

    with xr.open_dataset(a) as da, xr.open_dataset(b) as db:
        for ds in (da, db):
            for key in _IGNORED_ATTRS:
                ds.attrs.pop(key, None)
        if da.identical(db):
            return None
        diff = [n for n in set(da.variables) | set(db.variables) if n not in da or n not in db]
        diff += [
            n
            for n in set(da.variables) & set(db.variables)
            if not da[n].variable.identical(db[n].variable)
        ]
        attrs = sorted(
            k for k in set(da.attrs) | set(db.attrs) if da.attrs.get(k) != db.attrs.get(k)
        )
        return f"differs: variables {sorted(diff)[:8]}, attrs {attrs[:8]}"


def _by_train(folder: Path) -> dict[str, Path]:
    """Cached case files of a folder by their ``train`` attribute."""
    import xarray as xr

    out = {}
    for path in sorted(folder.glob("*.nc")):
        with xr.open_dataset(path) as ds:
            out[str(ds.attrs.get("train"))] = path
    return out


def _counterpart(before: Path, after: Path, rel: Path) -> Path:
    if rel.parent.name != "cases":
        return after / rel
    wanted = {v: k for k, v in _by_train(before / rel.parent).items()}[before / rel]
    return _by_train(after / rel.parent).get(wanted, after / rel)


def compare(before: Path, after: Path) -> int:
    bad = 0
    files = sorted(p.relative_to(before) for p in before.rglob("*") if p.suffix in (".nc", ".json"))
    for rel in files:
        a, b = before / rel, _counterpart(before, after, rel)
        if not b.exists():
            why = "missing after"
        elif rel.suffix == ".nc":
            why = _nc_identical(a, b)
        else:
            why = None if json.loads(a.read_text()) == json.loads(b.read_text()) else "differs"
        print(f"{rel}: {why or 'identical'}")
        bad += why is not None
    print(f"{len(files) - bad} of {len(files)} files identical")
    return 1 if bad else 0


def roundtrip(root: Path) -> None:
    import railbridge.assess.engine as engine
    from railbridge.cli import main

    exact = engine.bearing_set

    def through_km_per_h(bearings, bridge, damage, speed_m_per_s, car_length_m):
        return exact(bearings, bridge, damage, (speed_m_per_s * 3.6) / 3.6, car_length_m)

    engine.bearing_set = through_km_per_h
    out = root / "assess_default"
    out.mkdir(parents=True)
    args = CASES["assess_default"][1]
    main([a.format(out=out) for a in args], standalone_mode=False)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "make":
        make(Path(sys.argv[2]))
    elif len(sys.argv) == 3 and sys.argv[1] == "roundtrip":
        roundtrip(Path(sys.argv[2]))
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        raise SystemExit(compare(Path(sys.argv[2]), Path(sys.argv[3])))
    else:
        raise SystemExit(__doc__)
