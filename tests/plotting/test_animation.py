"""Animation of the swimming motion (magswim.plotting.animation, `magswim animate`)."""

import numpy as np
import pytest
from PIL import Image

from magswim.cli.main import main
from magswim.errors import ParameterError
from magswim.model.chain import ChainModel
from magswim.plotting import animation as anim
from magswim.solvers.integrate import simulate


@pytest.fixture(scope="module")
def model():
    return ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=2.236)


def test_frames_follow_the_trajectory(model):
    data, _ = anim.animation_data(model, periods=1.5, frames_per_period=8)
    n = int(round(1.5 * 8)) + 1
    assert data.t.shape == (n,) and data.ends.shape == (n, 2, 2, 2)
    # Link lengths are 1 (dimensionless units) in every frame: rigid links.
    lengths = np.linalg.norm(data.ends[:, :, 1] - data.ends[:, :, 0], axis=-1)
    np.testing.assert_allclose(lengths, 1.0, rtol=1e-12)
    # Links 1 and 2 meet at the joint.
    np.testing.assert_allclose(data.ends[:, 0, 1], data.ends[:, 1, 0], atol=1e-12)
    np.testing.assert_allclose(data.field, model.B(data.t))
    # The trail is link 1's centre from an independent integration (solver tolerance 1e-9).
    ref = simulate(model, (0.0, data.t[-1]), t_eval=data.t)
    np.testing.assert_allclose(data.trail, ref.q[:, 0:2], atol=1e-7)


def test_transient_periods_shift_the_window(model):
    data, traj = anim.animation_data(model, periods=1, frames_per_period=4, transient_periods=2)
    period = 2 * np.pi / 2.236
    np.testing.assert_allclose(data.t[[0, -1]], [2 * period, 3 * period])
    np.testing.assert_allclose(data.trail, traj(data.t)[:, 0:2])


def test_gif_has_every_frame_and_moves(model, tmp_path):
    movie = anim.write_movie(model, tmp_path / "m.gif", periods=1, frames_per_period=6, dpi=50)
    out = movie.path
    # 7 frames at the default 10 fps: 0.7 s of movie, 8 x 5 in at 50 dpi = 400 x 250 px
    assert (movie.frames, movie.duration, movie.size) == (7, pytest.approx(0.7), (400, 250))
    with Image.open(out) as im:
        assert im.n_frames == 7 and im.size == movie.size
        assert im.info["duration"] == 100 and im.info["loop"] == 0
        im.seek(0)
        first = np.asarray(im.convert("RGB"), dtype=float)
        im.seek(3)
        middle = np.asarray(im.convert("RGB"), dtype=float)
    assert np.abs(first - middle).mean() > 0.1  # the swimmer and the field arrow move


def test_mp4_when_ffmpeg_is_available(model, tmp_path):
    if not anim.ffmpeg_available():
        pytest.skip("no ffmpeg executable on this machine")
    out = anim.write_movie(model, tmp_path / "m.mp4", periods=0.5, frames_per_period=6).path
    assert out.stat().st_size > 0


def test_invalid_outputs(model, tmp_path, monkeypatch):
    with pytest.raises(ParameterError, match="gif"):
        anim.write_movie(model, tmp_path / "m.avi")
    monkeypatch.setattr(anim, "ffmpeg_available", lambda: False)
    with pytest.raises(ParameterError, match="ffmpeg"):
        anim.write_movie(model, tmp_path / "m.mp4")
    with pytest.raises(ParameterError, match="frames_per_period"):
        anim.animation_data(model, frames_per_period=1)


def test_cli_animate(tmp_path, capsys):
    out = tmp_path / "movie.gif"
    rc = main(
        [
            "animate",
            "--out",
            str(out),
            "--periods",
            "0.5",
            "--frames-per-period",
            "4",
            "--dpi",
            "40",
        ]
    )
    assert rc == 0 and out.exists()
    msg = capsys.readouterr().out
    # 0.5 x 4 + 1 = 3 frames at 10 fps: 0.3 s of movie, told apart from the render time
    assert "movie.gif" in msg and "3 frames at 10 fps = 0.3 s movie" in msg
    assert "rendered in" in msg
    assert main(["animate", "--out", str(tmp_path / "movie.txt")]) == 2


def _scene_frames(data, **kw):
    return list(anim.render_frames(data, time_unit="t_m", dpi=40, **kw))


def test_blitted_frames_equal_full_redraws(model):
    # the background restored + moving artists drawn == the whole figure drawn for that frame
    data, _ = anim.animation_data(model, periods=1, frames_per_period=4)
    blitted = _scene_frames(data)
    scene = anim._Scene(data, time_unit="t_m", length_unit="l", dpi=40)
    canvas = anim.FigureCanvasAgg(scene.fig)
    for i in (0, 2, 4):
        scene.update(i)
        canvas.draw()
        full = np.asarray(canvas.buffer_rgba())[..., :3]
        assert np.abs(full.astype(int) - blitted[i]).max() <= 1
    assert not scene.follow


def test_trail_on_top_and_legend_outside(model):
    data, _ = anim.animation_data(model, periods=0.5, frames_per_period=4)
    scene = anim._Scene(data, time_unit="t_m", length_unit="l", dpi=100)
    assert scene.trail.get_zorder() > max(ln.get_zorder() for ln in scene.links)
    scene.fig.canvas.draw()
    leg = scene.ax.get_legend().get_window_extent()
    assert leg.x0 >= scene.ax.get_window_extent().x1  # never over the swimmer
    assert scene.fig.canvas.get_width_height() == (800, 500)
    assert min(t.get_fontsize() for t in scene.ax.get_legend().get_texts()) >= 8


def test_long_swims_get_a_following_view():
    # a synthetic straight swim over 10 body lengths: fixed view would shrink the swimmer
    n = 11
    x = np.linspace(0.0, 20.0, n)
    ends = np.zeros((n, 2, 2, 2))
    ends[:, 0, 0, 0], ends[:, 0, 1, 0] = x - 1, x
    ends[:, 1, 0, 0], ends[:, 1, 1, 0] = x, x + 1
    data = anim.AnimationData(
        t=np.arange(n, dtype=float), ends=ends, field=np.ones((n, 2)), trail=np.c_[x - 0.5, 0 * x]
    )
    frames = _scene_frames(data)
    scene = anim._Scene(data, time_unit="t_m", length_unit="l", dpi=40)
    assert scene.follow
    scene.update(n - 1)
    lo, hi = scene.ax.get_xlim()
    assert lo < x[-1] < hi and hi - lo == pytest.approx(3.0)  # 1.5 body lengths wide
    assert len(frames) == n


@pytest.mark.parametrize(
    "periods, fpp", [(1e308, 20), (1e-320, 20), (float("nan"), 20), (200.0, 20), (1.0, 1)]
)
def test_frame_count_rejects_out_of_range(periods, fpp):
    with pytest.raises(ParameterError):
        anim.frame_count(periods, fpp)


@pytest.mark.parametrize(
    "argv, flag",
    [
        (["--periods", "1e308"], "--periods"),
        (["--periods", "1e-320"], "--periods"),
        (["--fps", "1000"], "--fps"),
        (["--dpi", "5"], "--dpi"),
        (["--transient-periods", "1e308"], "--transient-periods"),
    ],
)
def test_cli_animate_rejects_in_one_line(argv, flag, tmp_path, capsys):
    assert main(["animate", "--out", str(tmp_path / "m.gif"), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and flag in err[0]
    assert not (tmp_path / "m.gif").exists()


def test_cli_animate_help_shows_defaults(capsys):
    with pytest.raises(SystemExit):
        main(["animate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for flag, default in (
        ("--periods", anim.PERIODS), ("--frames-per-period", anim.FRAMES_PER_PERIOD),
        ("--fps", anim.FPS), ("--dpi", anim.DPI),
    ):  # fmt: skip
        metavar = flag.strip("-").upper().replace("-", "_")
        seg = text.split(f"{flag} {metavar} ", 1)[1].split(" --", 1)[0]
        assert f"default {default:g}" in seg, (flag, seg)


def test_a_device_in_um_is_animated_in_um_without_offset():
    from magswim.model.device import device_model
    from magswim.parameters.device import load_device

    d = load_device("example")
    model = device_model(d, 14.6)  # SI: metres and seconds
    data, _ = anim.animation_data(model, periods=0.5, frames_per_period=4)
    um = anim.in_units(data, time_unit="ms", length_unit="um")
    np.testing.assert_allclose(um.ends, data.ends * 1e6, rtol=1e-15)  # 1 m = 1e6 um
    np.testing.assert_allclose(um.t, data.t * 1e3, rtol=1e-15)
    scene = anim._Scene(data, time_unit="s", length_unit="um", dpi=60)
    scene.update(2)
    scene.fig.canvas.draw()
    ax = scene.ax
    assert ax.get_xlabel() == "$x$ [µm]" and ax.get_ylabel() == "$y$ [µm]"
    assert ax.xaxis.get_offset_text().get_text() == ""
    assert ax.yaxis.get_offset_text().get_text() == ""
    # the view spans the swimmer in um: two 10 um links (devices/example.toml)
    width = np.diff(ax.get_xlim())[0]
    assert 20.0 <= width <= 60.0
    assert scene.clock.get_text().endswith(" s")


@pytest.mark.parametrize(
    "argv, units",
    [
        (["--device", "example"], ("um", "s")),  # the file's "10 um"
        (["--length", "0.5 mm", "--frequency", "2 Hz"], ("um", "s")),  # 5e-4 m fits um
        (["--alpha", "5"], ("l", "t_m")),
    ],
)
def test_cli_animate_shows_the_swimmer_in_its_units(argv, units, tmp_path, capsys, monkeypatch):
    seen = {}
    real = anim.write_movie

    def spy(model, out, **kw):
        seen.update(kw)
        return real(model, out, **kw)

    monkeypatch.setattr(anim, "write_movie", spy)
    out = tmp_path / "m.gif"
    rc = main(["animate", *argv, "--out", str(out), "--periods", "0.5", "--frames-per-period",
               "2", "--dpi", "20"])  # fmt: skip
    capsys.readouterr()
    assert rc == 0 and (seen["length_unit"], seen["time_unit"]) == units
