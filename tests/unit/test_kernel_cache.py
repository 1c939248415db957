"""The first run after an install says that numba compiles (issue 24 item 5)."""

from __future__ import annotations

import os
import subprocess
import sys

from railbridge import kernel_cache
from railbridge.kernel_cache import PACKAGE, cold_kernel_sources, kernel_sources
from railbridge.solver import cli as solver_cli

_HERTZ = "from railbridge.contact.hertz import hertz_force; hertz_force(1e-4, 4.5e-8)"


def _compile_hertz_into(cache_dir):
    """hertz's ufunc (explicit signatures) compiles into NUMBA_CACHE_DIR on first use."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache_dir)}
    subprocess.run([sys.executable, "-c", _HERTZ], env=env, check=True, timeout=120)


def test_the_kernel_modules_are_found_by_their_cache_option():
    found = {p.relative_to(PACKAGE).as_posix() for p in kernel_sources()}
    # the hot path's kernels and the eagerly compiled contact ufuncs
    assert {"solver/kernels.py", "contact/hertz.py", "contact/creep.py"} <= found
    assert "kernel_cache.py" not in found  # it names the option, it does not use it


def test_an_empty_cache_is_cold_and_a_compiled_module_is_not(tmp_path, monkeypatch):
    monkeypatch.setattr(kernel_cache, "_cache_dirs", lambda source: [tmp_path])
    assert set(cold_kernel_sources()) == set(kernel_sources())
    _compile_hertz_into(tmp_path)
    cold = {p.name for p in cold_kernel_sources()}
    assert "hertz.py" not in cold and "kernels.py" in cold


def test_an_index_of_another_numba_version_does_not_count(tmp_path, monkeypatch):
    monkeypatch.setattr(kernel_cache, "_cache_dirs", lambda source: [tmp_path])
    _compile_hertz_into(tmp_path)
    monkeypatch.setattr(kernel_cache, "_numba_version", lambda: "0.0.1")
    assert "hertz.py" in {p.name for p in cold_kernel_sources()}


def test_the_command_line_says_so_only_when_cold(monkeypatch, capsys):
    monkeypatch.setattr(kernel_cache, "cold_kernel_sources", lambda: kernel_sources()[:1])
    solver_cli._announce_compilation()
    assert capsys.readouterr().err.startswith("first run after an install: numba compiles")
    monkeypatch.setattr(kernel_cache, "cold_kernel_sources", lambda: ())
    solver_cli._announce_compilation()
    assert capsys.readouterr().err == ""
