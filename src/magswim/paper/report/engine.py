"""The step engine of ``magswim reproduce``: a step, its result, and running one step.

A :class:`Step` is a key, a title and ``run(ctx, result)``; :func:`run_step` times it, prints one
progress line, and turns any exception into a **failed** result (with its traceback), so that one
broken step never stops the others and the report says which failed.
"""

from __future__ import annotations

import enum
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO


class StepStatus(enum.Enum):
    """Outcome of one step (``str()`` is the word printed)."""

    OK = "ok"
    FAILED = "failed"

    def __str__(self) -> str:
        return self.value


@dataclass
class StepResult:
    """Outcome of one step: status, time [s], files written, a one-line message, and data for
    the report (``data["markdown"]``: the step's section text)."""

    key: str
    title: str
    status: StepStatus = StepStatus.OK
    seconds: float = 0.0
    files: list[Path] = field(default_factory=list)
    message: str = ""
    data: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status is StepStatus.OK

    def as_dict(self, base: Path) -> dict:
        """The result for ``steps.json`` (files relative to ``base``)."""
        return {
            "key": self.key,
            "title": self.title,
            "status": str(self.status),
            "time_s": round(self.seconds, 3),
            "files": [relative(p, base) for p in self.files],
            "message": self.message,
        }


@dataclass
class Context:
    """What the steps share: output directory, resolution, errata file, results so far."""

    out: Path
    quick: bool
    errata: Path | None
    results: dict[str, StepResult] = field(default_factory=dict)


@dataclass(frozen=True)
class Step:
    """One step of the reproduction: ``run(ctx, result)`` fills ``result`` or raises."""

    key: str
    title: str
    run: Callable[[Context, StepResult], None]


def relative(path: Path, base: Path) -> str:
    """``path`` relative to ``base`` (POSIX), or as given when it lies outside ``base``."""
    try:
        return path.relative_to(base).as_posix()
    except ValueError:
        return path.as_posix()


def run_step(ctx: Context, step: Step, label: str, stream: TextIO) -> StepResult:
    """Run ``step``, record its result in ``ctx.results`` and print ``label`` with the status,
    the time and the number of files on one line of ``stream``."""
    res = StepResult(step.key, step.title)
    ctx.results[step.key] = res
    print(label, end="", file=stream, flush=True)
    t0 = time.perf_counter()
    try:
        step.run(ctx, res)
    except Exception as exc:  # noqa: BLE001 - every failure is reported, none is fatal
        res.status = StepStatus.FAILED
        res.message = f"{type(exc).__name__}: {exc}"
        res.data["traceback"] = traceback.format_exc()
    res.seconds = time.perf_counter() - t0
    tail = f" ({res.message})" if res.message else ""
    nf = len(res.files)
    files = f", {nf} file{'s' if nf != 1 else ''}" if nf else ""
    print(f"{str(res.status):<8} {res.seconds:6.1f} s{files}{tail}", file=stream, flush=True)
    return res


__all__ = ["Context", "Step", "StepResult", "StepStatus", "relative", "run_step"]
