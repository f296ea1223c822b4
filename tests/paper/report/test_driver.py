"""`magswim reproduce` (magswim.paper.report.driver): every artefact, the completeness of the
registries, failures, what the page shows."""

import io
import json
import re

import pytest

from magswim.cli.commands._output import SCHEMA_VERSION, violations
from magswim.cli.main import main
from magswim.paper import numbers as pn
from magswim.paper import report
from magswim.paper.report import steps as report_steps


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    stream = io.StringIO()
    res = report.reproduce(out, quick=True, stream=stream)
    return res, stream.getvalue()


def test_progress_has_one_line_per_step_with_timing(run):
    res, text = run
    lines = text.strip().splitlines()
    assert len(lines) == len(report.STEPS) + 1
    for line in lines:
        assert re.search(r"\b(ok|failed)\s+\d+\.\d s", line), line


def test_every_artefact_exists(run):
    res, _ = run
    out = res.out
    for name in ("report.md", "report.html", "steps.json"):
        assert (out / name).stat().st_size > 0
    steps = json.loads((out / "steps.json").read_text())  # the output convention, docs/output.md
    assert steps["command"] == "reproduce" and violations(steps) == []
    assert [s["key"] for s in steps["steps"]] == [s.key for s in res.steps]
    for step in res.steps:
        for p in step.files:
            assert p.exists() and p.stat().st_size > 0, p
    by_key = {s.key: s for s in res.steps}
    for spec in report.FIGURES:
        s = by_key[spec.key]
        assert s.ok, (spec.key, s.message)
        suffixes = sorted(p.suffix for p in s.files)
        assert ".png" in suffixes and ".pdf" in suffixes
    for key in ("animation",):
        assert by_key[key].ok, by_key[key].message
    assert (out / "movie.gif").exists()
    assert (out / "table1.md").exists() and (out / "paper_numbers.json").exists()
    # Every image and link of the report resolves to a file of the output directory.
    md = (out / "report.md").read_text()
    targets = re.findall(r"\]\(([^)\s]+)\)", md)
    assert targets
    for t in targets:
        assert (out / t).exists(), t
    html = (out / "report.html").read_text()
    assert html.count("<img") == md.count("![")
    assert "<table>" in html


def test_table_of_paper_numbers_is_complete(run):
    res, _ = run
    doc = json.loads((res.out / "paper_numbers.json").read_text())
    assert violations(doc) == [] and doc["schema_version"] == SCHEMA_VERSION  # docs/output.md
    rows = doc["numbers"]
    assert [r["key"] for r in rows] == [n.key for n in pn.load_numbers()]
    for r in rows:
        assert r["status"] in ("agrees", "differs")
        assert r["printed"] and r["method"]
        assert r["computed"] is not None and r["difference"] is not None
        assert (r["relative_difference"] is None) == (r["value"] == 0)
    table = (res.out / "paper_numbers.md").read_text()
    assert table.count("\n") == len(rows) + 2  # header, rule, one line per number
    assert "failed" not in {r["status"] for r in rows}


def test_report_embeds_the_sections(run):
    res, _ = run
    md = (res.out / "report.md").read_text()
    for heading in (
        "## Figures",
        "## Table I",
        "## Displacement bound X* over all designs",
        "## Numbers stated in the paper",
        "## Fig. 4 spring",
        "## Errata",
        "## Animation",
        "## Status",
    ):
        assert heading in md
    assert res.complete, [(s.key, s.message) for s in res.failed]
    # one heading per figure: no two sections share a title
    headings = re.findall(r"^#+ .*$", md, flags=re.M)
    assert len(headings) == len(set(headings))
    # provenance: version, commit, date and the command
    assert "- magswim " in md and "commit " in md and "UTC" in md
    assert "`magswim reproduce --out " in md and "--quick" in md
    # the paper cited by its reference, not by a development path
    assert "Phys. Rev. E" in md and "shared/seed" not in md
    # mathematics: Unicode in Markdown, MathML in HTML, no raw SymPy or ASCII eps^2
    assert "ε²" in md and "$" not in md and "k_tilde" not in md
    html = (res.out / "report.html").read_text()
    assert "<math" in html and "MATHSPAN" not in html and "<script" not in html
    # the caveat on the experiments' eps with the exact model beside the leading order
    assert "Caveat" in md and "1.16" in md


def test_failing_figure_is_reported_and_exit_status_nonzero(tmp_path, monkeypatch, capsys):
    def broken(out, quick):
        raise ImportError("cannot import name 'make'")  # an ImportError is a bug: failed

    ghost = report.FigureSpec("ghost", ("9z",), "Fig. 9z", broken, "a broken figure")
    steps = (report.Step("ghost", "figure 9z (ghost)", report.figure_step(ghost)),)
    res = report.reproduce(tmp_path / "a", quick=True, steps=steps, stream=io.StringIO())
    assert not res.complete and res.steps[0].status is report.StepStatus.FAILED
    assert "ImportError" in res.steps[0].message
    monkeypatch.setattr(report_steps, "STEPS", steps)
    rc = main(["reproduce", "--out", str(tmp_path / "b"), "--quick"])
    captured = capsys.readouterr()
    assert rc == 1
    assert "failed" in captured.out and "ghost" in captured.err
    assert "FAILED" in (tmp_path / "b" / "report.md").read_text()


def test_failing_step_is_reported(tmp_path):
    def boom(ctx, res):
        raise RuntimeError("kaput")

    res = report.reproduce(
        tmp_path, steps=(report.Step("boom", "boom", boom),), stream=io.StringIO()
    )
    assert res.steps[0].status is report.StepStatus.FAILED and "kaput" in res.steps[0].message
    assert "FAILED" in (tmp_path / "report.md").read_text()


def test_errata_included_when_present(tmp_path):
    errata = tmp_path / "errata.md"
    errata.write_text("# Errata\n\n- eq. (9): printed 0.523, derived 0.5246\n")
    step = next(s for s in report.STEPS if s.key == "errata")
    res = report.reproduce(tmp_path / "o", errata=errata, steps=(step,), stream=io.StringIO())
    assert res.complete
    md = (tmp_path / "o" / "report.md").read_text()
    assert "printed 0.523, derived 0.5246" in md
    assert (tmp_path / "o" / "paper-errata.md").exists()


def test_report_page_shows_every_image_at_one_scale(run):
    # issue 28: images were shown at their native pixel width, so the 3.6 in fig2c showed its
    # 9 pt text at about twice the size of the 10.5 in fig1's. Each <img> now has a width in %
    # of the column, proportional to the figure's width in inches (pixels / PNG resolution).
    from PIL import Image

    res, _ = run
    page = (res.out / "report.html").read_text()
    imgs = re.findall(r'<img [^>]*src="([^"]+)" style="width:([\d.]+)%"', page)
    assert len(imgs) == page.count("<img") == len(report.FIGURES) + 1  # + the movie
    inches = {}
    for src, _ in imgs:
        with Image.open(res.out / src) as im:
            dpi = im.info.get("dpi")
            inches[src] = im.size[0] / dpi[0] if dpi else res_width_in(res)
    # one percentage per inch for every image, that of the widest; 0.1 %: the attribute's
    # rounding
    widest = max(inches, key=inches.get)
    per_inch = float(dict(imgs)[widest]) / inches[widest]
    for src, pct in imgs:
        assert float(pct) == pytest.approx(per_inch * inches[src], abs=0.1), src
    assert max(float(p) for _, p in imgs) <= 100.0


def res_width_in(res):
    """The movie's width [in]: the step records it (a GIF stores no resolution)."""
    return next(s for s in res.steps if s.key == "animation").data["width_in"]


def test_report_page_sets_table_widths(run):
    # issue 28: the numbers table overflowed the column and the errata's "derived" column was
    # squeezed: the wide tables get a fixed layout at the column's width with column widths
    res, _ = run
    page = (res.out / "report.html").read_text()
    tables = re.findall(r"<table[^>]*>.*?</table>", page, flags=re.S)
    wide = [t for t in tables if t.startswith('<table class="wide">')]
    assert len(wide) >= 3  # Table I, the paper's numbers, the errata
    for t in wide:
        shares = [float(w) for w in re.findall(r'<col style="width:([\d.]+)%">', t)]
        ncols = len(re.findall(r"<th\b", t.split("</tr>")[0]))
        assert len(shares) == ncols and sum(shares) == pytest.approx(100, abs=0.5)
    assert "table.wide{width:100%;table-layout:fixed}" in page
    # the errata table: the "derived" column (long prose) is the widest
    errata = next(t for t in wide if "<th>derived</th>" in t)
    shares = [float(w) for w in re.findall(r'<col style="width:([\d.]+)%">', errata)]
    heads = re.findall(r"<th>(.*?)</th>", errata)
    assert heads[int(max(range(len(shares)), key=shares.__getitem__))] == "derived"


def test_report_prose_states_computed_closed_forms(run):
    # issue 22: pi/10, pi/8, 3/5, the experiments' eps range and L = 2l were literals in the
    # prose; they are computed (claims, SymPy). Independent values: pi/5 and pi/4 per l (the
    # hand derivation in bound_check's docstring, checked numerically in test_bound_check),
    # L = 2l for two unit links, and b_y/b_x of the packaged data (10.3/8.9, 10/9.5).
    res, _ = run
    md = (res.out / "report.md").read_text()
    assert "π/10" in md and "π/8" in md and "β ≥ 3/5" in md and "β ≤ 0" in md
    assert f"{10.0 / 9.5:.2f}" in md and f"{10.3 / 8.9:.2f}" in md
    assert "L = 2l" in md
    # the animation is dimensionless, as `magswim animate` of a dimensionless run
    assert "times in tₘ" in md
