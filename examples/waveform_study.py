"""The waveform study of docs/waveforms.md: the gain of the optimal field waveform over the best
sinusoid for the paper's optimal designs (cases I, II, III) and a three-link swimmer.

Run: ``.venv/bin/python examples/waveform_study.py [--part two-link|three-link|figures|all]``
(about 10 min on 2 cores; the results go to docs/images/waveform_study.json, the figures to
docs/images/waveform_*.png). ``--part figures`` redraws the figures from the JSON.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from magswim import theory
from magswim.design.optimum import leading_order_optimum
from magswim.design.waveform import leading_order_waveform, optimal_waveform
from magswim.parameters.device import parse_device

OUT = Path(__file__).resolve().parents[1] / "docs" / "images"
EPS = (0.1, 0.4, 0.8)
HARMONICS = (3, 7)
H_SCAN = (1, 3, 5, 7)

#: The three-link swimmer: three 10 um links, only the front one magnetised, equal springs.
THREE_LINK = """
name = "three-link"
[fluid]
viscosity = "1 mPa s"
[[links]]
length = "10 um"
c_t = "1.5 mPa s"
magnetic_moment = "0 A m^2"
[[links]]
length = "10 um"
c_t = "1.5 mPa s"
magnetic_moment = "0 A m^2"
[[links]]
length = "10 um"
c_t = "1.5 mPa s"
magnetic_moment = "1e-14 A m^2"
[[joints]]
stiffness = "1.875e-17 N m"
[[joints]]
stiffness = "1.875e-17 N m"
[field]
b_x = "5 mT"
b_y = "2 mT"
"""


def record(opt) -> dict:  # noqa: ANN001
    return {k: v for k, v in opt.as_dict().items() if k in (
        "omega", "V_norm", "V_norm_sinusoid", "omega_sinusoid", "gain", "by_cos", "by_sin",
        "max_abs_b_y", "rms_b_y", "floquet_max", "evaluations", "harmonics", "eps_max",
        "constraint")}  # fmt: skip


def two_link(results: dict) -> None:
    for case in ("I", "II", "III"):
        d = leading_order_optimum(case)
        res = results.setdefault(case, {"alpha": d.alpha, "beta": d.beta, "runs": []})
        vmax = theory.V_max_norm(alpha=d.alpha, beta=d.beta)
        res["leading_order"] = {}
        for h in range(1, 10):
            w, c, s, v = leading_order_waveform(alpha=d.alpha, beta=d.beta, harmonics=h)
            res["leading_order"][h] = {"gain": v / vmax, "by_sin": list(s), "by_cos": list(c),
                                       "omega": w}  # fmt: skip
        todo = {(e, h, "peak") for e in EPS for h in HARMONICS}
        todo |= {(0.4, h, "peak") for h in H_SCAN} | {(0.4, 3, "rms")}
        for eps, h, con in sorted(todo):
            t = time.perf_counter()
            opt = optimal_waveform(alpha=d.alpha, beta=d.beta, eps_max=eps, harmonics=h,
                                   constraint=con)  # fmt: skip
            res["runs"].append(record(opt) | {"seconds": time.perf_counter() - t})
            print(f"case {case} eps {eps} H {h} {con}: gain {opt.gain:.4f} "
                  f"({time.perf_counter() - t:.0f} s)", flush=True)  # fmt: skip


def three_link(results: dict) -> None:
    dev = parse_device(THREE_LINK, "three-link")
    res = results.setdefault("N3", {"runs": []})
    for h in (1, 3, 5):
        t = time.perf_counter()
        opt = optimal_waveform(device=dev, eps_max=0.4, harmonics=h)
        res["runs"].append(record(opt) | {"seconds": time.perf_counter() - t})
        print(f"N = 3 eps 0.4 H {h}: gain {opt.gain:.4f} ({time.perf_counter() - t:.0f} s)",
              flush=True)  # fmt: skip


def figures(results: dict) -> list[Path]:
    from magswim.plotting.style import COLORS, new_figure, save

    files = []
    names = {"I": "case I", "II": "case II", "III": "case III", "N3": "N = 3"}
    # gain against eps_max
    fig, ax = new_figure(width=5.0, height=3.2)
    a = ax[0, 0]
    for ci, case in enumerate(("I", "II", "III")):
        r = results[case]
        for hi, h in enumerate(HARMONICS):
            pts = sorted((x["eps_max"], x["gain"]) for x in r["runs"]
                         if x["harmonics"] == h and x["constraint"] == "peak")  # fmt: skip
            e, g = np.array(pts).T
            lo = r["leading_order"][str(h)]["gain"] if str(h) in r["leading_order"] else (
                r["leading_order"][h]["gain"])  # fmt: skip
            a.plot(np.r_[0.0, e], np.r_[lo, g], ["-", "--"][hi], marker="o", ms=3,
                   color=COLORS[ci], label=f"{names[case]}, H = {h}")  # fmt: skip
    a.axhline(
        16 / np.pi**2, color="0.4", lw=0.8, ls=":", label="(4/pi)^2: square wave's fundamental"
    )
    a.set_xlabel("eps_max = peak |b_y| / b_x   (0: leading order)")
    a.set_ylabel("gain V_opt / V_sinusoid")
    a.set_title("gain over the best sinusoid, peak limit")
    a.legend(fontsize=6, ncol=2)
    files += save(fig, OUT / "waveform_gain.png", pdf=False)
    # gain against H at eps_max = 0.4
    fig, ax = new_figure(width=5.0, height=3.0)
    a = ax[0, 0]
    for ci, case in enumerate(("I", "II", "III", "N3")):
        pts = sorted((x["harmonics"], x["gain"]) for x in results[case]["runs"]
                     if x["eps_max"] == 0.4 and x["constraint"] == "peak")  # fmt: skip
        h, g = np.array(pts).T
        a.plot(h, g, marker="o", ms=3, color=COLORS[ci], label=f"{names[case]}, eps_max = 0.4")
        if case != "N3":
            lo = results[case]["leading_order"]
            hh = sorted(int(k) for k in lo)
            a.plot(hh, [lo[str(k)]["gain"] if str(k) in lo else lo[k]["gain"] for k in hh], ":",
                   color=COLORS[ci], lw=0.9)  # fmt: skip
    a.axhline(16 / np.pi**2, color="0.4", lw=0.8, ls=":")
    a.set_xlabel("harmonics H")
    a.set_ylabel("gain")
    a.set_title("gain against H (dotted: leading order)")
    a.legend(fontsize=7)
    files += save(fig, OUT / "waveform_harmonics.png", pdf=False)
    # the optimal waveforms of case I at eps_max = 0.4
    fig, ax = new_figure(width=5.0, height=3.0)
    a = ax[0, 0]
    t = np.linspace(0, 1, 801)
    peak_runs = [
        x for x in results["I"]["runs"] if x["eps_max"] == 0.4 and x["constraint"] == "peak"
    ]
    for i, x in enumerate(sorted(peak_runs, key=lambda x: x["harmonics"])):
        n = np.arange(1, x["harmonics"] + 1)
        phase = 2 * np.pi * np.outer(t, n)
        by = np.cos(phase) @ x["by_cos"] + np.sin(phase) @ x["by_sin"]
        label = f"H = {x['harmonics']}: gain {x['gain']:.3f}, omega = {x['omega']:.3g}"
        a.plot(t, by * np.sign(x["by_sin"][0]), color=COLORS[i], label=label)
    a.axhline(0.4, color="0.5", lw=0.8, ls=":")
    a.set_xlabel("t/T")
    a.set_ylabel("b_y / b_x")
    a.set_title("case I, peak limit eps_max = 0.4: optimal b_y")
    a.legend(fontsize=7, loc="lower left")
    files += save(fig, OUT / "waveform_shapes.png", pdf=False)
    return files


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--part", default="all",
                        choices=("two-link", "three-link", "figures", "all"))  # fmt: skip
    args = parser.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    store = OUT / "waveform_study.json"
    results = json.loads(store.read_text()) if store.exists() else {}
    if args.part in ("two-link", "all"):
        for k in ("I", "II", "III"):
            results.pop(k, None)
        two_link(results)
        store.write_text(json.dumps(results, indent=1))
    if args.part in ("three-link", "all"):
        results = json.loads(store.read_text()) if store.exists() else results
        results.pop("N3", None)
        three_link(results)
        store.write_text(json.dumps(results, indent=1))
    if args.part in ("figures", "all"):
        for p in figures(json.loads(store.read_text())):
            print(f"wrote {p}")


if __name__ == "__main__":
    main()
