"""``magswim gait --method march``: honest outcomes and bounded work (issue 21, item 3)."""

from __future__ import annotations

import json

from magswim.cli.main import main


def run(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err.strip().splitlines()


def test_march_on_a_bent_branch_says_why_it_differs_from_periodic(capsys):
    point = ["--alpha", "2.497119784179631", "--beta", "-0.7516329627436877",
             "--eps", "0.6076276898698837", "--omega", "15.26808287073665"]  # fmt: skip
    code, _, err = run(["gait", *point, "--json"], capsys)
    assert code == 2 and "unstable_parameters" in err[0]
    code, out, _ = run(["gait", *point, "--method", "march", "--json"], capsys)
    js = json.loads(out)
    # before: "success", "X settled after 29 periods", not a word about the straight state
    assert code == 0 and "another branch" in js["message"]
    assert "unstable_parameters" in js["message"] and "eq. 5" in js["message"]
    assert max(abs(complex(m["real"], m["imag"]) if isinstance(m, dict) else m)
               for m in js["floquet_multipliers"]) < 1  # fmt: skip


def test_march_limits_are_one_line_messages(capsys):
    # each ran 33-100 s before failing; now each stops at its limit, naming it
    for argv, word in [
        (["--alpha", "1", "--eps", "1", "--omega", "1000"], "max_nfev"),
        (["--alpha", "-5"], "joint angle passed 100 rad"),
    ]:
        code, _, err = run(["gait", *argv, "--method", "march"], capsys)
        assert code == 2 and len(err) == 1 and err[0].startswith("magswim: error:"), err
        assert word in err[0]
