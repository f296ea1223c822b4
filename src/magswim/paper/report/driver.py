"""``reproduce``: run every step, then write ``report.md``, ``report.html`` and ``steps.json``."""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from magswim import _validation as check
from magswim.errors import ParameterError
from magswim.paper import mathtext
from magswim.paper.report import steps as step_registry
from magswim.paper.report.engine import Context, Step, StepResult, StepStatus, run_step
from magswim.paper.report.provenance import provenance
from magswim.paper.report.render import build_markdown, image_widths, markdown_to_html
from magswim.parameters.quantities import OUTPUT_SCHEMA_VERSION


@dataclass
class ReproduceResult:
    """Outcome of :func:`reproduce`."""

    out: Path
    steps: list[StepResult]
    seconds: float
    report_md: Path
    report_html: Path

    @property
    def complete(self) -> bool:
        return all(s.ok for s in self.steps)

    @property
    def failed(self) -> list[StepResult]:
        return [s for s in self.steps if not s.ok]


def write_report(ctx: Context, total: float, command: str) -> tuple[Path, Path]:
    """Write ``report.md``, ``report.html`` and ``steps.json`` from the results in ``ctx``."""
    text = build_markdown(ctx, total, provenance(command))
    md = ctx.out / "report.md"
    md.write_text(mathtext.markdown_unicode(text), encoding="utf-8")
    page = ctx.out / "report.html"
    page.write_text(markdown_to_html(text, widths=image_widths(ctx)), encoding="utf-8")
    steps = [r.as_dict(ctx.out) for r in ctx.results.values()]
    doc = {"schema_version": OUTPUT_SCHEMA_VERSION, "command": "reproduce", "steps": steps}
    (ctx.out / "steps.json").write_text(json.dumps(doc, indent=2), encoding="utf-8")
    return md, page


def _command(out: Path, quick: bool, errata: str | Path | None) -> str:
    command = f"magswim reproduce --out {out}" + (" --quick" if quick else "")
    return command + (f" --errata {errata}" if errata is not None else "")


def reproduce(
    out: str | Path,
    *,
    quick: bool = False,
    errata: str | Path | None = None,
    steps: tuple[Step, ...] | None = None,
    stream: TextIO | None = None,
    command: str | None = None,
) -> ReproduceResult:
    """Run every step and write the report into ``out``.

    Parameters
    ----------
    out
        Output directory (created).
    quick
        Reduced resolution (figure modules receive ``quick=True``; a shorter animation).
    errata
        The errata file; the packaged one (:func:`~magswim.paper.report.steps.default_errata`)
        by default.
    steps
        The steps to run (all of :data:`magswim.paper.report.steps.STEPS` by default).
    stream
        Where the progress lines go (``sys.stdout`` by default).
    command
        The command line recorded in the report (default: rebuilt from the arguments).
    """
    stream = sys.stdout if stream is None else stream
    steps = step_registry.STEPS if steps is None else steps
    out = check.output_path("out", out, directory=True)
    if errata is not None and not Path(errata).is_file():
        raise ParameterError("errata", str(errata), "an existing errata file (Markdown)")
    command = _command(out, quick, errata) if command is None else command
    out.mkdir(parents=True, exist_ok=True)
    ctx = Context(out, quick, None if errata is None else Path(errata))
    start = time.perf_counter()
    n = len(steps) + 1
    width = max(len(s.title) for s in steps) + 2
    for k, step in enumerate(steps, 1):
        run_step(ctx, step, f"[{k:2d}/{n}] {step.title:<{width}}", stream)
    print(f"[{n:2d}/{n}] {'report.md, report.html':<{width}}", end="", file=stream, flush=True)
    t0 = time.perf_counter()
    md, page = write_report(ctx, time.perf_counter() - start, command)
    print(f"{StepStatus.OK!s:<8} {time.perf_counter() - t0:6.1f} s", file=stream, flush=True)
    return ReproduceResult(out, list(ctx.results.values()), time.perf_counter() - start, md, page)


__all__ = ["ReproduceResult", "reproduce", "write_report"]
