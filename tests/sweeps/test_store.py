"""The Zarr store: region writes, checksums (a real corrupted chunk), the lock (a second
writer), temporaries, what may be replaced, nothing written before the executor answers, and
the NetCDF export."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from magswim.cli.main import main
from magswim.errors import ParameterError
from magswim.sweeps import executors, export, open_sweep, sweep
from magswim.sweeps.run import run_sweep
from magswim.sweeps.store import Store

ALPHA = [1.0, 5.0]
OMEGA = np.geomspace(0.1, 10.0, 30)
KW = dict(alpha=ALPHA, beta=0.0, eps=0.4, omega=OMEGA, n_workers=1, chunk_size=10)


@pytest.fixture(scope="module")
def reference():
    """The same sweep in memory, same chunks (so bit-identical numbers)."""
    return sweep(**KW)


def _files(root):
    return {
        p.relative_to(root).as_posix(): (p.stat().st_ino, p.stat().st_mtime_ns)
        for p in root.rglob("*")
        if p.is_file()
    }


def test_a_chunk_is_written_as_its_region_only(tmp_path, reference):
    out = tmp_path / "s.zarr"
    sweep(out=out, **KW)
    before = _files(out)
    s = Store.open(out)
    try:
        k = 2  # alpha = 1, omega points 20-29
        values = s.read(k)
        s.write(k, values)
    finally:
        s.close()
    changed = {n for n, v in _files(out).items() if before.get(n) != v}
    # at most one file per variable (its chunk (0, 0, 0, 0, 2); Zarr skips a chunk that is all
    # fill value, e.g. status 0 everywhere) and the checksum block: O(chunk) I/O
    allowed = {f"{v}/c/0/0/0/0/2" for v in s.names} | {"chunk_checksum/c/0"}
    assert changed <= allowed
    assert {"X/c/0/0/0/0/2", "done/c/0/0/0/0/2", "chunk_checksum/c/0"} <= changed


def test_random_bytes_in_a_chunk_are_found_and_recomputed(tmp_path, reference, capsys):
    out = tmp_path / "s.zarr"
    sweep(out=out, **KW)
    chunk_file = out / "X" / "c" / "1" / "0" / "0" / "0" / "1"  # alpha = 5, omega 10-19
    data = bytearray(chunk_file.read_bytes())
    mid = len(data) // 2
    data[mid : mid + 16] = np.random.default_rng(1).bytes(16)
    chunk_file.write_bytes(bytes(data))
    res = run_sweep(out=out, resume=True, **KW)
    assert res.chunks_recomputed == [4]  # chunk (1, 0, 0, 0, 1) in C order of 2 x 3 chunks
    assert res.points_computed == 10 and "checksum" in res.notes[0]
    np.testing.assert_array_equal(res.dataset["X"].values, reference["X"].values)
    # and through the CLI the same corruption is reported on one note line
    chunk_file.write_bytes(bytes(data))
    argv = ["sweep", "--alpha", "1,5", "--omega", "0.1:10:30:log", "--workers", "1",
            "--chunk-size", "10", "--out", str(out), "--resume", "--no-progress"]  # fmt: skip
    assert main(argv) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("magswim: note:") and "checksum" in err[0]


def test_garbage_in_the_checksum_block_recomputes_its_chunks(tmp_path, reference, capsys):
    """Issue 21: a ``chunk_checksum`` chunk starting with 64 garbage bytes made ``--resume``
    fail ("Zstd decompression error") when it recorded a recomputed chunk's checksum."""
    out = tmp_path / "s.zarr"
    sweep(out=out, **KW)
    block = out / "chunk_checksum" / "c" / "0"  # the checksums of all 6 chunks
    block.write_bytes(np.random.default_rng(2).bytes(64) + block.read_bytes()[64:])
    argv = ["sweep", "--alpha", "1,5", "--omega", "0.1:10:30:log", "--workers", "1",
            "--chunk-size", "10", "--out", str(out), "--resume", "--no-progress",
            "--json"]  # fmt: skip
    assert main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["points_computed"] == 60 and summary["chunks_recomputed"] == 6
    np.testing.assert_array_equal(open_sweep(out)["X"].values, reference["X"].values)
    again = run_sweep(out=out, resume=True, **KW)  # the block was written afresh
    assert again.points_computed == 0 and again.chunks_recomputed == []


def test_a_plausible_value_written_behind_the_checksum_is_not_trusted(tmp_path, reference):
    out = tmp_path / "s.zarr"
    sweep(out=out, **KW)
    import zarr

    arr = zarr.open_array(out / "X", mode="r+")
    arr[0, 0, 0, 0, 3] = -5e111  # valid compressed data, wrong value, status still "success"
    res = run_sweep(out=out, resume=True, **KW)
    assert res.chunks_recomputed == [0]
    np.testing.assert_array_equal(res.dataset["X"].values, reference["X"].values)


def test_a_second_writer_is_refused(tmp_path, capsys):
    out = tmp_path / "s.zarr"
    sweep(out=out, **KW)
    holder = Store.open(out)  # a sweep writing this store
    try:
        argv = ["sweep", "--alpha", "1,5", "--omega", "0.1:10:30:log", "--workers", "1",
                "--chunk-size", "10", "--out", str(out), "--resume"]  # fmt: skip
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "another sweep holds its lock" in err[0]
    finally:
        holder.close()


def test_two_sweeps_started_together_one_wins(tmp_path):
    out = tmp_path / "s.zarr"
    cmd = [sys.executable, "-m", "magswim.cli.main", "sweep", "--alpha", "1,5",
           "--omega", "0.1:10:30:log", "--workers", "1", "--out", str(out),
           "--no-progress"]  # fmt: skip
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]  # fmt: skip
    results = [(p.wait(timeout=120), p.stderr.read()) for p in procs]
    codes = sorted(rc for rc, _ in results)
    assert codes == [0, 2], results
    loser = next(err for rc, err in results if rc == 2).strip().splitlines()
    assert len(loser) == 1 and loser[0].startswith("magswim: error:")
    assert int(open_sweep(out)["done"].sum()) == 60
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_resume_after_a_killed_start_up_starts_and_cleans(tmp_path):
    out = tmp_path / "s.zarr"
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()  # fmt: skip
    stale = tmp_path / f".s.zarr.tmp-{dead}"  # what a start-up killed before its rename leaves
    (stale / "X").mkdir(parents=True)
    (stale / "zarr.json").write_text("{}")
    res = run_sweep(out=out, resume=True, **KW)
    assert res.points_computed == 60 and "starting" in res.notes[0]
    assert not stale.exists()
    # a path never written simply starts too (issue 21), saying so
    new = run_sweep(out=tmp_path / "new.zarr", resume=True, **KW)
    assert new.points_computed == 60 and new.notes == [
        f"nothing was saved in {tmp_path / 'new.zarr'} yet: starting"
    ]


@pytest.mark.parametrize("name", ["fifo", "fifo.nc"])
def test_a_fifo_is_never_replaced(tmp_path, name):
    path = tmp_path / name
    os.mkfifo(path)
    with pytest.raises(ParameterError, match="FIFO"):
        sweep(out=path, overwrite=True, **KW)
    assert path.is_fifo()


def test_a_character_device_is_never_replaced():
    with pytest.raises(ParameterError, match="character device|writable"):
        sweep(out="/dev/null", overwrite=True, **KW)
    assert os.path.exists("/dev/null") and not os.path.isfile("/dev/null")


@pytest.mark.parametrize("overwrite", [False, True])
def test_a_dangling_symlink_is_never_replaced(tmp_path, overwrite):
    link = tmp_path / "s.nc"
    link.symlink_to(tmp_path / "nowhere")
    with pytest.raises(ParameterError, match="symbolic link"):
        sweep(out=link, overwrite=overwrite, **KW)
    assert link.is_symlink() and not link.exists()


def test_an_unreachable_scheduler_leaves_nothing(tmp_path, monkeypatch):
    monkeypatch.setattr(executors, "CONNECT_TIMEOUT_S", 1.0)
    with pytest.raises(ParameterError, match="scheduler"):
        sweep(alpha=ALPHA, omega=OMEGA, out=tmp_path / "s.nc", scheduler="tcp://127.0.0.1:9")
    assert list(tmp_path.iterdir()) == []
    # so the same command without --scheduler then simply starts
    assert sweep(out=tmp_path / "s.nc", **KW).attrs["points_computed"] == 60


def test_export_and_nc_out(tmp_path, reference):
    store = tmp_path / "s.zarr"
    sweep(out=store, **KW)
    nc = export(store, tmp_path / "s.nc")
    back = open_sweep(nc)
    for name in ("X", "status", "done", "X_norm_leading"):
        np.testing.assert_array_equal(back[name].values, reference[name].values)
        assert set(back[name].attrs) == set(reference[name].attrs)
        assert back[name].attrs.get("units") == reference[name].attrs.get("units")
    with pytest.raises(ParameterError, match="exists"):
        export(store, nc)
    # --out x.nc: the store x.nc.zarr is exported, then removed
    direct = sweep(out=tmp_path / "d.nc", **KW)
    np.testing.assert_array_equal(direct["X"].values, reference["X"].values)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.nc", "s.nc", "s.zarr"]


def test_export_refuses_an_unfinished_store(tmp_path, capsys):
    from magswim.sweeps.grid import Grid

    grid = Grid.build("dimensionless", dict(alpha=ALPHA, beta=0.0, eps=0.4, drag_ratio=2.0,
                                            omega=OMEGA), 10)  # fmt: skip
    Store.create(tmp_path / "s.zarr", grid, "id", {}).close()
    assert main(["sweep", "export", str(tmp_path / "s.zarr"), str(tmp_path / "s.nc")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not done" in err[0]
    assert not (tmp_path / "s.nc").exists()


MEMORY_PROBE = """
import resource, sys, numpy as np
from magswim.sweeps import sweep, tasks

def fake(alpha, beta, eps, omega, drag_ratio, options=None):
    n = np.size(alpha)
    return {"X": np.asarray(omega, dtype=float), "V": np.zeros(n),
            "status": np.zeros(n, dtype=np.int8), "n_harmonics": np.ones(n, dtype=np.int16),
            "floquet_max": np.zeros(n)}

tasks.solve_points = fake  # a fast stand-in: only the sweep's own memory is measured
a, out = int(sys.argv[1]), sys.argv[2]  # a x 10 a points: the axes stay short
sweep(alpha=np.linspace(1, 20, a), beta=0.0, eps=0.4, omega=np.geomspace(0.1, 10, 10 * a),
      out=out, n_workers=1, chunk_size=1000)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def test_memory_does_not_grow_with_the_grid(tmp_path):
    """The writer holds a few chunks whatever the grid: the peak resident memory of a sweep
    100x larger is about the same (real subprocesses; the solver replaced by a fast stand-in)."""
    peak_kb = {}
    for a in (14, 140):  # 1,960 and 196,000 points
        proc = subprocess.run(
            [sys.executable, "-c", MEMORY_PROBE, str(a), str(tmp_path / f"{a}.zarr")],
            capture_output=True, text=True, timeout=120, check=True,
        )  # fmt: skip
        peak_kb[a] = int(proc.stdout.split()[-1])
    # the full-grid arrays of the large sweep would add 196_000 x 69 B (every variable) = 13.5
    # MB; what grows with it (axes, checksums) is < 0.1 MB; RSS noise a few MB
    assert peak_kb[140] - peak_kb[14] < 6_000, peak_kb


def test_workers_write_their_chunks(tmp_path, reference):
    out = tmp_path / "s.zarr"
    kw = dict(KW, n_workers=2)
    res = run_sweep(out=out, write_on_workers=True, **kw)
    assert res.points_computed == 60 and res.status == {"success": 60}
    # the same chunks, written by the worker processes, with checksums the resume verifies
    np.testing.assert_array_equal(open_sweep(out)["X"].values, reference["X"].values)
    again = run_sweep(out=out, resume=True, **kw)
    assert again.points_computed == 0 and again.chunks_recomputed == []
    with pytest.raises(ParameterError, match="write_on_workers"):
        sweep(write_on_workers=True, **KW)
