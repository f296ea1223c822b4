"""The figure registry of the report (magswim.paper.report.registry)."""

from magswim.paper.figures import fig1, fig2, fig3_exact
from magswim.paper.report import registry

#: The figure modules the issue asks for (issue 5 item 4), by paper panel.
EXPECTED_FIGURE_MODULES = {
    "fig1": {"1b", "1c"},
    "fig2": {"2a", "2b"},
    "fig2c": {"2c"},
    "fig3": {"3"},
    "fig3_exact": {"3"},
    "fig4": {"4"},
}


def test_registry_covers_every_panel_of_the_paper():
    assert registry.registry_panels() == set(registry.PAPER_PANELS)
    assert {f.key: set(f.panels) for f in registry.FIGURES} == EXPECTED_FIGURE_MODULES
    headings = [f.heading for f in registry.FIGURES]
    assert len(headings) == len(set(headings))
    # each key names its figure module, whose make() the spec calls
    for f in registry.FIGURES:
        assert f.make.__name__ == f"make_{f.key}"


def test_captions_state_the_figure_modules_values(monkeypatch):
    by_key = {f.key: f for f in registry.FIGURES}
    text = by_key["fig1"].caption_text()
    g = fig1.fig1_groups()
    assert "$k=0.3$" in text and f"{g.alpha:.3g}" in text and "t_m" in text
    assert f"$\\varepsilon = {fig2.EPS:g}$" in by_key["fig2"].caption_text()
    # computed, not typed in: a changed constant shows in the caption
    monkeypatch.setattr(fig3_exact, "EPS", 0.25)
    assert "0.25" in by_key["fig3_exact"].caption_text()
    assert by_key["fig4"].caption_text() == by_key["fig4"].caption
