"""Equations of motion of the swimmer (layer 2: depends only on :mod:`magswim.parameters`)."""

from magswim.model.chain import ChainModel
from magswim.model.joints import CallableJoint, JointLaw, LinearSpring

__all__ = ["CallableJoint", "ChainModel", "JointLaw", "LinearSpring"]
