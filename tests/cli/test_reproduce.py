"""``magswim reproduce`` (:mod:`magswim.cli.commands.reproduce`): its report line, the command
it records, the exit status of an incomplete run and a rejected input.

The steps themselves are :mod:`magswim.paper.report`'s (tests/paper/report); here they are
replaced by one fast step, so each test takes well under a second."""

from __future__ import annotations

import re
import sys

from magswim.cli.main import main
from magswim.paper import report
from magswim.paper.report import steps as report_steps


def _one_step(monkeypatch, fn):
    monkeypatch.setattr(report_steps, "STEPS", (report.Step("one", "one fast step", fn),))


def test_report_line_and_the_recorded_command(tmp_path, monkeypatch, capsys):
    _one_step(monkeypatch, lambda ctx, res: None)
    out = tmp_path / "r"
    argv = ["reproduce", "--out", str(out), "--quick"]
    monkeypatch.setattr(sys, "argv", ["magswim", *argv])
    code = main(argv)
    captured = capsys.readouterr()
    assert code == 0 and captured.err == ""
    # one progress line per step (the driver's), then the command's report line
    m = re.fullmatch(r"report: (\S+) and (\S+) \(\d+\.\d s\)", captured.out.splitlines()[-1])
    assert m is not None and m.groups() == (str(out / "report.md"), str(out / "report.html"))
    # the command line as typed (sys.argv), not one rebuilt from the options
    assert f"magswim reproduce --out {out} --quick" in (out / "report.md").read_text()


def test_incomplete_run_is_exit_1_with_one_line_naming_the_step(tmp_path, monkeypatch, capsys):
    def boom(ctx, res):
        raise RuntimeError("kaput")

    _one_step(monkeypatch, boom)
    code = main(["reproduce", "--out", str(tmp_path / "r")])
    captured = capsys.readouterr()
    assert code == 1 and captured.out.splitlines()[-1].startswith("report: ")  # written anyway
    assert captured.err == "magswim: incomplete reproduction: one (failed)\n"


def test_reproduce_rejects_bad_errata_before_any_step(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["reproduce", "--out", str(out), "--errata", str(tmp_path / "no.md")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("magswim: error:") and "errata" in err
    assert not out.exists()
