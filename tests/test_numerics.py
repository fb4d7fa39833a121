"""The portable numerics: the same bits whatever CPU the kernels are compiled for.

The workflow's twin run (test_workflow) checks a small study's files; this checks the bench
scene's final state after 100 000 steps, and that the fast mode is what it says."""

import json
import os
import subprocess
import sys

import llvmlite.binding as ll
import pytest


def bench(**env) -> dict:
    run_env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CPU_NAME", "PILESIM_NUMERICS")}
    run_env.update(env)
    cmd = [sys.executable, "-m", "pilesim.bench", "--runs", "1", "--no-split"]
    out = subprocess.run(cmd, capture_output=True, text=True, env=run_env, timeout=600, check=True).stdout
    return json.loads(out)


@pytest.fixture(scope="module")
def portable():
    return bench()


def test_the_default_is_portable_generic_and_uncontracted(portable):
    assert (portable["numerics"], portable["cpu_target"], portable["contract"]) == ("portable", "generic", False)


def test_the_bench_scene_ends_in_the_same_bits_for_the_generic_and_the_host_cpu(portable):
    """The native mode compiles for the host's CPU by name, without contraction: the portable bits."""
    host = ll.get_host_cpu_name()
    assert host != "generic"
    native = bench(PILESIM_NUMERICS="native")
    assert (native["numerics"], native["cpu_target"], native["contract"]) == ("native", host, False)
    assert native["steps"] == portable["steps"] == 100_000
    assert native["final_state_sha256"] == portable["final_state_sha256"]
    assert native["final_grains"] == portable["final_grains"]


def test_the_fast_mode_compiles_for_the_host_with_contraction(portable):
    fast = bench(PILESIM_NUMERICS="fast")
    assert (fast["numerics"], fast["cpu_target"], fast["contract"]) == ("fast", ll.get_host_cpu_name(), True)
    if "+fma" in ll.get_host_cpu_features().flatten():
        # with fused multiply-adds the scene's trajectory is another one (if the CPU has them)
        assert fast["final_state_sha256"] != portable["final_state_sha256"]


def test_a_bad_numerics_mode_is_refused_in_one_line():
    env = {**os.environ, "PILESIM_NUMERICS": "fastest"}
    proc = subprocess.run([sys.executable, "-c", "import pilesim"], capture_output=True, text=True, env=env)
    assert proc.returncode != 0
    assert "PILESIM_NUMERICS='fastest'" in proc.stderr


def test_the_portable_mode_pins_numpy_and_openblas_in_every_job():
    """A job's NumPy runs its baseline SIMD loops whatever the CPU has (the pins the workflow sets)."""
    from pilesim.core.compile import LIBRARY_PINS, pin_libraries

    env = {k: v for k, v in os.environ.items() if k not in (*LIBRARY_PINS, "PILESIM_NUMERICS")}
    assert pin_libraries(env) == LIBRARY_PINS
    probe = "from numpy._core._multiarray_umath import __cpu_features__ as f; print(f['X86_V3'], f['AVX2'])"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env, check=True)
    assert out.stdout.split()[0] == "False"  # dispatch held below x86-64-v3 (AVX2 itself still reported)
    mine = dict(env, OPENBLAS_NUM_THREADS="2")
    assert pin_libraries(mine)["OPENBLAS_NUM_THREADS"] == "2"  # a value the user set stays
