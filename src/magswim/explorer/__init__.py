"""The interactive explorer: ``magswim explore`` in the browser, or inline in Jupyter.

:func:`app` returns the explorer as a Panel object (display it in a notebook cell, or serve it);
:func:`serve` serves it. The numbers and curves are computed by :mod:`magswim.explorer.compute`
(no web library); the page is :mod:`magswim.explorer.page`, which imports Panel and Bokeh (the
``explore`` extra: ``pip install "magswim[explore]"``) and is imported only when called, so that
``import magswim`` and the command line stay fast.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import TYPE_CHECKING, Any

from magswim.errors import MagswimError

if TYPE_CHECKING:  # pragma: no cover
    from magswim.parameters.device import Device


#: What to run when Panel or Bokeh is missing.
INSTALL_HINT = 'pip install "magswim[explore]"'


def require_panel() -> None:
    """Raise :class:`~magswim.errors.MagswimError` saying how to install the explorer's web
    libraries (Panel, Bokeh) when one is missing."""
    missing = [m for m in ("panel", "bokeh") if importlib.util.find_spec(m) is None]
    if missing:
        raise MagswimError(
            f"the explorer needs {' and '.join(missing)}, which "
            f"{'is' if len(missing) == 1 else 'are'} not installed: "
            f"install it with {INSTALL_HINT}"
        )


def app(device: Device | str | Path | None = None, **kwargs: Any) -> Any:  # noqa: ANN401
    """The explorer as a Panel object (``panel.Row``); its ``.explorer`` attribute is the
    :class:`magswim.explorer.page.Explorer`.

    Parameters
    ----------
    device
        A :class:`~magswim.parameters.device.Device`, a preset name or a device file: the page
        starts in physical units with its values. ``None``: the dimensionless start.
    **kwargs
        ``frequency`` [Hz], ``alpha``, ``beta``, ``eps``, ``omega`` [1/t_m]: the starting point.

    Examples
    --------
    In a notebook cell (``panel`` installed)::

        import magswim.explorer
        magswim.explorer.app()                    # dimensionless: alpha, beta, eps, omega
        magswim.explorer.app("example")           # a device in physical units
    """
    require_panel()
    from magswim.explorer.page import app as _app

    return _app(device, **kwargs)


def serve(device: Device | str | Path | None = None, **kwargs: Any) -> None:  # noqa: ANN401
    """Serve the explorer (``port``, ``address``, ``show``, ``frequency``; see
    :func:`magswim.explorer.page.serve`) until interrupted."""
    require_panel()
    from magswim.explorer.page import serve as _serve

    _serve(device, **kwargs)


__all__ = ["INSTALL_HINT", "app", "require_panel", "serve"]
