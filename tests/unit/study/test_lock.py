"""Claims of study cases (issue 25 item 12): who holds a case, and when a claim is stale."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time

from railbridge.study.lock import STALE_AFTER_S, claim, claim_path, holder, release


def _write(path, host, pid, age_s=0.0):
    path.write_text(json.dumps({"host": host, "pid": pid, "time": time.time() - age_s}))
    if age_s:
        os.utime(path, (time.time() - age_s, time.time() - age_s))


def test_a_claim_is_exclusive_and_released(tmp_path):
    assert claim(tmp_path, "abc") and claim_path(tmp_path, "abc").exists()
    release(tmp_path, "abc")
    assert not claim_path(tmp_path, "abc").exists()


def test_a_live_process_of_this_host_holds_its_claim(tmp_path):
    other = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        _write(claim_path(tmp_path, "abc"), socket.gethostname(), other.pid)
        assert holder(claim_path(tmp_path, "abc"))["pid"] == other.pid
        assert not claim(tmp_path, "abc")
        release(tmp_path, "abc")  # not ours: left alone
        assert claim_path(tmp_path, "abc").exists()
    finally:
        other.kill()
        other.wait()
    # its process is gone: the claim is stale and taken over
    assert holder(claim_path(tmp_path, "abc")) is None and claim(tmp_path, "abc")


def test_another_hosts_claim_is_stale_only_when_old(tmp_path):
    path = claim_path(tmp_path, "abc")
    _write(path, "elsewhere.example", 1)
    assert holder(path) is not None and not claim(tmp_path, "abc")
    _write(path, "elsewhere.example", 1, age_s=STALE_AFTER_S + 60)
    assert holder(path) is None and claim(tmp_path, "abc")


def test_a_half_written_claim_is_stale(tmp_path):
    claim_path(tmp_path, "abc").write_text('{"host": ')
    assert claim(tmp_path, "abc")
