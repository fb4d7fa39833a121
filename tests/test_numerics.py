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


#: the only floating-point operations whose IEEE result does not depend on the instructions chosen for
#: them, as LLVM intrinsics (the integer and memory intrinsics are exact by nature)
EXACT_FLOAT_INTRINSICS = ("fabs", "sqrt", "floor", "ceil", "copysign", "trunc")
PROBE = r"""
import json, re, sys
from numba.core.registry import CPUDispatcher
import pilesim.core.contacts, pilesim.core.figures, pilesim.core.floor, pilesim.core.forces
import pilesim.core.integrate, pilesim.core.neighbours
from pilesim.deposition import deposit
from pilesim.discharge import discharge
discharge(deposit(10.0, 3, pile_id=0), 4.0)  # compiles every kernel a pile and a discharge run
FLAGS = r"\bf(?:add|sub|mul|div|rem|neg|cmp)\s+((?:fast|nnan|ninf|nsz|arcp|contract|afn|reassoc)\b)"
LIBM = r"call [^@\n]*@(exp|log|pow|sin|cos|tan|atan2?|hypot|cbrt|expm1|log1p)\b"
INEXACT = r"fm(add|sub)|fnm(add|sub)|rcp|rsqrt"
MNEMONIC = r"^\s+(v?[a-z][a-z0-9]*)\s"
out = {}
for module in (pilesim.core.contacts, pilesim.core.figures, pilesim.core.floor, pilesim.core.forces,
               pilesim.core.integrate, pilesim.core.neighbours):
    for name, f in vars(module).items():
        if isinstance(f, CPUDispatcher) and f.signatures and f.__module__ == module.__name__:
            sig = f.signatures[0]
            ir, asm = f.inspect_llvm(sig), f.inspect_asm(sig)
            out[f"{module.__name__}.{name}"] = {
                "flags": sorted(set(re.findall(FLAGS, ir))),
                "float_intrinsics": sorted(set(re.findall(r"@llvm\.([a-z]+)\.(?:v\d+)?f(?:32|64)\b", ir))),
                "libm": sorted(set(re.findall(LIBM, ir))),
                "asm": sorted(set(m for m in re.findall(MNEMONIC, asm, re.M) if re.search(INEXACT, m))),
                "ir_chars": len(ir),
            }
json.dump(out, sys.stdout)
"""


@pytest.mark.parametrize("mode", ["portable", "native"])
def test_every_kernel_is_strict_ieee_by_construction(mode, tmp_path):
    """Why a wider target cannot change a bit: in every compiled kernel (inlined helpers included), no
    floating-point instruction carries a fast-math flag (no contraction, no reassociation, no
    approximation), the only floating-point intrinsics are exact ones, no libm function is called, and
    the machine code holds no fused multiply-add and no approximate reciprocal or square root; so any
    instruction set LLVM selects computes each operation as the IEEE one the source writes."""
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CPU_NAME", "PILESIM_NUMERICS")}
    env.update(PILESIM_NUMERICS=mode, NUMBA_CACHE_DIR=str(tmp_path))  # compiled here, so inspectable
    proc = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, env=env, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    kernels = json.loads(proc.stdout)
    assert {"pilesim.core.integrate.advance", "pilesim.core.forces.compute_forces"} <= set(kernels)
    for name, k in kernels.items():
        assert k["ir_chars"] > 0, name
        assert k["flags"] == [], (name, k["flags"])
        assert set(k["float_intrinsics"]) <= set(EXACT_FLOAT_INTRINSICS), (name, k["float_intrinsics"])
        assert k["libm"] == [] and k["asm"] == [], (name, k["libm"], k["asm"])
    assert any("sqrt" in k["float_intrinsics"] for k in kernels.values())  # the probe reads the intrinsics


def test_the_probe_sees_the_contraction_of_the_fast_mode(tmp_path):
    """The check above can fail: in the fast mode the same probe finds the contract flag."""
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CPU_NAME", "PILESIM_NUMERICS")}
    env.update(PILESIM_NUMERICS="fast", NUMBA_CACHE_DIR=str(tmp_path))
    proc = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, env=env, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    kernels = json.loads(proc.stdout).values()
    assert any("contract" in k["flags"] for k in kernels)
    if "+fma" in ll.get_host_cpu_features().flatten():  # and, where the CPU has them, fused multiply-adds
        assert any(k["asm"] for k in kernels)
