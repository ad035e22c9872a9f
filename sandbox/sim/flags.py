"""The compile flags of the simulator's kernels: one setting for every module that defines one.

Below the kernels and the state container alike, so that the state (`sandbox.sim.state`) takes
the rollout's flags without importing the rollout kernel's module.
"""

import os

import warp as wp

# Warp's default CPU flags raise LLVM's inlining threshold to 9000. On the rollout kernel that
# inlines the step into one very large function, and the forward pass takes 1.5 times as long as
# with a threshold of 500, at which the backward pass is also a little faster (measured with
# `sandbox bench --grad`; docs/reference/performance.md). The flags change no result: both give bitwise the
# same trajectories. SANDBOX_CPU_FLAGS replaces them, e.g. to try other values on another CPU.
CPU_COMPILER_FLAGS = os.environ.get("SANDBOX_CPU_FLAGS", "-march=native -mllvm=-inline-threshold=500")


def use_compiler_flags(module_name: str) -> None:
    """Compile the kernels of `module_name` (a module's `__name__`) with CPU_COMPILER_FLAGS; Warp's
    options belong to one Python module each."""
    wp.set_module_options({"cpu_compiler_flags": CPU_COMPILER_FLAGS}, module=module_name)
