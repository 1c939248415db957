"""The memory guard: byte formatting, the default limit and the one-line refusal."""

from __future__ import annotations

import doctest
import math

import pytest

from railbridge import cost
from railbridge.errors import InputError


@pytest.mark.parametrize(
    ("n", "text"),
    [
        (0, "0 B"),
        (1023, "1023 B"),
        (1024, "1 KiB"),
        (1536, "1.5 KiB"),
        (12 * 2**30, "12 GiB"),
        (11.77 * 2**30, "11.8 GiB"),
        (3.2e15, "2.84 PiB"),
        (2**90, "1024 YiB"),  # beyond the last unit the number just grows
        (-2048, "-2 KiB"),
        (math.inf, "inf B"),
    ],
)
def test_format_bytes(n, text):
    assert cost.format_bytes(n) == text


def test_default_limit_is_half_the_physical_memory(monkeypatch):
    monkeypatch.setattr(cost, "physical_memory_bytes", lambda: 24 * 2**30)
    assert cost.memory_limit_bytes() == 12 * 2**30
    monkeypatch.setattr(cost, "physical_memory_bytes", lambda: None)  # platform does not say
    assert cost.memory_limit_bytes() == 4 * 2**30


def test_physical_memory_is_reported_on_this_platform():
    physical = cost.physical_memory_bytes()
    assert physical is None or physical > 2**20


def test_check_memory_passes_below_and_refuses_above_the_limit():
    cost.check_memory("a study", 1e9, limit_bytes=1e9)  # at the limit: allowed
    with pytest.raises(InputError) as info:
        cost.check_memory("a study (n = 5)", 3.2e15, limit_bytes=2**30, advice="lower n")
    assert str(info.value) == "a study (n = 5) would store 2.84 PiB; the limit is 1 GiB; lower n"


@pytest.mark.parametrize("need", [math.inf, math.nan])
def test_check_memory_refuses_an_unbounded_or_unknown_need(need):
    with pytest.raises(InputError, match="would store"):
        cost.check_memory("a study", need, limit_bytes=1e9)


def test_default_limit_is_named_in_the_message(monkeypatch):
    monkeypatch.setattr(cost, "physical_memory_bytes", lambda: 16 * 2**30)
    with pytest.raises(InputError, match=r"limit is 8 GiB \(half of this machine's 16 GiB"):
        cost.check_memory("a study", 1e12)
    monkeypatch.setattr(cost, "physical_memory_bytes", lambda: None)
    with pytest.raises(InputError, match=r"limit is 4 GiB \(half of an assumed 8 GiB"):
        cost.check_memory("a study", 1e12)


def test_docstring_examples_run():
    result = doctest.testmod(cost, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0
