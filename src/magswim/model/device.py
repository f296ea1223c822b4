"""The equations of motion of a device file: :class:`~magswim.parameters.device.Device` ->
:class:`~magswim.model.chain.ChainModel`, with the joint law of each joint."""

from __future__ import annotations

from magswim.model.chain import ChainModel
from magswim.model.joints import JointLaw, LinearSpring
from magswim.model.spring_mechanism import PreloadedSpring
from magswim.parameters.device import Device, Joint


def joint_law(joint: Joint) -> JointLaw:
    """A linear torsion spring ``tau = -k phi``, or the Fig. 4 pre-loaded spring."""
    if joint.stiffness is not None:
        return LinearSpring(joint.stiffness)
    return PreloadedSpring(joint.k_tilde, joint.l0, joint.b)  # type: ignore[arg-type]


def device_model(device: Device, frequency: float | None = None) -> ChainModel:
    """The model of ``device`` driven at ``frequency`` [Hz] (default: the file's frequency),
    in the file's waveform (a :class:`~magswim.parameters.field.FourierField`) when it gives one.

    Examples
    --------
    >>> from magswim.parameters.device import load_device
    >>> m = device_model(load_device("example"), 14.6)
    >>> m.n_links, round(m.period, 6)
    (2, 0.068493)
    """
    return ChainModel(
        device.swimmer(),
        device.fourier_field(frequency)
        if device.field.has_waveform
        else device.oscillating_field(frequency),
        tuple(joint_law(j) for j in device.joints),
    )


__all__ = ["device_model", "joint_law"]
