"""Swimmer and field parameters, and the SI <-> dimensionless converter (the lowest layer)."""

from magswim.parameters import units
from magswim.parameters.field import CustomField, Field, FourierField, OscillatingField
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
    "FourierField",
    "OscillatingField",
    "Swimmer",
    "dimensionless_groups",
    "drag_coefficient",
    "units",
]
