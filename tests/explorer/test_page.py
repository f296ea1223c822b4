"""The explorer's page without a browser: widgets drive the numbers, invalid input is a message,
stale updates are dropped (magswim.explorer.page; the browser is tests/browser)."""

from __future__ import annotations

import asyncio

import pytest

pytest.importorskip("panel", reason="the explorer page needs panel (the explore extra)")

from magswim.explorer import app, compute  # noqa: E402
from magswim.explorer.page import DEBOUNCE_S, Explorer  # noqa: E402


def test_app_is_a_panel_object_with_its_explorer() -> None:
    import panel as pn

    layout = app()
    assert isinstance(layout, pn.layout.Panel)
    ex = layout.explorer
    assert ex.error == "" and ex.snapshot.point.status == compute.STABLE
    assert 'data-key="V_norm"' in ex.numbers.object


def test_a_widget_change_updates_the_numbers() -> None:
    ex = Explorer()
    ex.alpha.value = 3.0  # no event loop here: the update runs at once
    ref = compute.point(compute.dimensionless_inputs(alpha=3.0, beta=0, eps=0.4, omega=2.2))
    assert ex.snapshot.point.V_norm == pytest.approx(ref.V_norm, rel=1e-12)
    assert f"{ref.V_norm:.8g}" in ex.numbers.object
    assert list(ex.map_point.data["alpha"]) == [3.0]
    assert list(ex.curve_point.data["omega"]) == [2.2]


def test_invalid_input_is_a_message_and_the_last_plots_stay() -> None:
    ex = Explorer("example")
    assert ex.units.value == "physical" and ex.snapshot.inputs.physical
    before = ex.snapshot
    ex.physical_inputs["links.length"].value = "5 Hz"
    assert ex.message.visible and "wrong dimension" in ex.error and "link length" in ex.error
    assert ex.snapshot is before
    ex.physical_inputs["links.length"].value = "-3 um"
    assert "> 0" in ex.error
    ex.physical_inputs["links.length"].value = "10 um"
    assert not ex.message.visible and ex.error == ""


def test_units_toggle_keeps_the_swimmer() -> None:
    ex = Explorer("example", frequency=14.6)
    v_physical = ex.snapshot.point.V_norm
    ex.units.value = "dimensionless"
    # the sliders take the device's groups (alpha = 6, beta = 0.2, eps = 0.8; docs/units.md)
    assert (ex.alpha.value, ex.beta.value, ex.eps.value) == pytest.approx((6.0, 0.2, 0.8))
    assert ex.snapshot.point.V_norm == pytest.approx(v_physical, rel=1e-9)


def test_stale_updates_are_dropped() -> None:
    ex = Explorer()
    start = ex.updates

    async def drag() -> None:
        for a in (5.1, 5.2, 5.3, 5.4, 5.5):  # faster than the debounce: one drag
            ex.alpha.value = a
            await asyncio.sleep(0)
        await asyncio.sleep(DEBOUNCE_S * 4)
        await asyncio.sleep(0.5)

    asyncio.run(drag())
    # only the newest input was computed, and it is what the page shows
    assert ex.updates == start + 1
    assert ex.snapshot.inputs.alpha == 5.5
