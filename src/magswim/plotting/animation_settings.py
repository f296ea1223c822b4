"""Defaults and bounds of the swimmer animation (no matplotlib import: the command line reads
them to build its help without loading matplotlib)."""

#: Defaults of :func:`write_movie` and ``magswim animate``: 8 field periods at 20 frames per
#: period shown at 10 frames per second, i.e. 2 s of movie per field period and a 16.1 s movie
#: (long enough to watch the start from rest and several steady strokes before the GIF loops;
#: 10 fps is an exact 100 ms GIF frame delay).
PERIODS = 8.0
FRAMES_PER_PERIOD = 20
FPS = 10
#: Default resolution: the 8 in x 5 in frame at 100 dpi is 800 x 500 px.
DPI = 100
FIGSIZE = (8.0, 5.0)

#: Bounds on the number of frames (a movie needs two; beyond this a GIF's frames exhaust memory).
MIN_FRAMES, MAX_FRAMES = 2, 3000
#: Bound on ``transient_periods`` (the integration before the first frame).
MAX_TRANSIENT_PERIODS = 1000.0
