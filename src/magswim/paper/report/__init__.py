"""``magswim reproduce``: the whole paper, end to end, as one report.

:func:`reproduce` runs every step of :data:`STEPS` in order, printing one progress line per step
with its timing, and writes into the output directory:

* every figure of the paper (registry :data:`FIGURES`), PNG + PDF;
* Table I (:mod:`magswim.paper.table_one`): ``table1.md``, ``table1.csv``, with the exact model at
  the experiments' field ratios ``eps``;
* the check of the displacement bound over every design (:mod:`magswim.paper.bound_check`);
* every number the paper states beside magswim's value (:mod:`magswim.paper.numbers`):
  ``paper_numbers.md``, ``.csv``, ``.json``;
* the Fig. 4 spring that realises case III (:mod:`magswim.design.spring`): ``spring_design.md``;
* the errata (``magswim/paper/data/errata.md``), copied as ``paper-errata.md``;
* the animation ``movie.gif`` (:mod:`magswim.plotting.animation`), in the model's units;
* ``report.md`` (mathematics as Unicode) and ``report.html`` (mathematics as MathML, offline),
  with the magswim version, git commit, date and command, and ``steps.json``.

A step that raises is **failed** (in the progress line, the report and the exit status).

The package's modules: :mod:`~magswim.paper.report.registry` (the figures),
:mod:`~magswim.paper.report.engine` (a step and its result), :mod:`~magswim.paper.report.steps`
(the steps), :mod:`~magswim.paper.report.claims` (the closed forms the prose states, by SymPy),
:mod:`~magswim.paper.report.render` (Markdown and HTML), :mod:`~magswim.paper.report.provenance`
(version, commit, date; the package attribute ``provenance`` is that module, not its
function) and :mod:`~magswim.paper.report.driver` (:func:`reproduce`).
"""

from magswim.paper.report.driver import ReproduceResult, reproduce, write_report
from magswim.paper.report.engine import Context, Step, StepResult, StepStatus
from magswim.paper.report.provenance import Provenance
from magswim.paper.report.registry import (
    FIGURES,
    PAPER_PANELS,
    PAPER_REFERENCE,
    FigureSpec,
    registry_panels,
)
from magswim.paper.report.render import build_markdown, markdown_to_html
from magswim.paper.report.steps import STEPS, default_errata, figure_step

__all__ = [
    "FIGURES",
    "PAPER_PANELS",
    "PAPER_REFERENCE",
    "STEPS",
    "Context",
    "FigureSpec",
    "Provenance",
    "ReproduceResult",
    "Step",
    "StepResult",
    "StepStatus",
    "build_markdown",
    "default_errata",
    "figure_step",
    "markdown_to_html",
    "registry_panels",
    "reproduce",
    "write_report",
]
