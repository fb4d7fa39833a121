"""The real-SLURM round trip (tests/cluster/slurm_localhost.sh).

Installs and starts system daemons, so it runs only when asked:
PILESIM_SLURM_TEST=1 python -m pytest tests/cluster (as root)."""

import os
import subprocess
from pathlib import Path

import pytest

SCRIPT = Path(__file__).with_name("slurm_localhost.sh")


@pytest.mark.skipif(
    os.environ.get("PILESIM_SLURM_TEST") != "1", reason="set PILESIM_SLURM_TEST=1 (root; installs SLURM)"
)
def test_slurm_run_is_identical_to_a_local_run(test_study):
    # the test suite's local run of config/test.yaml is the reference; the script checks too that
    # every discharge group asked for one core (the profile's cores: 1)
    proc = subprocess.run(["bash", str(SCRIPT), str(test_study)], capture_output=True, text=True, timeout=3600)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    assert "identical to the local run" in proc.stdout
    assert "CPU(s)" in proc.stdout  # at least one group job went through the cluster
