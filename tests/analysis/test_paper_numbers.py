"""The registry of the paper's numbers (magswim.analysis.paper_numbers)."""

import importlib.util

import pytest

from magswim.analysis import paper_numbers as pn


def test_digits_tolerance():
    assert pn.digits_tolerance("0.523") == pytest.approx(5e-4)
    assert pn.digits_tolerance("~-2.7") == pytest.approx(0.05)
    assert pn.digits_tolerance("60%") == pytest.approx(0.5)


def test_model_level_numbers_agree_with_the_print():
    # These use only the model, the spring derivation and the data: they must agree now.
    keys = [
        n.key
        for n in pn.PAPER_NUMBERS
        if n.key.startswith(("t_m", "phi_", "eq4", "eq5", "eq6", "spring", "table_I_eps"))
    ]
    assert len(keys) == 19
    rows = {r.key: r for r in pn.evaluate_all(tuple(n for n in pn.PAPER_NUMBERS if n.key in keys))}
    assert all(r.status == "agrees" for r in rows.values()), {
        k: (r.computed, r.value) for k, r in rows.items() if r.status != "agrees"
    }


def test_t_k_coefficient_agrees():
    row = pn.evaluate(next(n for n in pn.PAPER_NUMBERS if n.key == "t_k_coefficient"))
    assert row.status == "agrees" and row.computed == pytest.approx(1 / 12, rel=1e-9)


def test_missing_module_gives_missing_row():
    n = pn.PaperNumber(
        "x",
        "q",
        "w",
        "1",
        1.0,
        0.1,
        "r",
        "m",
        lambda: __import__("magswim.analysis.no_such_module"),
    )
    row = pn.evaluate(n)
    assert row.status == "missing" and "no_such_module" in row.message


def test_differing_value_is_flagged_not_hidden():
    n = pn.PaperNumber("x", "q", "w", "0.523", 0.523, 5e-4, "digits", "m", lambda: 0.5246)
    row = pn.evaluate(n)
    assert row.status == "differs"
    assert row.relative_difference == pytest.approx((0.5246 - 0.523) / 0.523)


@pytest.mark.skipif(
    importlib.util.find_spec("magswim.analysis.designs") is None,
    reason="magswim.analysis.designs not written yet",
)
def test_no_number_is_missing_once_designs_exists():
    rows = pn.evaluate_all()
    assert [r.key for r in rows if r.status in ("missing", "failed")] == []
