"""Swimmer and field parameters (the lowest layer of magswim)."""

from magswim.parameters.field import CustomField, Field, OscillatingField
from magswim.parameters.swimmer import (
    DimensionlessGroups,
    Swimmer,
    dimensionless_groups,
    drag_coefficient,
)

__all__ = [
    "CustomField",
    "DimensionlessGroups",
    "Field",
    "OscillatingField",
    "Swimmer",
    "dimensionless_groups",
    "drag_coefficient",
]
