"""The import graph of src/magswim follows the layer order documented in docs/CONTRIBUTING.md.

The order is read from the document (the line ``parameters -> model -> ... -> cli`` under
"Layers"), so the document and this test cannot drift apart: changing the order in one place and
not the other fails here.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "magswim"
CONTRIBUTING = ROOT / "docs" / "CONTRIBUTING.md"

# modules at the top of src/magswim usable from every layer (documented in CONTRIBUTING.md)
BASE_MODULES = ("errors", "_validation", "_numerics", "_process")
# private implementation modules of the periodic solver: only solvers/periodic may import them
PERIODIC = "magswim.solvers.periodic"


def documented_layers() -> list[str]:
    """The layer order, lowest first, from the ``a -> b -> ...`` line of CONTRIBUTING.md."""
    text = CONTRIBUTING.read_text()
    lines = [ln.strip() for ln in text.splitlines() if re.fullmatch(r"\s*\w+( -> \w+)+\s*", ln)]
    assert len(lines) == 1, f"expected one layer-order line in {CONTRIBUTING}, found {lines}"
    return lines[0].split(" -> ")


def documented_folders() -> dict[str, str]:
    """Rows of the folder table: ``| `magswim/<folder>/` | ... |`` -> the row's text."""
    rows = re.findall(r"^\| `magswim/(\w+)/` \|(.*)$", CONTRIBUTING.read_text(), re.M)
    return dict(rows)


def module_name(path: Path) -> str:
    rel = path.relative_to(SRC.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def all_modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(SRC.rglob("*.py"))}


def imported_modules(path: Path, modules: dict[str, Path], this: str | None = None) -> set[str]:
    """Every ``magswim.*`` module imported anywhere in the file (module level, in functions, and
    under ``TYPE_CHECKING``). ``from magswim.x import y`` counts as ``magswim.x.y`` when that is a
    module, else as ``magswim.x``; ``from magswim import __version__`` (metadata) counts as
    nothing."""
    tree = ast.parse(path.read_text(), filename=str(path))
    this = this or module_name(path)
    package = this if path.name == "__init__.py" else this.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == "magswim")
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative import: resolve against this module's package
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod.split(".")[0] != "magswim":
                continue
            for alias in node.names:
                if mod == "magswim" and alias.name.startswith("__"):
                    continue  # package metadata (``__version__``) is not a layer dependency
                sub = f"{mod}.{alias.name}"
                found.add(sub if sub in modules else mod)
    return found


def layer_of(module: str, layers: list[str]) -> int:
    """Index of the module's layer: -1 for the base modules, len(layers) for ``magswim`` itself
    (the package ``__init__`` re-exports everything, so it sits above every layer)."""
    parts = module.split(".")
    if len(parts) == 1:
        return len(layers)
    if parts[1] in BASE_MODULES:
        return -1
    return layers.index(parts[1])


def test_documented_order_matches_the_packages():
    layers = documented_layers()
    packages = sorted(p.parent.name for p in SRC.glob("*/__init__.py"))
    assert sorted(layers) == packages, "every package of src/magswim is one documented layer"
    assert layers[0] == "parameters" and layers[-1] == "cli"
    folders = documented_folders()
    assert sorted(folders) == packages, "CONTRIBUTING.md has one table row per folder"
    # each row says what the folder may import, naming the layer just below it (if any)
    for i, name in enumerate(layers):
        row = folders[name]
        assert "may import" in row, name
        if i:
            assert f"`{layers[i - 1]}`" in row, (name, row)
    top = sorted(p.stem for p in SRC.glob("*.py") if p.stem != "__init__")
    assert top == sorted(BASE_MODULES), "only the documented base modules sit at the top level"
    text = CONTRIBUTING.read_text()
    for base in BASE_MODULES:
        assert f"`{base}.py`" in text, base


def test_no_module_imports_a_higher_layer():
    layers = documented_layers()
    modules = all_modules()
    violations = []
    for name, path in modules.items():
        own = layer_of(name, layers)
        for imp in imported_modules(path, modules):
            if layer_of(imp, layers) > own:
                violations.append(f"{name} imports {imp}")
    assert not violations, "\n".join(violations)


def test_base_modules_import_only_base_modules():
    layers = documented_layers()
    modules = all_modules()
    for base in BASE_MODULES:
        imps = imported_modules(modules[f"magswim.{base}"], modules)
        assert all(layer_of(m, layers) == -1 for m in imps), (base, imps)


@pytest.mark.parametrize("root", [SRC, ROOT / "benchmarks"], ids=["src", "benchmarks"])
def test_private_periodic_modules_stay_inside_the_solver(root):
    modules = all_modules()
    private = {m for m in modules if m.startswith(PERIODIC + "._")}
    assert private, "solvers/periodic has private implementation modules"
    violations = []
    for path in sorted(root.rglob("*.py")):
        name = module_name(path) if root == SRC else path.name
        if name.startswith(PERIODIC):
            continue
        bad = imported_modules(path, modules, this=name) & private
        violations += [f"{name} imports {m}" for m in sorted(bad)]
    assert not violations, "\n".join(violations)


def test_the_checker_sees_a_violation(tmp_path):
    """The import collector finds imports inside functions and under TYPE_CHECKING, and the
    layer map ranks them, so a planted upward import would be caught."""
    src = tmp_path / "magswim" / "model" / "bad.py"
    src.parent.mkdir(parents=True)
    src.write_text(
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n    from magswim.gait import GaitResult\n"
        "def f():\n    import magswim.paper.numbers\n    from magswim import theory, __version__\n"
        "    from magswim import sweep\n"
    )
    found = imported_modules(src, {"magswim.theory": src}, this="magswim.model.bad")
    assert found == {"magswim", "magswim.gait", "magswim.paper.numbers", "magswim.theory"}
    layers = documented_layers()
    assert all(layer_of(m, layers) > layer_of("magswim.model.bad", layers) for m in found)


#: What a solver may import of the model: the assembled model and the shape-dynamics contract
#: (with the factory choosing its evaluator). Concrete drag models (``rft``), bodies, magnetics,
#: kinematics, joint laws and the evaluators themselves are the model's business: a new one must
#: plug in without a solver knowing it.
SOLVER_MODEL_IMPORTS = {
    "magswim.model",
    "magswim.model.chain",
    "magswim.model.shape_contract",
    "magswim.model.shape_dynamics",
}


def test_solvers_see_the_model_through_its_contract_only():
    modules = all_modules()
    violations = []
    for name, path in modules.items():
        if not name.startswith("magswim.solvers"):
            continue
        seen = {m for m in imported_modules(path, modules) if m.startswith("magswim.model")}
        violations += [f"{name} imports {m}" for m in sorted(seen - SOLVER_MODEL_IMPORTS)]
    assert not violations, "\n".join(violations)
    # the rule has teeth: the model package does hold concrete components the solvers avoid
    assert {"magswim.model.rft", "magswim.model.body", "magswim.model.two_link"} <= set(modules)


#: The size rule: no module over ``MAX_MODULE_LINES`` lines, no function whose body (docstring
#: excluded) is over ``MAX_FUNCTION_LINES`` lines unless a comment in it starting with
#: ``# one piece:`` says why it must be one piece.
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 60
WHY_ONE_PIECE = "# one piece:"

#: Known exceptions, each in another helper's work in progress at the time the rule was added
#: (issue 22): they are to be split there; an entry that no longer fails fails this test, so
#: the list only shrinks.
SIZE_ALLOWED: set[str] = set()


def _body_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    body = node.body
    first = body[0]
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
        if len(body) == 1:
            return 0
        first = body[1]
    return node.end_lineno - first.lineno + 1


def _long_functions(node: ast.AST, lines: list[str], prefix: str) -> list[str]:
    """Qualified names of the functions under ``node`` over the rule without a reason."""
    found = []
    for child in ast.iter_child_nodes(node):
        if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            qual = f"{prefix}{child.name}"
            if not isinstance(child, ast.ClassDef):
                source = "\n".join(lines[child.lineno - 1 : child.end_lineno])
                if _body_lines(child) > MAX_FUNCTION_LINES and WHY_ONE_PIECE not in source:
                    found.append(qual)
            found += _long_functions(child, lines, qual + ".")
    return found


def size_violations(root: Path) -> set[str]:
    """``"module <name>"`` and ``"function <module>.<qualified name>"`` over the size rule."""
    out = set()
    for path in sorted(root.rglob("*.py")):
        text = path.read_text()
        lines = text.splitlines()
        name = module_name(path) if root == SRC else path.stem
        if len(lines) > MAX_MODULE_LINES:
            out.add(f"module {name}")
        out.update(f"function {name}.{q}" for q in _long_functions(ast.parse(text), lines, ""))
    return out


def test_no_module_or_function_is_too_long():
    found = size_violations(SRC)
    assert not found - SIZE_ALLOWED, "\n".join(sorted(found - SIZE_ALLOWED))
    assert not SIZE_ALLOWED - found, f"fixed, remove from SIZE_ALLOWED: {SIZE_ALLOWED - found}"


def test_the_size_rule_sees_a_long_function_and_its_reason(tmp_path):
    body = "\n".join(f"    x{i} = {i}" for i in range(MAX_FUNCTION_LINES + 1))
    (tmp_path / "long.py").write_text(f'def f():\n    """Doc."""\n{body}\n')
    (tmp_path / "ok.py").write_text(f"def g():\n    {WHY_ONE_PIECE} a reason\n{body}\n")
    (tmp_path / "short.py").write_text("def h():\n" + "\n".join(body.splitlines()[:60]) + "\n")
    (tmp_path / "big.py").write_text("x = 1\n" * (MAX_MODULE_LINES + 1))
    assert size_violations(tmp_path) == {"function long.f", "module big"}
