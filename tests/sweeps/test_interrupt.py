"""Clean interruption of a real ``magswim sweep`` subprocess with 2 local workers: SIGINT to
the whole process group (what Ctrl-C does) or SIGTERM: one line saying how many points are
saved and how to resume, exit 130/143, no worker traceback, no hang, no partial file; the
resumed sweep equals an uninterrupted one."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from magswim.sweeps import open_sweep, sweep

OMEGA = (0.01, 100.0, 400)


@pytest.fixture(scope="module")
def full():
    lo, hi, num = OMEGA
    return sweep(alpha=[1.0, 5.0, 20.0], beta=0.0, eps=0.4, omega=np.geomspace(lo, hi, num),
                 chunk_size=20, n_workers=1)  # fmt: skip


def _done(path) -> int:
    try:
        return int(open_sweep(path)["done"].sum())
    except Exception:  # not there yet
        return -1


@pytest.mark.parametrize(
    ("sig", "to_group", "code"),
    [(signal.SIGINT, True, 130), (signal.SIGINT, True, 130), (signal.SIGTERM, False, 143),
     (signal.SIGTERM, True, 143)],
    ids=["sigint-group", "sigint-group-again", "sigterm", "sigterm-group"],
)  # fmt: skip
def test_signal_saves_and_says_how_to_resume(tmp_path, full, sig, to_group, code):
    out = tmp_path / "s.zarr"
    lo, hi, num = OMEGA
    cmd = [sys.executable, "-m", "magswim.cli.main", "sweep", "--alpha", "1,5,20",
           "--omega", f"{lo}:{hi}:{num}:log", "--out", str(out), "--workers", "2",
           "--chunk-size", "20", "--no-progress"]  # fmt: skip
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)  # fmt: skip
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None and _done(out) < 100:
            time.sleep(0.05)
        assert proc.poll() is None, "the sweep finished before it could be interrupted"
        if to_group:
            os.killpg(proc.pid, sig)  # the sweep and its worker processes, as Ctrl-C does
        else:
            proc.send_signal(sig)
        stdout, stderr = proc.communicate(timeout=30)  # no hang
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == code, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr  # no worker traceback
    saved = int(open_sweep(out)["done"].sum())
    assert f"{saved:,} of 1,200 points saved in {out}" in lines[0] and "--resume" in lines[0]
    assert 0 < saved < 1200 and stdout == ""
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary
    assert not list(out.rglob("*.partial"))
    # no worker outlives the sweep
    time.sleep(0.2)
    with pytest.raises(ProcessLookupError):
        os.killpg(proc.pid, 0)
    omega = np.geomspace(lo, hi, num)
    kw = dict(alpha=[1.0, 5.0, 20.0], beta=0.0, eps=0.4, omega=omega, chunk_size=20)
    resumed = sweep(out=out, resume=True, n_workers=2, **kw)
    assert resumed.attrs["points_computed"] == 1200 - saved
    np.testing.assert_array_equal(resumed["X"].values, full["X"].values)
