"""pilesim installs like a package: a wheel, installed without -e into a fresh virtualenv, runs."""

import json
import os
import site
import subprocess
import sys
import zipfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_a_wheel_installs_in_a_fresh_virtualenv_and_runs(tmp_path):
    dist = tmp_path / "dist"
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w", str(dist), str(REPO)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert build.returncode == 0, build.stderr[-3000:]
    (wheel,) = dist.glob("pilesim-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "pilesim/data/bench_pile_L75.parquet" in names  # the bench pile is package data
    meta = zipfile.ZipFile(wheel).read(next(n for n in names if n.endswith("METADATA"))).decode()
    assert "Requires-Python: >=3.11" in meta and "Requires-Dist: PyYAML" in meta and "License-Expression: MIT" in meta
    # the dependencies come from this environment; pilesim itself only from the wheel.  Inside a
    # virtualenv, --system-site-packages would expose the base interpreter's packages, not this
    # environment's: a .pth in the new venv names this environment's site directories instead (a
    # path a .pth adds is not itself a site directory, so this environment's editable pilesim is
    # not installed into the new one)
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=300)
    inner = subprocess.run(
        [str(venv / "bin" / "python"), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    outer = [p for p in site.getsitepackages() + [site.getusersitepackages()] if Path(p).is_dir()]
    Path(inner, "outer_environment.pth").write_text("\n".join(outer) + "\n")
    pip = subprocess.run(
        [str(venv / "bin" / "python"), "-m", "pip", "install", "--no-deps", "--quiet", str(wheel)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert pip.returncode == 0, pip.stderr[-3000:]
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    where = subprocess.run(
        [str(venv / "bin" / "python"), "-c", "import pilesim; print(pilesim.__file__)"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    assert str(venv) in where.stdout  # not the checkout
    bench = subprocess.run(
        [str(venv / "bin" / "pilesim"), "bench", "--quick"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert bench.returncode == 0, bench.stderr[-3000:]
    out = json.loads(bench.stdout)
    assert out["steps"] == 5000 and out["particle_steps_per_s"] > 0 and out["initial_grains"] == 588
    for command in ("cost", "export"):
        helped = subprocess.run(
            [str(venv / "bin" / "pilesim"), command, "--help"], env=env, capture_output=True, text=True
        )
        assert helped.returncode == 0 and "usage" in helped.stdout.lower()
