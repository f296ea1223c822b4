"""What made a report: the magswim version, the git commit of its sources, the date, the command."""

from __future__ import annotations

import datetime as _dt
import subprocess
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

#: Where the sources of magswim lie (the git work tree, when run from a checkout).
SOURCE_DIR = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Provenance:
    """What made the report: magswim version, git commit (or why none), UTC date, command."""

    version: str
    commit: str
    date: str
    command: str


def installed_version() -> str:
    """The installed magswim version, or ``"unknown (not installed)"``."""
    try:
        return metadata.version("magswim")
    except metadata.PackageNotFoundError:
        return "unknown (not installed)"


def git_commit(src: Path = SOURCE_DIR) -> str:
    """``git rev-parse HEAD`` of the tree holding ``src``, with " (with uncommitted changes)"
    when tracked files differ; "not a git checkout" where git or the repository is missing."""
    try:
        out = subprocess.run(
            ["git", "-C", str(src), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        )
        dirty = subprocess.run(
            ["git", "-C", str(src), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "not a git checkout"
    return out.stdout.strip() + (" (with uncommitted changes)" if dirty else "")


def provenance(command: str) -> Provenance:
    """The installed magswim version, the commit of the source tree it runs from (``git
    rev-parse``; "not a git checkout" for an installed wheel), the UTC time and ``command``."""
    date = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
    return Provenance(installed_version(), git_commit(), date, command)


__all__ = ["SOURCE_DIR", "Provenance", "git_commit", "installed_version", "provenance"]
