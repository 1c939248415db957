"""Bad input to the ``railbridge bearing`` commands (issue 12 items 6 and 10).

Each bad value exits with status 2 and one ``railbridge: error:`` line naming the option (or,
for a study too large for memory, the setup field that drives its size) before anything is
computed or written (the output folder may already have been created, empty).
"""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from railbridge import cost
from railbridge.cli import main
from railbridge.plot.bearing import computed_damage_rate


@pytest.fixture(autouse=True)
def _sixteen_gib_machine(monkeypatch):
    """The memory limit as on a 16 GiB machine, so the cost cases never really allocate."""
    monkeypatch.setattr(cost, "physical_memory_bytes", lambda: 16 * 2**30)


BAD = [
    # (command and options, text the error line must contain)
    (["loop", "--n-points", "0"], "--n-points = 0; allowed: >= 8"),
    (["loop", "--n-points", "1"], "--n-points = 1; allowed: >= 8"),
    (["loop", "--loss-factor", "nan"], "--loss-factor = nan; allowed: finite"),
    (["loop", "--frequency-rad-per-s", "inf"], "--frequency-rad-per-s = inf; allowed: finite"),
    (["impact", "--law", "slope_angle", "--slope-angle-deg", "45"], "--slope-angle-deg = 45"),
    (["impact", "--law", "slope_angle", "--slope-angle-deg", "90"], "--slope-angle-deg = 90"),
    (["impact", "--slope-angle-deg", "45"], "allowed: 45 < angle < 90"),
    (["compare", "--slope-angle-deg", "30"], "gives negative damping"),
    (["impact", "--mass-kg", "inf"], "--mass-kg = inf; allowed: finite and > 0"),
    (["impact", "--steps-per-period", "10"], "--steps-per-period = 10; allowed: >= 50"),
    (["compare", "--plot-damage-rate", "5"], "--plot-damage-rate = 5; allowed: one of"),
    (["compare", "--damage-rates", "0,0.3", "--plot-damage-rate", "0.4"], "0, 0.3"),
    (["compare", "--n-elements", "1"], "--n-elements = 1; allowed: >= 2"),
    # cost guard: refused before allocating, with what it needs and the limit
    (["impact", "--steps-per-period", "1000000000"], "steps_per_period = 1000000000"),
    (["compare", "--time-step-s", "1e-9"], "time_step_s = 1e-09"),
    (["compare", "--n-elements", "10000000"], "n_elements = 10000000"),
    (["loop", "--n-points", "200000000"], "n_points = 200000000"),
]


@pytest.mark.parametrize(("args", "needle"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_bearing_input_exits_2_with_one_line(tmp_path, args, needle):
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["bearing", *args, "-o", str(out)], catch_exceptions=False)
    assert result.exit_code == 2, result.output
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("railbridge: error: ")
    assert needle in lines[0]
    if "would store" in lines[0]:
        assert "the limit is 8 GiB (half of this machine's 16 GiB of memory)" in lines[0]
    assert not out.exists() or not any(out.iterdir())  # the folder may be prepared, but empty


def test_plot_damage_rate_is_one_of_the_computed_rates():
    assert computed_damage_rate([0.0, 0.2, 0.4], 0.4) == 0.4
    assert computed_damage_rate([0.1 + 0.2], 0.3) == 0.1 + 0.2  # round-off is not a mismatch
    with pytest.raises(ValueError, match=r"damage_rate = 0\.5; allowed: .* 0, 0\.2, 0\.4$"):
        computed_damage_rate([0.0, 0.2, 0.4], 0.5)
    with pytest.raises(ValueError, match="damage_rate = nan"):
        computed_damage_rate([0.0], float("nan"))
