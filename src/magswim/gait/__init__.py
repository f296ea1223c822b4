"""Gait metrics: displacement per cycle ``X`` and mean speed ``V`` (layer 4)."""

from magswim.gait.marching import march_gait
from magswim.gait.measure import GAIT_METHODS, measure_gait
from magswim.gait.periodic import periodic_gait
from magswim.gait.result import GaitResult

__all__ = ["GAIT_METHODS", "GaitResult", "march_gait", "measure_gait", "periodic_gait"]
