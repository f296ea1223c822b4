"""The explorer's page: Panel widgets and Bokeh plots around :mod:`magswim.explorer.compute`.

Importing this module imports Panel and Bokeh (the ``explore`` extra); the command line imports it
only for ``magswim explore``. :class:`Explorer` holds one page (one browser session, or one
notebook cell): its widgets, its plots and the update loop.

Updates: every change of an input bumps a generation counter and schedules an update after
:data:`DEBOUNCE_S`; an update whose generation is no longer the newest when it starts, or when its
computation ends, is dropped, so a dragged slider computes only the positions it stops at, never a
queue of stale ones. Invalid input is shown in the page (the :class:`ParameterError`'s message),
never a traceback, and the last valid plots stay.
"""

from __future__ import annotations

import asyncio
import functools
import html
import math
from pathlib import Path

import numpy as np
import panel as pn
from bokeh.models import (
    Arrow,
    ColorBar,
    ColumnDataSource,
    CustomJS,
    LinearColorMapper,
    Range1d,
    Span,
    VeeHead,
)
from bokeh.palettes import Viridis256
from bokeh.plotting import figure

from magswim.errors import MagswimError, ParameterError
from magswim.explorer import compute
from magswim.parameters.device import Device, load_device
from magswim.parameters.quantities import format_quantity, to_si
from magswim.plotting.style import COLORS

#: Seconds an input must rest before the update starts (the newest change wins).
DEBOUNCE_S = 0.03
DEBOUNCE_MS = int(DEBOUNCE_S * 1000)
#: Milliseconds between animation frames (played in the browser, no server round trip).
FRAME_INTERVAL_MS = 80
#: The device whose values fill the physical inputs when none is given.
DEFAULT_DEVICE = "example"
#: The dimensionless point shown first: case I's optimum alpha = 5 at eps = 0.4, omega = 2.2.
DEFAULT_POINT = {"alpha": 5.0, "beta": 0.0, "eps": 0.4, "omega": 2.2}

#: Physical inputs: (device parameter path, label, kind of quantity, unit shown).
PHYSICAL_INPUTS = (
    ("links.length", "link length l", "length", "um"),
    ("links.c_t", "drag c_t", "drag", "mPa*s"),
    ("link1.magnetic_moment", "moment h1 (rear link)", "magnetic_moment", "A*m**2"),
    ("link2.magnetic_moment", "moment h2 (front link)", "magnetic_moment", "A*m**2"),
    ("joint1.stiffness", "joint stiffness k", "torsion_stiffness", "N*m"),
    ("field.b_x", "field b_x", "magnetic_field", "mT"),
    ("field.b_y", "field b_y", "magnetic_field", "mT"),
)
#: How each unit is written in the inputs.
_UNIT_TEXT = {"mPa*s": "mPa s", "A*m**2": "A m^2", "N*m": "N m"}


_EMPTY_FRAMES = {k: [] for k in ("t", "cx", "cy", "bx", "by")}

#: The animation, in the browser: a timer (one per page, kept on the frames' model) shows frame
#: ``i`` of ``frames`` every FRAME_INTERVAL_MS: the links, the trail up to ``i``, the arrow.
_ANIMATE_JS = """
if (frames._magswim_timer === undefined) {
  frames._magswim_i = 0;
  frames._magswim_timer = setInterval(() => {
    const d = frames.data;
    const n = d.t.length;
    if (frames._magswim_paused || n == 0) { return; }
    const i = (frames._magswim_i + 1) % n;
    frames._magswim_i = i;
    const xs = [], ys = [];
    for (let j = 0; ("xa" + j) in d; j++) {
      xs.push([d["xa" + j][i], d["xb" + j][i]]);
      ys.push([d["ya" + j][i], d["yb" + j][i]]);
    }
    links.data = {xs: xs, ys: ys, color: links.data.color};
    trail.data = {x: Array.from(d.cx).slice(0, i + 1), y: Array.from(d.cy).slice(0, i + 1)};
    const f = field.data;
    field.data = {x0: f.x0, y0: f.y0, x1: [f.x0[0] + d.bx[i]], y1: [f.y0[0] + d.by[i]]};
  }, INTERVAL);
}
""".replace("INTERVAL", str(FRAME_INTERVAL_MS))


def _fmt(value: float, digits: int = 6) -> str:
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}g}"


def _quantity_text(value: float, unit: str) -> str:
    text = format_quantity(value, unit, digits=6)
    return text.replace(unit, _UNIT_TEXT.get(unit, unit))


class Explorer:
    """One explorer page: inputs, live numbers, the ``V(omega)`` curve, the ``(alpha, beta)``
    map and the animated swimmer.

    Parameters
    ----------
    device
        The device (or preset name or file) whose values fill the physical inputs; given, the
        page starts in physical units. Default: the ``example`` preset, dimensionless start.
    frequency
        Starting frequency [Hz] in physical units (default: the device's, else 10 Hz).
    alpha, beta, eps, omega
        Starting dimensionless point (default :data:`DEFAULT_POINT`).
    """

    def __init__(
        self,
        device: Device | str | Path | None = None,
        *,
        frequency: float | None = None,
        alpha: float | None = None,
        beta: float | None = None,
        eps: float | None = None,
        omega: float | None = None,
    ) -> None:
        physical = device is not None
        if device is None or isinstance(device, str | Path):
            device = load_device(DEFAULT_DEVICE if device is None else device)
        self.device: Device = device
        start = dict(DEFAULT_POINT)
        for key, v in (("alpha", alpha), ("beta", beta), ("eps", eps), ("omega", omega)):
            if v is not None:
                start[key] = getattr(compute.dimensionless_inputs(**{**start, key: v}), key)
        if frequency is None:
            frequency = device.field.frequency or 10.0
        self.generation = 0
        self._doc = pn.state.curdoc  # the session's document when served
        self._curve_shown: compute.Curve | None = None
        self.updates = 0
        self.snapshot: compute.Snapshot | None = None
        self.error: str = ""
        self._build_widgets(start, frequency, physical)
        self._build_plots()
        self._build_layout()
        self.refresh()

    # ------------------------------------------------------------------ widgets
    def _build_widgets(self, start: dict, frequency: float, physical: bool) -> None:
        self.units = pn.widgets.RadioButtonGroup(
            label="units",
            options=["dimensionless", "physical"],
            value="physical" if physical else "dimensionless",
            css_classes=["magswim-units"],
        )
        a0, a1 = compute.ALPHA_RANGE
        b0, b1 = compute.BETA_RANGE
        e0, e1 = compute.EPS_RANGE
        self.alpha = pn.widgets.EditableFloatSlider(
            label="alpha = t_m/t_k", start=a0, end=a1, step=0.1, value=start["alpha"],
            css_classes=["magswim-input-alpha"],
        )  # fmt: skip
        self.beta = pn.widgets.EditableFloatSlider(
            label="beta = h1/h2", start=b0, end=b1, step=0.01, value=start["beta"],
            css_classes=["magswim-input-beta"],
        )  # fmt: skip
        self.eps = pn.widgets.EditableFloatSlider(
            label="eps = b_y/b_x", start=e0, end=e1, step=0.01, value=start["eps"],
            css_classes=["magswim-input-eps"],
        )  # fmt: skip
        self.omega = pn.widgets.EditableFloatSlider(
            label="omega [1/t_m]", start=0.05, end=10.0, step=0.01, value=start["omega"],
            css_classes=["magswim-input-omega"],
        )  # fmt: skip
        self.physical_inputs = {}
        for path, label, _, unit in PHYSICAL_INPUTS:
            self.physical_inputs[path] = pn.widgets.TextInput(
                label=f"{label} [{_UNIT_TEXT.get(unit, unit)}]",
                value=_quantity_text(self.device.get(path), unit),
                css_classes=["magswim-input-" + path.replace(".", "-")],
            )
        self.frequency = pn.widgets.TextInput(
            label="frequency f [Hz]",
            value=f"{frequency:.6g} Hz",
            css_classes=["magswim-input-frequency"],
        )
        self.dimensionless_box = pn.Column(self.alpha, self.beta, self.eps, self.omega)
        self.physical_box = pn.Column(*self.physical_inputs.values(), self.frequency)
        widgets = [self.alpha, self.beta, self.eps, self.omega, self.frequency]
        for w in [*widgets, *self.physical_inputs.values()]:
            w.param.watch(self._changed, "value")
        self.units.param.watch(self._units_changed, "value")
        self.message = pn.pane.HTML("", visible=False, css_classes=["magswim-error"], width=320)
        self.numbers = pn.pane.HTML("", css_classes=["magswim-numbers"], min_width=300)
        # play/pause of the animation, which runs in the browser (no message to the server per
        # frame: only a click on this button is sent)
        self.play = pn.widgets.Toggle(
            label="play / pause the period", value=True, width=200, css_classes=["magswim-play"]
        )

    # ------------------------------------------------------------------ plots
    def _build_plots(self) -> None:
        tools = "pan,wheel_zoom,box_zoom,reset,save"
        # V(omega): exact and leading order, the current point
        self.curve_src = ColumnDataSource(
            dict(omega=[], exact=[], leading=[]), name="magswim-curve"
        )
        self.curve_point = ColumnDataSource(dict(omega=[], V=[]), name="magswim-curve-point")
        p = figure(
            title="V(omega): exact (periodic orbit) and leading order (eq. 8)",
            x_axis_type="log", width=460, height=320, tools=tools,
            x_axis_label="omega t_m", y_axis_label="V / (eps^2 l/t_m)",
        )  # fmt: skip
        p.line("omega", "exact", source=self.curve_src, color=COLORS[0], line_width=2,
               legend_label="exact")  # fmt: skip
        p.line("omega", "leading", source=self.curve_src, color=COLORS[1], line_width=2,
               line_dash="dashed", legend_label="leading order")  # fmt: skip
        p.scatter("omega", "V", source=self.curve_point, size=10, color=COLORS[6],
                  legend_label="current point")  # fmt: skip
        self.curve_span = Span(dimension="height", line_color="grey", line_dash="dotted")
        p.add_layout(self.curve_span)
        p.legend.location = "top_left"
        self.curve_fig = p
        # the (alpha, beta) map of the leading-order V(omega_v), Fig. 3
        m = compute.speed_map()
        a0, a1 = compute.ALPHA_RANGE
        b0, b1 = compute.BETA_RANGE
        mapper = LinearColorMapper(palette=Viridis256, low=0.0, high=0.09, nan_color="#bfbfbf")
        q = figure(
            title="leading-order V(omega_v), Fig. 3 (grey: outside eq. 5)",
            width=460, height=320, x_range=(a0, a1), y_range=(b0, b1), tools=tools,
            x_axis_label="alpha = t_m/t_k", y_axis_label="beta = h1/h2",
        )  # fmt: skip
        q.image(image=[m.V], x=a0, y=b0, dw=a1 - a0, dh=b1 - b0, color_mapper=mapper)
        q.add_layout(ColorBar(color_mapper=mapper, title="V/(eps^2 l/t_m)", width=8), "right")
        markers = {"I": ("circle", COLORS[0]), "II": ("square", COLORS[3]),
                   "III": ("star", COLORS[1])}  # fmt: skip
        for case, (a, b, v) in m.optima.items():
            marker, color = markers[case]
            q.scatter([a], [b], marker=marker, size=14 if marker == "star" else 10, color=color,
                      line_color="black", legend_label=f"{case}: {v:.4f}")  # fmt: skip
        self.map_point = ColumnDataSource(dict(alpha=[], beta=[]), name="magswim-map-point")
        q.scatter("alpha", "beta", source=self.map_point, marker="x", size=16, line_width=3,
                  color="red", legend_label="now")  # fmt: skip
        q.legend.label_text_font_size = "8pt"
        q.legend.orientation = "horizontal"
        q.add_layout(q.legend[0], "below")
        self.map_fig = q
        # the swimmer over one period: links, joint, trail, field vector
        # one row per frame: t, link 1's centre (cx, cy), the arrow (bx, by) and, for each link
        # j, its end points (xa{j}, ya{j}) -> (xb{j}, yb{j}); flat arrays travel as binary
        self.frames_src = ColumnDataSource(dict(_EMPTY_FRAMES), name="magswim-frames")
        self.links_src = ColumnDataSource(dict(xs=[], ys=[], color=[]), name="magswim-links")
        self.trail_src = ColumnDataSource(dict(x=[], y=[]))
        self.field_src = ColumnDataSource(dict(x0=[], y0=[], x1=[], y1=[]))
        s = figure(
            title="the swimmer over one period (link 1 blue, link 2 orange)",
            width=460, height=320, tools=tools,
            x_range=Range1d(-1.0, 2.0), y_range=Range1d(-1.0, 1.0),
            x_axis_label="x / l", y_axis_label="y / l",
        )  # fmt: skip
        s.line("x", "y", source=self.trail_src, color=COLORS[2], line_width=2,
               legend_label="trail of link 1's centre")  # fmt: skip
        s.multi_line("xs", "ys", source=self.links_src, color="color", line_width=6)
        s.add_layout(
            Arrow(end=VeeHead(size=10, fill_color="black"), source=self.field_src,
                  x_start="x0", y_start="y0", x_end="x1", y_end="y1", line_width=2)
        )  # fmt: skip
        s.legend.location = "bottom_right"
        self.swimmer_fig = s
        args = dict(frames=self.frames_src, links=self.links_src, trail=self.trail_src,
                    field=self.field_src)  # fmt: skip
        # new frames from the server (and the page's load, see _loaded) start the timer
        self.frames_src.js_on_change("data", CustomJS(args=args, code=_ANIMATE_JS))
        self.play.jscallback(
            args=args, value="frames._magswim_paused = !cb_obj.active;\n" + _ANIMATE_JS
        )
        pn.state.onload(self._loaded)

    def _loaded(self) -> None:
        """After the page loaded in the browser: send the frames once more, which starts the
        animation's timer there (the first frames came with the page, not as a change)."""
        self.frames_src.data = dict(self.frames_src.data)

    def _build_layout(self) -> None:
        intro = pn.pane.Markdown(
            "### magswim explorer\nThe two-link swimmer of Gutman & Or in the field "
            "B(t) = b_x (1, eps sin(omega t)). Exact values from the periodic orbit; "
            "the map and the dashed curve are the leading order (eqs. 8-10).",
            width=320,
        )
        self.inputs_box = pn.Column(self.dimensionless_box, self.physical_box)
        self._show_units()
        side = pn.Column(intro, self.units, self.inputs_box, self.message, self.numbers,
                         width=340)  # fmt: skip
        plots = pn.Column(
            pn.Row(pn.pane.Bokeh(self.curve_fig), pn.pane.Bokeh(self.map_fig)),
            pn.Row(pn.Column(pn.pane.Bokeh(self.swimmer_fig), self.play)),
        )
        self.layout = pn.Row(side, plots, css_classes=["magswim-explorer"])

    # ------------------------------------------------------------------ updates
    def _show_units(self) -> None:
        physical = self.units.value == "physical"
        self.physical_box.visible = physical
        self.dimensionless_box.visible = not physical

    def _units_changed(self, *events: object) -> None:
        """Switch the inputs shown; going to dimensionless units, the sliders take the groups
        of the device point just shown (so the same swimmer stays on the page)."""
        self._show_units()
        snap = self.snapshot
        if self.units.value == "dimensionless" and snap is not None and snap.inputs.physical:
            for key in ("alpha", "beta", "eps", "omega"):
                getattr(self, key).value = float(getattr(snap.inputs, key))
        self._changed()

    def _served(self) -> bool:
        """Whether this page belongs to a Bokeh server session (``magswim explore``)."""
        doc = self._doc
        return doc is not None and getattr(doc, "session_context", None) is not None

    def _changed(self, *events: object) -> object:
        """Watcher of every input: bump the generation and schedule the update.

        Served, the update is a Bokeh timeout callback of the session's document (it runs with
        the document locked, so its changes reach the browser); in a notebook or a script with
        an event loop, an asyncio task; without a loop, the update runs at once."""
        self.generation += 1
        gen = self.generation
        if self._served():
            self._doc.add_timeout_callback(functools.partial(self._tick, gen), DEBOUNCE_MS)
            return None
        try:
            asyncio.get_running_loop()
        except RuntimeError:  # no event loop (a script): update at once
            self.refresh()
            return None
        return asyncio.ensure_future(self._debounced(gen))

    def _tick(self, gen: int) -> None:
        if gen == self.generation:  # else a newer change supersedes this one
            self.refresh(gen)

    async def _debounced(self, gen: int) -> None:
        await asyncio.sleep(DEBOUNCE_S)
        self._tick(gen)

    def inputs(self) -> compute.Inputs:
        """The :class:`~magswim.explorer.compute.Inputs` the widgets hold (raises
        :class:`ParameterError` for invalid input)."""
        if self.units.value == "dimensionless":
            return compute.dimensionless_inputs(
                alpha=self.alpha.value, beta=self.beta.value, eps=self.eps.value,
                omega=self.omega.value,
            )  # fmt: skip
        values = {}
        for path, label, kind, _ in PHYSICAL_INPUTS:
            values[path] = to_si(self.physical_inputs[path].value, label, kind)
        f = to_si(self.frequency.value, "frequency", "frequency")
        device = self.device.with_values(values)
        for path in ("links.length", "links.c_t", "field.b_x"):
            if not values[path] > 0:
                raise ParameterError(dict((p, lab) for p, lab, _, _ in PHYSICAL_INPUTS)[path],
                                     self.physical_inputs[path].value, "> 0")  # fmt: skip
        if values["field.b_y"] < 0:
            raise ParameterError("field b_y", self.physical_inputs["field.b_y"].value, ">= 0")
        return compute.device_inputs(device, f)

    def refresh(self, gen: int | None = None) -> bool:
        """Read the inputs, compute and redraw; ``False`` (and a message in the page) for
        invalid input, ``False`` without a change when a newer input arrived meanwhile."""
        try:
            inputs = self.inputs()
            snap = compute.snapshot(inputs)
        except (ValueError, MagswimError) as exc:
            self._show_error(str(exc))
            return False
        except Exception as exc:  # noqa: BLE001 - the page keeps serving, whatever happened
            self._show_error(f"internal error ({type(exc).__name__}: {exc}); please report it")
            return False
        if gen is not None and gen != self.generation:
            return False  # stale: a newer input is scheduled
        self._apply(snap)
        return True

    def _show_error(self, text: str) -> None:
        self.error = " ".join(text.split())
        self.message.object = (
            '<div class="magswim-message" role="alert" style="color:#721c24;'
            'background:#f8d7da;border:1px solid #f5c6cb;padding:8px;border-radius:4px">'
            f"{html.escape(self.error)}</div>"
        )
        self.message.visible = True

    def _apply(self, snap: compute.Snapshot) -> None:
        self.snapshot = snap
        self.updates += 1
        self.error = ""
        self.message.visible = False
        i, p, c = snap.inputs, snap.point, snap.curve
        self.numbers.object = _numbers_html(snap)
        if c is not self._curve_shown:  # the curve is cached: unchanged when only omega moved
            self.curve_src.data = dict(omega=c.omega, exact=c.exact, leading=c.leading)
            self._curve_shown = c
        self.curve_point.data = dict(omega=[i.omega], V=[p.V_norm])
        self.curve_span.location = i.omega
        self.map_point.data = dict(alpha=[i.alpha], beta=[i.beta])
        self._apply_frames(snap.frames)
        if not self._served() and self.layout is not None:
            # Bokeh models changed directly reach a notebook's page only when pushed
            from panel.io.notebook import push_notebook

            push_notebook(self.layout)

    def _apply_frames(self, fr: compute.Frames | None) -> None:
        if fr is None:
            self.frames_src.data = dict(_EMPTY_FRAMES)
            self.links_src.data = dict(xs=[], ys=[], color=[])
            self.trail_src.data = dict(x=[], y=[])
            self.field_src.data = dict(x0=[], y0=[], x1=[], y1=[])
            return
        ends = fr.ends  # (n, links, 2 ends, 2 coordinates)
        n, nl = ends.shape[:2]
        # the field arrow: B/b_x scaled to half a link, from a corner of the swimmer's box
        pts = ends.reshape(-1, 2)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        scale = 0.5
        bx, by = fr.field[:, 0] * scale, fr.field[:, 1] * scale
        x0, y0 = float(lo[0]), float(hi[1] + 0.3)
        # one fixed view for the whole period (the box of every frame, the arrow and a margin),
        # with equal scales on both axes (the figure is 460 x 320 pixels)
        cx, cy = (lo + hi) / 2
        half = max(float(hi[0] - lo[0]) / 2 + 0.4, (float(hi[1] - lo[1]) / 2 + 0.7) * 460 / 320)
        self.swimmer_fig.x_range.update(start=cx - half, end=cx + half)
        self.swimmer_fig.y_range.update(
            start=cy + 0.2 - half * 320 / 460, end=cy + 0.2 + half * 320 / 460
        )
        data = dict(t=fr.t, cx=fr.trail[:, 0], cy=fr.trail[:, 1], bx=bx, by=by)
        for j in range(nl):
            data.update({f"xa{j}": ends[:, j, 0, 0], f"ya{j}": ends[:, j, 0, 1],
                         f"xb{j}": ends[:, j, 1, 0], f"yb{j}": ends[:, j, 1, 1]})  # fmt: skip
        self.frames_src.data = {k: np.ascontiguousarray(v, dtype=float) for k, v in data.items()}
        k = 0
        self.links_src.data = dict(
            xs=[ends[k, j, :, 0].tolist() for j in range(nl)],
            ys=[ends[k, j, :, 1].tolist() for j in range(nl)],
            color=[COLORS[j % 2] for j in range(nl)],
        )
        self.trail_src.data = dict(x=fr.trail[: k + 1, 0], y=fr.trail[: k + 1, 1])
        self.field_src.data = dict(x0=[x0], y0=[y0], x1=[x0 + bx[k]], y1=[y0 + by[k]])


def _numbers_html(snap: compute.Snapshot) -> str:
    """The live numbers: status, X and V (and in physical units), the groups."""
    i, p = snap.inputs, snap.point
    color = {compute.STABLE: "#009E73", compute.UNSTABLE_ORBIT: "#D55E00"}.get(p.status, "#CC79A7")
    rows = [
        ("X / (eps^2 l)", "X_norm", _fmt(p.X_norm, 8)),
        ("V / (eps^2 l/t_m)", "V_norm", _fmt(p.V_norm, 8)),
        ("X [l per cycle]", "X", _fmt(p.X, 8)),
        ("V [l/t_m]", "V", _fmt(p.V, 8)),
        ("V leading order / (eps^2 l/t_m)", "V_lead", _fmt(p.leading_V_norm, 8)),
    ]
    if i.physical:
        rows += [
            ("X [um per cycle]", "X_um", _fmt((p.X_m or math.nan) * 1e6, 6)),
            ("V [um/s]", "V_um_per_s", _fmt((p.V_m_per_s or math.nan) * 1e6, 6)),
            ("V [body lengths/s]", "V_bl", _fmt(p.V_body_lengths_per_s or math.nan, 5)),
            ("t_m [s]", "t_m", _fmt(i.t_m, 6)),
            ("f [Hz]", "frequency", _fmt(i.frequency, 6)),
        ]
    rows += [
        ("alpha", "alpha", repr(float(i.alpha))),
        ("beta", "beta", repr(float(i.beta))),
        ("eps", "eps", repr(float(i.eps))),
        ("omega t_m", "omega", repr(float(i.omega))),
    ]
    body = "".join(
        f'<tr><td>{label}</td><td class="magswim-{key}" data-key="{key}" '
        f'style="text-align:right;font-family:monospace">{value}</td></tr>'
        for label, key, value in rows
    )
    failed = snap.curve.failed
    note = (
        f"<div>exact curve: {failed} of {snap.curve.omega.size} points not computed</div>"
        if failed and np.any(np.isfinite(snap.curve.exact))
        else ""
    )
    return (
        f'<div class="magswim-status" data-status="{p.status}" style="font-weight:bold;'
        f'color:{color}">gait: {p.status}</div>'
        f'<div style="font-size:85%;color:#555">{p.message}</div>'
        f"<table>{body}</table>{note}"
    )


def app(
    device: Device | str | Path | None = None,
    *,
    frequency: float | None = None,
    alpha: float | None = None,
    beta: float | None = None,
    eps: float | None = None,
    omega: float | None = None,
) -> pn.viewable.Viewable:
    """The explorer as a Panel object: display it in Jupyter, or serve it
    (:func:`serve`). Arguments as :class:`Explorer`."""
    pn.extension()
    ex = Explorer(device, frequency=frequency, alpha=alpha, beta=beta, eps=eps, omega=omega)
    ex.layout.explorer = ex  # the page object, for notebooks and tests
    return ex.layout


def limit_blas_threads() -> None:
    """One BLAS thread for this process (``threadpoolctl``): the explorer's solves are small
    matrices, and on a loaded machine a multi-threaded BLAS made one periodic solve 15-20 times
    slower here (500 ms instead of 25-35 ms with 2 threads on 2 busy cores)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - threadpoolctl comes with the explore extra
        return
    threadpool_limits(limits=1)


def serve(
    device: Device | str | Path | None = None,
    *,
    port: int = 5006,
    address: str = "localhost",
    show: bool = True,
    frequency: float | None = None,
) -> None:
    """Serve the explorer at ``http://address:port/`` until interrupted (one page per browser
    session)."""

    def page() -> pn.viewable.Viewable:
        return app(device, frequency=frequency)

    limit_blas_threads()

    origins = sorted({f"{address}:{port}", f"localhost:{port}", f"127.0.0.1:{port}"})
    pn.serve(
        page, port=port, address=address, show=show, title="magswim explorer",
        websocket_origin=origins, verbose=False,
    )  # fmt: skip


__all__ = ["DEBOUNCE_S", "Explorer", "app", "limit_blas_threads", "serve"]
