import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def snakemake(workdir, *args, check=True, env=None):
    proc = subprocess.run(["snakemake", *args], cwd=workdir, capture_output=True, text=True, timeout=900, env=env)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


def copy_workflow(dest: Path) -> Path:
    """The workflow's own files (no results) in ``dest``."""
    for name in ("Snakefile", "workflow", "config"):
        src = REPO / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, dest / name)
    return dest


@pytest.fixture(scope="session")
def test_study(tmp_path_factory):
    """config/test.yaml run to completion in a copy of the workflow, once per session.

    Read-only: the workflow tests change a copy of it, and the real-SLURM test compares its
    cluster run with it, so that the suite pays for one local run of the study, not two."""
    work = copy_workflow(tmp_path_factory.mktemp("test_study"))
    snakemake(work, "--cores", "2", "--configfile", "config/test.yaml")
    return work
