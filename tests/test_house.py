"""The house rules: the repository stands alone, the layers hold, the code is linted and formatted."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def tracked_files():
    out = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True)
    if out.returncode != 0:
        pytest.skip("not a git checkout")
    return [REPO / f for f in out.stdout.splitlines() if (REPO / f).is_file()]


def test_no_tracked_file_points_outside_the_repository():
    # the model is documented in docs/model.md; a clone has nothing beside it
    needle = "shared" + "/"  # the folder beside the checkout, spelt in two so that this file passes
    offenders = []
    for path in tracked_files():
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue
        if needle in text:
            offenders.append(str(path.relative_to(REPO)))
    assert offenders == []


def test_the_model_is_documented_inside_the_repository():
    text = (REPO / "docs" / "model.md").read_text()
    for section in ("Units", "Grains", "Contact forces", "Integration", "Deposition", "Discharge", "Defaults"):
        assert section in text, section


def _tool(name):
    exe = shutil.which(name) or str(Path(sys.executable).with_name(name))
    if not Path(exe).exists():
        pytest.fail(f"{name} is not installed: pip install -r environment.txt")
    return exe


def test_layers_hold():
    # pyproject.toml [tool.importlinter]: core imports nothing above it, the
    # Simulation no protocol, a protocol nothing of the workflow layer
    proc = subprocess.run([_tool("lint-imports")], cwd=REPO, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:]


@pytest.mark.parametrize("args", [["check"], ["format", "--check"]])
def test_ruff_is_clean(args):
    proc = subprocess.run(
        [_tool("ruff"), *args, "src", "tests", "workflow/scripts"], cwd=REPO, capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-1000:]


#: a named tuple's public methods, spelled with one underscore so as not to clash with its fields
NAMEDTUPLE_API = {"_fields", "_replace", "_asdict", "_make", "_field_defaults"}


def private_names_imported_across_modules(root: Path) -> list[str]:
    """Every ``from m import _name``, and every ``x._name`` where x was imported from the package (a
    module, a class), under ``root``: a private name used outside the module that defines it."""
    import ast

    found = []
    for path in sorted(root.rglob("*.py")):
        tree = ast.parse(path.read_text())
        imported = set()  # names bound by an import from the package (modules, classes, functions)
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                internal = node.level > 0 or (node.module or "").startswith("pilesim")
                for alias in node.names:
                    if internal and alias.name.startswith("_") and not alias.name.startswith("__"):
                        found.append(f"{path.relative_to(root)}: from {node.module or '.'} import {alias.name}")
                    if internal:
                        imported.add(alias.asname or alias.name)
            elif isinstance(node, ast.Import):
                imported.update(a.asname or a.name for a in node.names if a.name.startswith("pilesim"))
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Attribute)
                and isinstance(node.value, ast.Name)
                and node.value.id in imported
                and node.attr.startswith("_")
                and not node.attr.startswith("__")
                and node.attr not in NAMEDTUPLE_API
            ):
                found.append(f"{path.relative_to(root)}: {node.value.id}.{node.attr}")
    return found


def test_no_private_name_is_used_outside_its_module():
    assert private_names_imported_across_modules(REPO / "src" / "pilesim") == []


def test_the_private_name_check_can_fail(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "a.py").write_text("from .b import _helper\nfrom . import fits\nx = fits._centres\n")
    assert private_names_imported_across_modules(pkg) == ["a.py: from b import _helper", "a.py: fits._centres"]


def test_each_rule_file_calls_the_adapters_of_its_own_module():
    """workflow/rules/<stage>.smk (or workflow/rules/<stage>/<study>.smk) runs scripts that call
    pilesim.pipeline.<stage> (or a module of that package) only."""
    import re

    from pilesim import pipeline

    wrong, seen = [], 0
    rules = REPO / "workflow" / "rules"
    for smk in sorted(rules.rglob("*.smk")):
        stage = smk.relative_to(rules).parts[0].removesuffix(".smk")
        for script in re.findall(r'"(?:\.\./)+scripts/(\w+)\.py"', smk.read_text()):
            seen += 1
            for name in re.findall(r"pipeline\.(\w+)\(", (REPO / "workflow" / "scripts" / f"{script}.py").read_text()):
                module = getattr(pipeline, name).__module__
                own = module == f"pilesim.pipeline.{stage}" or module.startswith(f"pilesim.pipeline.{stage}.")
                if name != "logged" and not own:
                    wrong.append(f"{smk.name} -> {script}.py -> {module}.{name}")
    assert wrong == [] and seen == len(list((REPO / "workflow" / "scripts").glob("*.py")))


def test_the_scripts_pass_every_value_by_name():
    """A script calls its adapter with keywords only, so a new parameter cannot shift the others."""
    import ast

    positional = []
    for script in sorted((REPO / "workflow" / "scripts").glob("*.py")):
        for node in ast.walk(ast.parse(script.read_text())):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and getattr(node.func.value, "id", "") == "pipeline"
                and node.func.attr != "logged"
                and node.args
            ):
                positional.append(f"{script.name}: pipeline.{node.func.attr}")
    assert positional == []


#: modules over 400 lines and functions over 80 (kernels: 120) allowed, at their size: none since
#: 0.3.0 split the last of them; an exception added here may not grow
OVERSIZE: dict[str, int] = {}


def oversize(root: Path) -> dict[str, int]:
    """Modules over 400 lines and functions over 80 lines (120 in core/) under ``root``."""
    import ast

    found = {}
    for path in sorted(root.rglob("*.py")):
        name = path.relative_to(root).as_posix()
        text = path.read_text()
        if len(text.splitlines()) > 400:
            found[name] = len(text.splitlines())
        limit = 120 if name.startswith("core/") else 80
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef) and node.end_lineno - node.lineno + 1 > limit:
                found[f"{name}:{node.name}"] = node.end_lineno - node.lineno + 1
    return found


def test_no_module_or_function_outgrows_the_limits():
    found = oversize(REPO / "src" / "pilesim")
    new = {k: v for k, v in found.items() if k not in OVERSIZE}
    grown = {k: (OVERSIZE[k], v) for k, v in found.items() if k in OVERSIZE and v > OVERSIZE[k]}
    assert new == {} and grown == {}
    # a split one leaves the list (so that the list says what is still to split)
    assert set(OVERSIZE) <= set(found), sorted(set(OVERSIZE) - set(found))
