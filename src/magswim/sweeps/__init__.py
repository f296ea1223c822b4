"""Parameter sweeps of the exact gait (layer 7: depends on theory and the solvers).

:func:`sweep` (:mod:`~magswim.sweeps.run`) evaluates a lazily described grid
(:mod:`~magswim.sweeps.grid`) in chunks on local processes or a Dask cluster
(:mod:`~magswim.sweeps.executors`), saves each finished chunk as a region of a Zarr store with
a checksum (:mod:`~magswim.sweeps.store`; variables in :mod:`~magswim.sweeps.storage`), and
checks a sweep's size before it starts (:mod:`~magswim.sweeps.estimate`).
"""

from magswim.sweeps.grid import DIMENSIONLESS_AXES, PHYSICAL_AXES
from magswim.sweeps.run import SweepInterrupted, sweep
from magswim.sweeps.storage import open_sweep, status_summary
from magswim.sweeps.store import export

__all__ = [
    "DIMENSIONLESS_AXES",
    "PHYSICAL_AXES",
    "SweepInterrupted",
    "export",
    "open_sweep",
    "status_summary",
    "sweep",
]
