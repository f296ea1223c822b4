"""``magswim animate`` (:mod:`magswim.cli.commands.animate`): movie flags, JSON, text, errors."""

from __future__ import annotations

import json

import pytest
from PIL import Image

from magswim.cli.main import main

#: A tiny movie: one period of 8 frames at 20 dpi (8 x 5 in: 160 x 100 px), well under 2 s.
TINY = ["--periods", "1", "--frames-per-period", "8", "--dpi", "20", "--fps", "4"]


def run(argv, capsys):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_summary_is_the_written_file(tmp_path, capsys):
    path = tmp_path / "m.gif"
    code, out, _ = run(["animate", "--out", str(path), *TINY, "--json"], capsys)
    res = json.loads(out)
    assert code == 0 and res["file"] == str(path)
    # a second route: the GIF read back by Pillow; 1 period x 8 frames and its closing frame
    with Image.open(path) as im:
        assert im.n_frames == res["frames"] == 9
        assert im.size == (res["width_px"], res["height_px"]) == (160, 100)
    assert res["fps"] == 4 and res["movie_duration_s"] == pytest.approx(9 / 4)
    # no swimmer flags: the default swimmer (the help names it the paper's Fig. 1 example)
    assert (res["alpha"], res["beta"], res["eps"]) == (4.8, 0.0, 0.4)


def test_text_is_one_line(tmp_path, capsys):
    path = tmp_path / "m.gif"
    code, out, err = run(["animate", "--out", str(path), *TINY], capsys)
    assert code == 0 and err == "" and out.count("\n") == 1
    assert out.startswith(f"wrote {path}: 9 frames at 4 fps = 2.2 s movie, 160 x 100 px")


@pytest.mark.parametrize(("flag", "value"), [("--fps", "101"), ("--dpi", "10"), ("--dpi", "401")])
def test_out_of_range_movie_flag_is_exit_2_one_line_before_any_work(tmp_path, capsys, flag, value):
    path = tmp_path / "m.gif"
    code, out, err = run(["animate", "--out", str(path), *TINY, flag, value], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert err.startswith("magswim: error:") and flag in err
    assert not path.exists()  # validated before the integration and the rendering
