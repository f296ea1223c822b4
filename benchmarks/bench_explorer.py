"""Update latency of the explorer (``magswim explore``): the server-side work of one change.

Run: ``.venv/bin/python benchmarks/bench_explorer.py``. For a set of points (alpha, beta, eps,
omega) it times, each the median over the points:

* baseline: one bare ``periodic_gait`` call at the point (the unbatched exact solve);
* baseline: the 40-point exact curve as 40 separate ``periodic_gait`` calls (a per-point script);
* ``compute.snapshot`` with a new (alpha, beta, eps): the point, the batched 40-point curve and
  the 48 animation frames;
* ``compute.snapshot`` with a new omega only (the curve is cached by alpha, beta, eps);
* ``Explorer.refresh``: read the widgets, compute, and write every Bokeh model of the page (what
  the server does per change before it sends the diff to the browser), new (alpha, beta, eps).

Everything runs with one BLAS thread, as ``magswim explore`` sets (``page.limit_blas_threads``).
The budget is 200 ms per update; the page adds a 30 ms debounce (``page.DEBOUNCE_S``) and the
browser's round trip, which this does not measure.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from magswim.explorer import compute
from magswim.gait.periodic import periodic_gait
from magswim.model.chain import ChainModel

#: Points (alpha, beta, eps, omega): stable designs over the sliders' ranges.
POINTS = [
    (5.0, 0.0, 0.4, 2.2),
    (1.0, 0.0, 0.2, 1.0),
    (10.0, 0.3, 0.8, 4.0),
    (-2.7, 0.45, 0.4, 1.8),
    (3.0, -0.1, 1.0, 0.5),
    (8.0, 0.6, 1.5, 6.0),
    (0.5, 0.2, 0.6, 0.2),
    (6.0, 0.2, 0.8, 3.7),
]
BUDGET_S = 0.200


def best_of(fn, repeat: int = 3) -> float:  # noqa: ANN001
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    from magswim.explorer.page import Explorer, limit_blas_threads

    limit_blas_threads()  # as `magswim explore` does (baseline and explorer alike)
    compute.speed_map()  # once per server
    compute.snapshot(compute.dimensionless_inputs(alpha=4.0, beta=0.0, eps=0.4, omega=1.0))
    ex = Explorer()  # warm: imports, first solves
    rows: dict[str, list[float]] = {k: [] for k in ("bare", "pointwise", "new", "omega", "page")}
    for a, b, e, w in POINTS:
        inp = compute.dimensionless_inputs(alpha=a, beta=b, eps=e, omega=w)

        def bare(a=a, b=b, e=e, w=w) -> None:  # noqa: ANN001
            periodic_gait(ChainModel.dimensionless(alpha=a, beta=b, eps=e, omega=w))

        def pointwise(a=a, b=b, e=e) -> None:  # noqa: ANN001
            for wk in compute.curve_frequencies(a, b):
                periodic_gait(ChainModel.dimensionless(alpha=a, beta=b, eps=e, omega=wk),
                              raise_on_failure=False)  # fmt: skip

        def new(inp=inp) -> None:  # noqa: ANN001
            compute._curve.cache_clear()
            compute.snapshot(inp)

        def omega_only(inp=inp) -> None:  # noqa: ANN001
            compute.snapshot(inp)  # the curve of (alpha, beta, eps) is cached by now

        # the widgets take the point (each change updates the page at once, untimed here: no
        # event loop); then one update is timed from a cold curve cache
        ex.alpha.value, ex.beta.value, ex.eps.value, ex.omega.value = a, b, e, w

        def page() -> None:
            compute._curve.cache_clear()
            assert ex.refresh()

        rows["bare"].append(best_of(bare))
        rows["pointwise"].append(best_of(pointwise, repeat=1))
        rows["new"].append(best_of(new))
        rows["omega"].append(best_of(omega_only))
        rows["page"].append(best_of(page))
        print(f"  point alpha={a:5.2f} beta={b:5.2f} eps={e:4.2f} omega={w:4.2f}: "
              + ", ".join(f"{k} {v[-1] * 1e3:.1f} ms" for k, v in rows.items()))  # fmt: skip
        assert ex.error == "", ex.error
        assert ex.snapshot.inputs.alpha == a, "the page did not update"
    med = {k: statistics.median(v) for k, v in rows.items()}
    worst = {k: max(v) for k, v in rows.items()}
    base = med["bare"]
    import os

    load = os.getloadavg()[0]
    print(f"explorer update latency, median (max) over {len(POINTS)} points "
          f"(baseline: one bare periodic_gait call); load average {load:.1f} "
          f"on {os.cpu_count()} CPUs")  # fmt: skip
    labels = {
        "bare": "baseline: one periodic_gait call",
        "pointwise": f"baseline: {compute.CURVE_POINTS} periodic_gait calls (curve)",
        "new": "snapshot, new alpha/beta/eps",
        "omega": "snapshot, new omega only",
        "page": "Explorer.refresh (page update)",
    }
    for k, label in labels.items():
        print(f"  {label:42s} {med[k] * 1e3:8.1f} ms ({worst[k] * 1e3:7.1f})  "
              f"x{med[k] / base:6.1f} of the baseline")  # fmt: skip
    print(f"  batched curve vs per-point curve: the snapshot takes "
          f"{med['new'] / med['pointwise']:.2f} x the per-point curve alone")  # fmt: skip
    ok = worst["page"] <= BUDGET_S
    print(f"page update within the {BUDGET_S * 1e3:.0f} ms budget at every point: {ok} "
          f"(worst {worst['page'] * 1e3:.1f} ms)")  # fmt: skip


#: In the page: a finder through shadow roots, and the time of the Enter key.
SETUP_JS = """() => {
  window.__find = (root, sel) => { const h = root.querySelector(sel); if (h) return h;
    for (const e of root.querySelectorAll('*')) {
      if (e.shadowRoot) { const f = window.__find(e.shadowRoot, sel); if (f) return f; } }
    return null; };
  document.addEventListener('keydown', (ev) => {
    if (ev.key === 'Enter') { window.__t0 = performance.now(); } }, true);
}"""
#: Resolves with the milliseconds from the Enter key to the first animation frame at which the
#: page shows omega = the text typed.
WATCH_JS = """(text) => new Promise(resolve => {
  const check = () => { const c = window.__find(document, '.magswim-omega');
    if (c && c.textContent.trim() === text && window.__t0 !== undefined) {
      resolve(performance.now() - window.__t0); } else { requestAnimationFrame(check); } };
  check();
})"""


def browser_latency(n: int = 12) -> list[float] | None:
    """End to end in headless Chromium (when Playwright and a ``chromium`` are there): seconds
    from typing a new omega (Enter) to the page showing its numbers, for ``n`` values; the
    server is ``magswim explore`` in a subprocess. ``None`` without a browser."""
    import os
    import shutil
    import socket
    import subprocess
    import sys
    import urllib.request

    exe = os.environ.get("MAGSWIM_CHROMIUM") or shutil.which("chromium")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        return None
    if not exe:
        return None
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = subprocess.Popen(
        [sys.executable, "-m", "magswim.cli.main", "explore", "--port", str(port),
         "--address", "127.0.0.1", "--no-browser"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    url = f"http://127.0.0.1:{port}/"
    try:
        for _ in range(300):
            try:
                urllib.request.urlopen(url, timeout=2).close()
                break
            except OSError:
                time.sleep(0.2)
        with sync_playwright() as pw:
            b = pw.chromium.launch(executable_path=exe, headless=True, args=["--no-sandbox"])
            page = b.new_page(viewport={"width": 1400, "height": 900})
            page.goto(url)
            page.locator(".magswim-V_norm").first.wait_for(timeout=60_000)
            # in the page: from the Enter key to the frame that shows the new number
            page.evaluate(SETUP_JS)
            box = page.locator(".magswim-input-omega input").first
            out = []
            for k, w in enumerate(np.linspace(1.0, 4.0, n + 1)):
                text = repr(float(round(w, 3)))
                page.evaluate("() => { window.__t0 = undefined; }")
                box.fill(text)
                box.press("Enter")
                ms = page.evaluate(WATCH_JS, text)
                if k:  # the first change warms the page
                    out.append(ms / 1e3)
            b.close()
        return out
    finally:
        proc.terminate()
        proc.wait(timeout=10)


if __name__ == "__main__":
    main()
    lat = browser_latency()
    if lat is None:
        print("browser latency: skipped (no Playwright or no chromium)")
    else:
        print(f"browser, Enter on a typed omega -> new numbers drawn (30 ms debounce included): "
              f"median {statistics.median(lat) * 1e3:.0f} ms, max {max(lat) * 1e3:.0f} ms "
              f"over {len(lat)} changes")  # fmt: skip
