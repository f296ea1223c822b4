"""Every bad input to every ``magswim`` command: one line on stderr, exit status 2, no traceback.

The table below lists, per command, non-numeric, NaN, infinite, zero or negative values where
they are not allowed, ``a >= l``, empty and reversed ranges, unknown names, unwritable output
paths, corrupt NetCDF files and files from another sweep (for ``--resume``), and parameters for
which no periodic gait exists (eq. 5 violated). Each row also names a word the message must
contain (the parameter, or the reason), so a message that does not say what was wrong fails.
The rows run in-process through :func:`magswim.cli.main.main` (fast); a few run through a
real ``python -m magswim.cli.main`` subprocess, which also sees interpreter warnings and
tracebacks printed at exit.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from magswim.cli.main import main

PREFIX = "magswim: error:"


def _sweep(*flags: str, out: str = "{tmp}/s.nc") -> list[str]:
    """``magswim sweep`` of one valid point, then ``flags`` (which override) and ``--out``."""
    return ["sweep", "--alpha", "1", "--omega", "1", "--workers", "1", *flags, "--out", out]


# (id, argv, word the one-line message must contain). Placeholders: {tmp} a fresh directory,
# {file} an existing regular file, {dirgif} a directory named like a GIF, {corrupt} a file that
# is not NetCDF, {sweep} a finished one-point sweep (alpha=1, omega=1) copied into {tmp}.
CASES = [
    # --- gait: dimensionless flags
    ("gait-alpha-text", ["gait", "--alpha", "abc"], "--alpha"),
    ("gait-alpha-nan", ["gait", "--alpha", "nan"], "finite"),
    ("gait-alpha-inf", ["gait", "--alpha", "inf"], "finite"),
    ("gait-beta-minus-inf", ["gait", "--beta=-inf"], "finite"),
    ("gait-beta-empty", ["gait", "--beta="], "--beta"),
    ("gait-eps-negative", ["gait", "--eps=-0.1"], ">= 0"),
    ("gait-eps-nan", ["gait", "--eps", "NaN"], "finite"),
    ("gait-omega-zero", ["gait", "--omega", "0"], "> 0"),
    ("gait-omega-negative", ["gait", "--omega=-1"], "> 0"),
    ("gait-omega-overflow", ["gait", "--omega", "1e400"], "finite"),
    ("gait-drag-ratio-zero", ["gait", "--drag-ratio", "0"], "> 0"),
    ("gait-method-unknown", ["gait", "--method", "shooting"], "--method"),
    ("gait-flag-unknown", ["gait", "--gamma", "1"], "unrecognized"),
    ("gait-both-unit-systems", ["gait", "--alpha", "1", "--stiffness", "1"], "not both"),
    # --- gait: physical flags
    ("gait-length-zero", ["gait", "--length", "0"], "lengths"),
    ("gait-length-negative", ["gait", "--length=-1"], "lengths"),
    ("gait-c-t-zero", ["gait", "--c-t", "0"], "c_t"),
    ("gait-bx-zero", ["gait", "--bx", "0"], "b_x"),
    ("gait-bx-negative", ["gait", "--bx=-1"], "b_x"),
    ("gait-h2-zero", ["gait", "--h2", "0"], "h2"),
    ("gait-h2-negative", ["gait", "--h2=-1"], "h2"),
    ("gait-radius-above-length", ["gait", "--radius", "2", "--viscosity", "1e-3"], "radius"),
    ("gait-radius-equals-length", ["gait", "--radius", "1", "--viscosity", "1e-3"], "radius"),
    ("gait-radius-zero", ["gait", "--radius", "0", "--viscosity", "1e-3"], "radius"),
    ("gait-radius-alone", ["gait", "--radius", "0.01"], "viscosity"),
    ("gait-viscosity-negative", ["gait", "--radius", "0.01", "--viscosity=-1"], "viscosity"),
    ("gait-c-t-and-radius", ["gait", "--c-t", "1", "--radius", "0.1", "--viscosity", "1"], "c_t"),
    # --- gait: no periodic gait exists (outside eq. 5's stable region, or on its boundary)
    ("gait-unstable-periodic", ["gait", "--alpha=-10"], "unstable"),
    ("gait-marginal-periodic", ["gait", "--alpha", "0", "--beta", "0"], "eq. (5)"),
    # --- simulate
    ("simulate-t-end-zero", ["simulate", "--t-end", "0"], "--t-end"),
    ("simulate-t-end-text", ["simulate", "--t-end", "long"], "--t-end"),
    ("simulate-periods-negative", ["simulate", "--periods=-2"], "--periods"),
    ("simulate-t-end-and-periods", ["simulate", "--t-end", "1", "--periods", "1"], "one of"),
    ("simulate-points-zero", ["simulate", "--points", "0"], "--points"),
    ("simulate-points-one", ["simulate", "--points", "1"], "n_eval"),
    ("simulate-points-float", ["simulate", "--points", "2.5"], "--points"),
    ("simulate-q0-short", ["simulate", "--q0", "1,2"], "--q0"),
    ("simulate-q0-text", ["simulate", "--q0", "a,b,c,d"], "--q0"),
    ("simulate-q0-nan", ["simulate", "--q0", "0,0,nan,0"], "--q0"),
    ("simulate-q0-empty", ["simulate", "--q0", ""], "--q0"),
    ("simulate-rtol-zero", ["simulate", "--rtol", "0"], "--rtol"),
    ("simulate-rtol-too-large", ["simulate", "--rtol", "1"], "rtol"),
    ("simulate-atol-negative", ["simulate", "--atol=-1e-9"], "--atol"),
    ("simulate-method-unknown", ["simulate", "--method", "Euler"], "--method"),
    ("simulate-out-under-file", ["simulate", "--out", "{file}/run", "--t-end", "1"], "--out"),
    ("simulate-alpha-inf", ["simulate", "--alpha", "-inf"], "--alpha"),
    # --- theory
    ("theory-alpha-missing", ["theory"], "--alpha"),
    ("theory-alpha-nan", ["theory", "--alpha", "nan"], "finite"),
    ("theory-beta-text", ["theory", "--alpha", "1", "--beta", "x"], "--beta"),
    ("theory-omega-zero", ["theory", "--alpha", "1", "--omega", "0"], "> 0"),
    ("theory-omega-inf", ["theory", "--alpha", "1", "--omega", "inf"], "finite"),
    # --- optimize
    ("optimize-case-missing", ["optimize"], "--case"),
    ("optimize-case-unknown", ["optimize", "--case", "IV"], "--case"),
    ("optimize-case-empty", ["optimize", "--case", ""], "--case"),
    # --- animate
    ("animate-periods-zero", ["animate", "--periods", "0"], "--periods"),
    ("animate-transient-negative", ["animate", "--transient-periods=-1"], "--transient"),
    ("animate-frames-one", ["animate", "--frames-per-period", "1"], "--frames-per-period"),
    ("animate-fps-zero", ["animate", "--fps", "0"], "--fps"),
    ("animate-dpi-text", ["animate", "--dpi", "high"], "--dpi"),
    ("animate-suffix", ["animate", "--out", "{tmp}/movie.avi"], ".gif"),
    ("animate-out-under-file", ["animate", "--out", "{file}/movie.gif"], "writable"),
    ("animate-out-is-dir", ["animate", "--out", "{dirgif}"], "directory"),
    # --- reproduce (rejected before any step runs)
    ("reproduce-errata-missing", ["reproduce", "--errata", "{tmp}/no.md"], "errata"),
    ("reproduce-out-under-file", ["reproduce", "--out", "{file}/r"], "writable"),
    ("reproduce-out-is-file", ["reproduce", "--out", "{file}"], "directory"),
    # --- sweep: ranges (later flags override the defaults of _sweep)
    ("sweep-alpha-empty", _sweep("--alpha="), "--alpha"),
    ("sweep-omega-reversed", _sweep("--omega", "10:1:5"), "increasing"),
    ("sweep-omega-empty-range", _sweep("--omega", "1:10:0"), "non-empty"),
    ("sweep-omega-num-text", _sweep("--omega", "1:10:x"), "--omega"),
    ("sweep-omega-bad-spacing", _sweep("--omega", "1:10:5:cubic"), "spacing"),
    ("sweep-omega-log-negative", _sweep("--omega=-1:10:5:log"), "log"),
    ("sweep-omega-zero", _sweep("--omega", "0,1"), "--omega"),
    ("sweep-alpha-nan", _sweep("--alpha", "1,nan"), "finite"),
    ("sweep-beta-inf", _sweep("--beta", "0:inf:3"), "finite"),
    ("sweep-eps-negative", _sweep("--eps=-0.1"), "--eps"),
    ("sweep-drag-ratio-zero", _sweep("--drag-ratio", "0"), "--drag-ratio"),
    ("sweep-chunk-size-zero", _sweep("--chunk-size", "0"), "--chunk-size"),
    ("sweep-workers-text", _sweep("--workers", "two"), "--workers"),
    ("sweep-out-missing", ["sweep", "--alpha", "1", "--omega", "1"], "--out"),
    # --- sweep: files
    ("sweep-out-unwritable", _sweep(out="{file}/s.nc"), "writable"),
    ("sweep-resume-corrupt", _sweep("--resume", out="{corrupt}"), "corrupt"),
    ("sweep-resume-other", _sweep("--alpha", "2", "--resume", out="{sweep}"), "another sweep"),
    ("sweep-exists-no-resume", _sweep(out="{sweep}"), "exists"),
    # --- top level
    ("no-command", [], "COMMAND"),
    ("unknown-command", ["swim"], "swim"),
]  # fmt: skip

SUBPROCESS_CASES = (
    "gait-alpha-nan",
    "gait-unstable-periodic",
    "animate-out-under-file",
    "sweep-resume-corrupt",
    "no-command",
)


@pytest.fixture(scope="module")
def finished_sweep(tmp_path_factory) -> Path:
    """A finished one-point sweep file (alpha = 1, omega = 1), made once for the module."""
    path = tmp_path_factory.mktemp("sweep") / "done.nc"
    argv = ["sweep", "--alpha", "1", "--omega", "1", "--out", str(path), "--workers", "1"]
    argv += ["--no-progress"]
    assert main(argv) == 0
    return path


def _argv(template: list[str], tmp_path: Path, finished_sweep: Path) -> list[str]:
    file = tmp_path / "plain.txt"
    file.write_text("a regular file\n")
    corrupt = tmp_path / "corrupt.nc"
    corrupt.write_bytes(b"CDF\x01 this is not really a NetCDF file")
    sweep = tmp_path / "sweep.nc"
    shutil.copyfile(finished_sweep, sweep)
    dirgif = tmp_path / "folder.gif"
    dirgif.mkdir(exist_ok=True)
    subs = {
        "{tmp}": tmp_path,
        "{dirgif}": dirgif,
        "{file}": file,
        "{corrupt}": corrupt,
        "{sweep}": sweep,
    }
    out = []
    for arg in template:
        for key, value in subs.items():
            arg = arg.replace(key, str(value))
        out.append(arg)
    return out


def _check_one_line(code: object, err: str, word: str) -> None:
    assert code == 2, f"exit status {code!r}, stderr {err!r}"
    lines = err.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got {lines!r}"
    assert lines[0].startswith(PREFIX), lines[0]
    assert "Traceback" not in err
    assert word in lines[0], f"{word!r} not in {lines[0]!r}"


@pytest.mark.parametrize(("argv", "word"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_in_process(argv, word, tmp_path, finished_sweep, capsys):
    args = _argv(argv, tmp_path, finished_sweep)
    try:
        code = main(args)
    except SystemExit as exc:  # argparse's own errors exit through SystemExit(2)
        code = exc.code
    captured = capsys.readouterr()
    _check_one_line(code, captured.err, word)
    assert captured.out == ""


def test_sweep_errors_leave_the_finished_file_intact(tmp_path, finished_sweep, capsys):
    # a rejected --resume (another sweep) or a rejected overwrite must not touch finished work
    sweep = tmp_path / "sweep.nc"
    shutil.copyfile(finished_sweep, sweep)
    before = sweep.read_bytes()
    for extra in (["--alpha", "2", "--resume"], ["--alpha", "1"]):
        argv = ["sweep", *extra, "--omega", "1", "--out", str(sweep), "--workers", "1"]
        assert main(argv) == 2
    capsys.readouterr()
    assert sweep.read_bytes() == before


@pytest.mark.parametrize("case_id", SUBPROCESS_CASES)
def test_bad_input_in_subprocess(case_id, tmp_path, finished_sweep):
    _, argv, word = next(c for c in CASES if c[0] == case_id)
    args = _argv(argv, tmp_path, finished_sweep)
    proc = subprocess.run(
        [sys.executable, "-m", "magswim.cli.main", *args],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    _check_one_line(proc.returncode, proc.stderr, word)
    assert proc.stdout == ""
