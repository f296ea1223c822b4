"""Experimental data of Table I and the comparison table (magswim.analysis.experiments)."""

import math

import pytest

from magswim.analysis import experiments as ex


def test_packaged_data_has_both_experiments_with_sources():
    rows = {e.key: e for e in ex.load_experiments()}
    assert set(rows) == {"dreyfus", "pak"}
    assert rows["dreyfus"].references == "[4, 13]"
    assert rows["pak"].references == "[5]"
    src = ex.load_sources()
    for ref in ("[4]", "[5]", "[13]"):
        assert ref in src["references"] and src["references"][ref]["citation"]
    for e in rows.values():
        assert e.sources
        assert e.L_um > 0 and e.f_x_Hz > 0 and e.f_v_Hz > 0


def test_eps_recomputed_from_field_components_matches_print():
    # Table I prints eps rounded to 2 decimals: agreement within half a unit of the last digit.
    for e in ex.load_experiments():
        assert abs(e.eps - e.eps_printed) <= 0.005


def test_derived_dimensional_values():
    e = {e.key: e for e in ex.load_experiments()}["pak"]
    # V* = (V*/(eps^2 L f_v)) eps^2 L f_v, by hand from the table's numbers.
    assert e.V_star_um_s == pytest.approx(0.093 * (10 / 9.5) ** 2 * 5.8 * 35, rel=1e-12)
    assert e.X_star == pytest.approx(0.149 * (10 / 9.5) ** 2, rel=1e-12)


def test_bounds_from_per_link_values():
    # L = 2 l: X*/(eps^2 L) is half of X/(eps^2 l); V/(L f) = X/L with X = 2 pi V/omega.
    b = ex.bounds_from(0.62, -2.7, 0.45, 1.82, 0.0873, "test")
    assert b.X_star_norm == pytest.approx(0.31)
    assert b.V_star_norm == pytest.approx(math.pi * 0.0873 / 1.82)
    assert b.f_v_t_m == pytest.approx(1.82 / (2 * math.pi))


def test_table_reports_missing_model_row_explicitly(monkeypatch):
    def missing():
        raise ImportError("no designs")

    monkeypatch.setattr(ex, "model_bounds", missing)
    t = ex.comparison_table()
    assert t.model is None and t.missing == "no designs"
    md = t.to_markdown()
    assert "MISSING" in md and "no designs" in md
    assert len(t.as_records()) == 3


def test_table_with_model_bounds(monkeypatch):
    b = ex.bounds_from(0.62, -2.7, 0.45, 1.82, 0.0873, "test")
    monkeypatch.setattr(ex, "model_bounds", lambda: b)
    t = ex.comparison_table()
    recs = t.as_records()
    assert recs[-1]["X*/(eps^2 L)"] == "0.310"
    # Each experiment's fraction of the bound: the paper's 'below the optimal values'.
    for r, e in zip(recs[:-1], t.experiments, strict=True):
        assert float(r["X*/X*_model"]) == pytest.approx(e.X_star_norm / 0.31, abs=0.005)
        assert float(r["X*/X*_model"]) < 1 and float(r["V*/V*_model"]) < 1


def test_model_row_from_designs_agrees_with_paper():
    pytest.importorskip("magswim.analysis.designs")
    b = ex.model_bounds()
    # Table I prints 0.31, 0.15 and 0.29/t_m: agreement to half a unit of the last digit.
    assert b.X_star_norm == pytest.approx(0.31, abs=0.005)
    assert b.V_star_norm == pytest.approx(0.15, abs=0.005)
    assert b.f_v_t_m == pytest.approx(0.29, abs=0.005)


def test_model_row_agrees_with_designs_table_one_row():
    pytest.importorskip("magswim.analysis.designs")
    b = ex.model_bounds()
    row = b.extra["designs_table_one_row"]
    # Two assemblies of the same row from the same designs (bounds_from here, table_one_row in
    # designs): identical formulas, so equal to rounding.
    assert b.X_star_norm == pytest.approx(row["X_star_norm"], rel=1e-12)
    assert b.V_star_norm == pytest.approx(row["V_star_norm"], rel=1e-12)
    assert b.f_v_t_m == pytest.approx(row["f_v_t_m"], rel=1e-12)
