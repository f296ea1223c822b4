"""The step engine (magswim.paper.report.engine)."""

import io
import re
from pathlib import Path

from magswim.paper.report import engine


def _ctx(tmp_path):
    return engine.Context(tmp_path, True, None)


def test_run_step_records_files_time_and_one_progress_line(tmp_path):
    def make(ctx, res):
        p = ctx.out / "a.txt"
        p.write_text("x")
        res.files = [p]
        res.message = "done"

    ctx, stream = _ctx(tmp_path), io.StringIO()
    res = engine.run_step(ctx, engine.Step("a", "step a", make), "[1/1] step a  ", stream)
    assert res.ok and ctx.results["a"] is res and res.seconds >= 0
    (line,) = stream.getvalue().splitlines()
    assert re.fullmatch(r"\[1/1\] step a  ok\s+\d+\.\d s, 1 file \(done\)", line), line
    assert res.as_dict(tmp_path) == {
        "key": "a",
        "title": "step a",
        "status": "ok",
        "time_s": round(res.seconds, 3),
        "files": ["a.txt"],
        "message": "done",
    }


def test_a_raising_step_is_failed_with_its_traceback(tmp_path):
    def boom(ctx, res):
        raise ValueError("kaput")

    stream = io.StringIO()
    res = engine.run_step(_ctx(tmp_path), engine.Step("b", "b", boom), "b ", stream)
    assert res.status is engine.StepStatus.FAILED and not res.ok
    assert res.message == "ValueError: kaput" and "Traceback" in res.data["traceback"]
    assert "failed" in stream.getvalue() and str(engine.StepStatus.FAILED) == "failed"


def test_relative_paths():
    assert engine.relative(Path("/o/figures/f.png"), Path("/o")) == "figures/f.png"
    assert engine.relative(Path("/elsewhere/f.png"), Path("/o")) == "/elsewhere/f.png"
