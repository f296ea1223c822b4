"""``magswim animate``: a movie of the swimming motion (GIF via Pillow, MP4 via ffmpeg)."""

from __future__ import annotations

import argparse
import time

from magswim.cli.commands._common import (
    add_swimmer_arguments,
    nonnegative_float,
    positive_float,
    positive_int,
    print_json,
    problem_from_args,
)

NAME = "animate"
HELP = "animate the swimming motion (links, field vector, trail) as a GIF or MP4"
DESCRIPTION = """\
Integrate the equations of motion from q(0) = 0 and write an animation of the swimmer: the two
links, the joint, the field vector B(t) and the trail of link 1's centre (the paper's
supplementary movie). A .gif is written with Pillow; a .mp4 needs an ffmpeg executable.
Times are shown in s and lengths in the unit of the link length (um for a 10 um link; a
device file's own unit) with physical flags or a device, in t_m and l with dimensionless flags.

examples:
  magswim animate --out movie.gif                       # the paper's Fig. 1 example
  magswim animate --alpha -2.7 --beta 0.45 --omega 1.82 --periods 6 --out fastest.gif
"""


def register(parser: argparse.ArgumentParser) -> None:
    from magswim.plotting import animation_settings as anim

    add_swimmer_arguments(parser)
    a = parser.add_argument_group("animation")
    a.add_argument(
        "--out", default="movie.gif", help="output file, .gif or .mp4 (default %(default)s)"
    )
    a.add_argument(
        "--periods",
        type=positive_float,
        default=anim.PERIODS,
        help=f"field periods shown (default %(default)g; {anim.MIN_FRAMES} to {anim.MAX_FRAMES} "
        "frames in all)",
    )
    a.add_argument(
        "--transient-periods",
        type=nonnegative_float,
        default=0.0,
        help="periods integrated before the first frame (default %(default)g: start from rest; "
        f"at most {anim.MAX_TRANSIENT_PERIODS:g})",
    )
    a.add_argument(
        "--frames-per-period",
        type=positive_int,
        default=anim.FRAMES_PER_PERIOD,
        help="frames per period, >= 2 (default %(default)s)",
    )
    a.add_argument(
        "--fps",
        type=positive_int,
        default=anim.FPS,
        help="playback frames per second, 1 to 100 (default %(default)s: 2 s of movie per "
        "field period)",
    )
    a.add_argument(
        "--dpi",
        type=positive_int,
        default=anim.DPI,
        help="resolution, 20 to 400 dots per inch of the 8 x 5 in frame (default %(default)s: "
        "800 x 500 px)",
    )
    parser.add_argument("--json", action="store_true", help="print a JSON summary")
    parser.set_defaults(func=run)


def _check_flags(args: argparse.Namespace) -> None:
    """Validate the movie flags before any work, naming the command-line flags."""
    from magswim.errors import ParameterError
    from magswim.plotting import animation as anim

    if args.frames_per_period < 2:
        raise ParameterError("--frames-per-period", args.frames_per_period, ">= 2")
    try:
        anim.frame_count(args.periods, args.frames_per_period)
    except ParameterError as exc:
        raise ParameterError("--periods", exc.value, exc.valid) from None
    if args.transient_periods > anim.MAX_TRANSIENT_PERIODS:
        raise ParameterError(
            "--transient-periods", args.transient_periods, f"<= {anim.MAX_TRANSIENT_PERIODS:g}"
        )
    if not 1 <= args.fps <= 100:
        raise ParameterError("--fps", args.fps, "an integer in [1, 100]")
    if not 20 <= args.dpi <= 400:
        raise ParameterError("--dpi", args.dpi, "an integer in [20, 400]")


def run(args: argparse.Namespace) -> int:
    from magswim.plotting import animation as anim

    _check_flags(args)
    prob = problem_from_args(args)
    length_unit, time_unit = "l", "t_m"
    if prob.mode != "dimensionless":
        from magswim.parameters import device_units as du

        given = (
            du.units_of_source(args.device).get("link1.length")
            if getattr(args, "device", None)
            else None
        )
        length_unit, time_unit = given or du.fitting_unit(prob.length, "length"), "s"
    start = time.perf_counter()
    movie = anim.write_movie(
        prob.model,
        args.out,
        periods=args.periods,
        frames_per_period=args.frames_per_period,
        transient_periods=args.transient_periods,
        fps=args.fps,
        dpi=args.dpi,
        time_unit=time_unit,
        length_unit=length_unit,
    )
    render = time.perf_counter() - start
    summary = {
        "file": str(movie.path),
        "frames": movie.frames,
        "fps": movie.fps,
        "movie_duration_s": movie.duration,
        "width_px": movie.size[0],
        "height_px": movie.size[1],
        "render_time_s": round(render, 3),
        **prob.inputs(),
    }
    if args.json:
        print_json(NAME, summary)
    else:
        print(
            f"wrote {movie.path}: {movie.frames} frames at {movie.fps} fps = "
            f"{movie.duration:.1f} s movie, {movie.size[0]} x {movie.size[1]} px "
            f"(rendered in {render:.1f} s)"
        )
    return 0
