"""``magswim.theory.symbolic``: one namespace over the three modules of the derivation."""

from __future__ import annotations

from magswim.theory import symbolic, symbolic_expansion, symbolic_optima, symbolic_scales


def test_every_name_is_the_submodules_object():
    parts = (symbolic_expansion, symbolic_optima, symbolic_scales)
    for name in symbolic.__all__:
        owners = [m for m in parts if name in m.__all__]
        assert len(owners) == 1, name  # defined once
        assert getattr(symbolic, name) is getattr(owners[0], name)
    # every public name of the parts is re-exported
    assert set().union(*(m.__all__ for m in parts)) == set(symbolic.__all__)
