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
