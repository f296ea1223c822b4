"""What made a report (magswim.paper.report.provenance)."""

import re
import shutil

import pytest

from magswim.paper.report import provenance as prov


def test_git_commit_outside_a_checkout(tmp_path):
    assert prov.git_commit(tmp_path) == "not a git checkout"


@pytest.mark.skipif(shutil.which("git") is None, reason="needs git")
def test_git_commit_of_the_sources():
    commit = prov.git_commit()
    if commit != "not a git checkout":  # an installed wheel has none
        assert re.match(r"[0-9a-f]{40}( \(with uncommitted changes\))?$", commit), commit


def test_provenance_fields():
    p = prov.provenance("magswim reproduce --quick")
    assert p.command == "magswim reproduce --quick"
    assert re.fullmatch(r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC", p.date)
    assert p.version == prov.installed_version() and p.version
