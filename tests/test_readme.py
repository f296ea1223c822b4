"""The README's Python example runs and prints what it claims."""

import re
import subprocess
import sys
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_starts_with_the_two_commands():
    text = README.read_text()
    head = text.split("\n## ")[0]
    assert "make demo" in head and "make test" in head


def test_readme_python_example_runs():
    block = re.search(r"```python\n(.*?)```", README.read_text(), re.S).group(1)
    assert len(block.strip().splitlines()) <= 12
    out = subprocess.run([sys.executable, "-c", block], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.split("\n")
    X, V = map(float, lines[0].split())
    # the Fig. 1 swimmer moves forward; V = omega X/(2 pi) with omega = 1
    assert X > 0.03
    assert abs(V - X / (2 * 3.141592653589793)) < 1e-12
    # leading order over-estimates the exact value at eps = 0.4 (paper, after eq. 8)
    assert float(lines[1]) > X
    a, b = map(float, lines[2].split())
    assert abs(a - b) < 1e-12
