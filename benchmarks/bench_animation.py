"""Animation rendering: magswim's blitted renderer against matplotlib's full-redraw path.

Both write the same GIF (the paper's Fig. 1 swimmer, the default 8 periods x 20 frames, 800 x
500 px) in the same run; the baseline is :meth:`matplotlib.animation.Animation.save` with
:class:`~matplotlib.animation.PillowWriter`, which redraws the whole figure for every frame (how
``write_movie`` rendered before). Prints both times and their ratio.

Run: ``MPLBACKEND=Agg python benchmarks/bench_animation.py``
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import matplotlib.pyplot as plt
from matplotlib import animation

from magswim.paper.figures.fig1 import fig1_model
from magswim.plotting import animation as anim
from magswim.plotting.style import style


def main() -> None:
    data, _ = anim.animation_data(fig1_model())
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        frames = anim.render_frames(data, time_unit="s")
        anim._write_gif(frames, Path(tmp) / "blit.gif", anim.FPS)
        fast = time.perf_counter() - t

        t = time.perf_counter()
        for _ in anim.render_frames(data, time_unit="s"):
            pass
        draw_only = time.perf_counter() - t

        t = time.perf_counter()
        fig, movie = anim.build_animation(data, time_unit="s")
        with style():
            movie.save(str(Path(tmp) / "full.gif"), writer=animation.PillowWriter(fps=anim.FPS))
        plt.close(fig)
        slow = time.perf_counter() - t
    n = len(data.t)
    print(f"{n} frames, 800 x 500 px")
    print(f"matplotlib Animation.save (full redraw): {slow:.2f} s ({1e3 * slow / n:.1f} ms/frame)")
    print(f"magswim render_frames + Pillow GIF:      {fast:.2f} s ({1e3 * fast / n:.1f} ms/frame)")
    print(f"  of which drawing (blitted):            {draw_only:.2f} s")
    print(f"speed-up: {slow / fast:.1f}x")


if __name__ == "__main__":
    main()
