"""Process-wide switches set by the console script (no imports: read at the lowest layer).

``PINT_WITHOUT_DASK``: import pint with Dask hidden, so that pint's compat layer skips its
``import dask.base`` (~75 ms, a third of pint's import; issue 27, start-up). pint then has no Dask
support in the process (``Quantity.compute`` on a Dask array fails); a real Dask import later
works as usual. Set only by :func:`magswim.cli.main.main` run as the console script, whose process
never puts a Dask array in a pint quantity; a library user keeps pint as installed.
"""

PINT_WITHOUT_DASK = False
