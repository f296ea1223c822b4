"""Suite-wide settings: the test suite runs in parallel under pytest-xdist (``make test`` passes
``-n auto --dist loadgroup``), so

* every test that uses a module- or class-scoped fixture is put in one xdist group per module
  (``xdist_group``): the module's fixture is computed once, on one worker, and the tests that
  share a stateful fixture (the browser tests' one page) run in order there. Every other test is
  handed to whichever worker is free.
* each test writes under its own ``tmp_path`` (per worker: ``pytest-of-USER/popen-gwN``); the
  servers bind port 0 or a free port, so two workers never share a file or a port.

Nothing here changes what a test checks.
"""

from __future__ import annotations

import pytest

#: Fixture scopes computed once for the tests that share them.
SHARED_SCOPES = ("module", "class", "package")


def _uses_shared_fixture(item: pytest.Item) -> bool:
    info = getattr(item, "_fixtureinfo", None)
    if info is None:
        return False
    for defs in info.name2fixturedefs.values():
        if any(d.scope in SHARED_SCOPES for d in defs):
            return True
    return False


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """One xdist group per module for the tests that share a module-scoped fixture."""
    for item in items:
        if _uses_shared_fixture(item) and not item.get_closest_marker("xdist_group"):
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::", 1)[0]))
