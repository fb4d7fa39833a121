"""How the time-stepping kernels are compiled: the flags they share, in one place.

``fastmath={"contract"}`` lets LLVM fuse a multiplication and the addition it feeds into one
fused multiply-add, rounded once instead of twice, as C compilers do by default where the CPU
has the instruction.  It is the only fast-math flag the engine takes: NaN and infinity keep
their IEEE meaning (the non-finite checks rely on it), no sum is reassociated, and no division
or square root is replaced by an approximation.  A state still follows from its inputs bit for
bit on a given machine; a CPU without FMA (older than x86-64-v3) rounds differently.  What it
saves and what it moves is measured in docs/performance.md ("Fused multiply-adds"), and
:mod:`pilesim.verification.study_comparison` compares two studies run either way.
"""

#: options of every kernel that advances a state (forces, neighbour list, time loop)
KERNEL = {"cache": True, "boundscheck": False, "error_model": "numpy", "fastmath": {"contract"}}
