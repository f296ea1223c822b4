"""``magswim simulate`` (magswim.cli.commands.simulate): the CSV and the figure in one set of
units (issue 28: the CSV said ``t [t_m]`` while the PNG's colour bar said ``t [s]``)."""

import numpy as np
import pytest

from magswim.cli.commands import simulate as cmd
from magswim.cli.main import main


@pytest.fixture
def figures(monkeypatch):
    """The figures ``simulate`` saves (``magswim.plotting.style.save`` recorded, then run)."""
    import magswim.plotting.style as style

    saved, real = [], style.save

    def record(fig, path, **kw):
        fig.canvas.draw()
        saved.append(fig)
        return real(fig, path, **kw)

    monkeypatch.setattr(style, "save", record)
    return saved


def _labels(fig):
    axes = fig.axes + [c for ax in fig.axes for c in ax.child_axes]
    return " ".join(a.get_xlabel() + " " + a.get_ylabel() for a in axes)


def test_dimensionless_run_in_l_and_t_m(tmp_path, figures, capsys):
    stem = tmp_path / "fig1"
    assert main(["simulate", "--t-end", "5", "--points", "51", "--out", str(stem)]) == 0
    assert "integrated to t = 5 t_m" in capsys.readouterr().out
    header = stem.with_suffix(".csv").read_text().splitlines()[0]
    assert header.startswith("t_t_m,x_l,y_l")  # the JSON's names (docs/output.md)
    (fig,) = figures
    labels = _labels(fig)
    assert "snapshot time $t$ [$t_m$]" in labels and "$x$ [$l$]" in labels
    assert "[s]" not in labels and "[m]" not in labels


def test_device_run_in_seconds_and_micrometres(tmp_path, figures, capsys):
    stem = tmp_path / "micro"
    argv = ["simulate", "--device", "example", "--frequency", "10Hz", "--periods", "2"]
    assert main(argv + ["--points", "41", "--out", str(stem)]) == 0
    assert "integrated to t = 0.2 s" in capsys.readouterr().out  # 2 periods at 10 Hz
    header = stem.with_suffix(".csv").read_text().splitlines()[0]
    assert header.startswith("t_s,x_m,y_m")
    data = np.loadtxt(stem.with_suffix(".csv"), delimiter=",", skiprows=1)
    (fig,) = figures
    labels = _labels(fig)
    assert "snapshot time $t$ [s]" in labels and "$x$ [µm]" in labels
    # the zoom panel's path is the CSV's x in micrometres
    np.testing.assert_allclose(fig.axes[2].get_lines()[0].get_xdata(), data[:, 1] / 1e-6)


def test_physical_flags_in_a_fitting_prefix(tmp_path):
    # as magswim animate: a 10 um link given in metres is shown in µm (1e-6 m per unit)
    from magswim.cli.main import build_parser

    args = build_parser().parse_args(["simulate", "--length", "1e-5", "--out", str(tmp_path / "a")])
    prob = cmd.problem_from_args(args)
    assert cmd.plot_length_unit(args, prob) == ("µm", pytest.approx(1e-6))
