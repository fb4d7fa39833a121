"""How the time-stepping kernels are compiled: the flags they share, in one place.

Three modes, chosen by the environment variable ``PILESIM_NUMERICS`` before the first import
of :mod:`pilesim` (the workflow sets it from the configuration key ``numerics``):

``portable`` (the default)
    The kernels are compiled for LLVM's baseline CPU of the architecture (``generic``: SSE2 on
    x86-64, plain NEON on AArch64) and without contraction, so every floating-point operation is
    the IEEE one the source writes, rounded once, in the order it writes.  The only functions the
    kernels call are ``sqrt`` and ``floor``, both exact in IEEE arithmetic, and the random streams
    are NumPy's PCG64 (:func:`pilesim.deposition.pile_rng`), the same bits on every platform.  A
    state therefore follows from its inputs bit for bit on any CPU that LLVM targets.
    ``NUMBA_CPU_NAME`` still overrides the target (the tests compile for the host's name too and
    compare the bits).

``native``
    The host's CPU, without contraction: the same IEEE operations as ``portable``, rounded the same
    way (LLVM keeps a strict floating-point program's results whatever instructions it selects), so
    the bits are the portable ones -- which the tests check on every machine they run on, for the
    bench scene and for every file of a small study -- with the host's vector units: faster than
    ``portable`` (docs/performance.md#numerics).  Why no wider target can change a bit is checked
    on the compiled kernels themselves (tests/test_numerics.py): no floating-point instruction
    carries a fast-math flag, the only floating-point intrinsics are exact ones (fabs, sqrt,
    floor), no libm function is called, and the machine code holds no fused multiply-add and no
    approximate reciprocal, so every instruction LLVM may select computes the IEEE operation the
    source writes.  What ``portable`` adds is one instruction set for every CPU.

``fast``
    The host's CPU, and ``fastmath={"contract"}``: LLVM fuses a multiplication and the addition it
    feeds into one fused multiply-add where the CPU has it (x86-64-v3 and newer, every AArch64).
    Barely faster than ``native`` (docs/performance.md#numerics), and the bits then depend on the
    CPU: a pile is another sample of the same study.  The mode is recorded in
    ``results/kernels.json`` and ``results/config_used.yaml``.

No other fast-math flag is ever taken: NaN and infinity keep their IEEE meaning (the non-finite
checks rely on it), no sum is reassociated, and no division or square root is approximated.

Outside the kernels, the analysis calls NumPy and SciPy, which choose their own code at run time:
NumPy's SIMD loops by the CPU's features (its float64 ``exp`` and ``log`` differ in the last bit
with AVX-512) and OpenBLAS its kernels by the CPU's name, with a thread count that changes the order
of a sum.  In the portable and native modes the workflow pins both for every job (:data:`LIBRARY_PINS`): NumPy's
x86-64-v2 baseline, OpenBLAS's Nehalem kernels, one thread.  What is still not pinned: the C
library's ``exp``/``log``/``pow`` behind NumPy's baseline loops and SciPy's fits (glibc chooses an
FMA variant at run time), and any platform other than x86-64 for the two pins above.
"""

import os

from numba.core import config as _numba_config

#: the admissible values of ``PILESIM_NUMERICS``
MODES = ("portable", "native", "fast")
#: the LLVM CPU the portable mode compiles for
PORTABLE_CPU = "generic"


def numerics_mode() -> str:
    """The mode named by ``PILESIM_NUMERICS`` (``portable`` when unset)."""
    mode = os.environ.get("PILESIM_NUMERICS", "portable").strip() or "portable"
    if mode not in MODES:
        raise ValueError(f"PILESIM_NUMERICS={mode!r}: expected one of {', '.join(MODES)}")
    return mode


NUMERICS = numerics_mode()

if NUMERICS == "portable" and not os.environ.get("NUMBA_CPU_NAME"):
    # read by Numba's CPU codegen when it first compiles, so this must precede any kernel
    _numba_config.CPU_NAME = PORTABLE_CPU
    _numba_config.CPU_FEATURES = ""


#: environment of every job in the portable and native modes: NumPy's SIMD dispatch held at its x86-64-v2
#: baseline, OpenBLAS held to one kernel family and one thread (names another platform does not
#: know are ignored by both libraries)
LIBRARY_PINS = {
    "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR",
    "OPENBLAS_CORETYPE": "Nehalem",
    "OPENBLAS_NUM_THREADS": "1",
}


def pin_libraries(environ: dict) -> dict:
    """Set :data:`LIBRARY_PINS` in ``environ`` (a job's environment) unless the mode is fast, leaving
    any value the user set; the pins in force."""
    if NUMERICS == "fast":
        return {}
    for name, value in LIBRARY_PINS.items():
        environ.setdefault(name, value)
    return {name: environ[name] for name in LIBRARY_PINS}


def compile_target() -> dict:
    """What the kernels are compiled for: the mode, the CPU name and features LLVM is given."""
    import llvmlite.binding as ll

    cpu = _numba_config.CPU_NAME or ll.get_host_cpu_name()
    features = _numba_config.CPU_FEATURES
    return {
        "numerics": NUMERICS,
        "cpu_target": cpu,
        "cpu_features": "host" if features is None else (features or "baseline"),
        "contract": NUMERICS == "fast",
    }


#: options of every kernel that advances a state (forces, neighbour list, time loop)
KERNEL = {
    "cache": True,
    "boundscheck": False,
    "error_model": "numpy",
    "fastmath": {"contract"} if NUMERICS == "fast" else False,
}
