"""Warp's start-up for the CPU-only runs this project makes.

Three things, each once per process:
- Warp prints its banner and module loads to stdout, which would corrupt `--json` output: quiet.
- Warp's native library probes for a CUDA driver in `wp.init()` and, on a machine without one
  (every machine this project targets), prints "Warp CUDA warning: Could not find or load the
  NVIDIA CUDA driver..." with C's fprintf. No Warp setting turns that probe off, and Python's
  `warnings` filters never see it, so `init_warp` captures file descriptor 2 around `wp.init()` and
  passes on everything else it printed.
- The first simulation compiles the kernels for 20 s to about a minute; `announce_compile_if_cold` says so
  on stderr when the kernel cache does not hold them yet.
"""

import contextlib
import os
import pathlib
import sys
import tempfile

import warp as wp

CUDA_DRIVER_MISSING = "Could not find or load the NVIDIA CUDA driver"
COMPILE_NOTICE = "sandbox: compiling the simulator's kernels, once, 20 s to about a minute"
CPU_BLOCK_DIM = 1  # the block size of every CPU launch (wp.launch's default on the CPU)


@contextlib.contextmanager
def native_stderr_without(fragment: str):
    """Capture what native code writes to file descriptor 2 and re-emit every line that does not
    contain `fragment`. Without a usable descriptor 2 it does nothing."""
    sys.stderr.flush()
    try:
        saved = os.dup(2)
    except OSError:
        yield
        return
    with tempfile.TemporaryFile() as captured:
        os.dup2(captured.fileno(), 2)
        try:
            yield
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            captured.seek(0)
            lines = captured.read().decode(errors="replace").splitlines(keepends=True)
            kept = "".join(line for line in lines if fragment not in line)
            if kept:
                os.write(2, kept.encode())


_started = False


def init_warp() -> None:
    """Quiet Warp and start its runtime without the missing-CUDA-driver line; real warnings pass.
    Once per process: later calls return at once."""
    global _started
    if _started:
        return
    _started = True
    wp.config.quiet = True
    wp.config.log_level = wp.LOG_WARNING
    with native_stderr_without(CUDA_DRIVER_MISSING):
        wp.init()


def kernel_cache_is_cold(module, cache_dir: str | os.PathLike | None = None) -> bool:
    """True when Warp's kernel cache holds no CPU binary of `module` as it is now.

    Warp keeps a module's binaries in `<cache>/<identifier>/`, where the identifier carries a hash
    of the module's code and options, so a changed kernel is cold again. The hash also depends on
    the block size, which a CPU launch sets to 1 (not the module's CUDA default of 256)."""
    identifier = module.get_module_identifier(block_dim=CPU_BLOCK_DIM)
    directory = pathlib.Path(cache_dir or wp.config.kernel_cache_dir) / identifier
    return not any(directory.glob("*.o"))


def announce_compile_if_cold(module, stream=None) -> bool:
    """Print `COMPILE_NOTICE` on stderr when `module` must be compiled; return whether it was."""
    if not kernel_cache_is_cold(module):
        return False
    print(f"{COMPILE_NOTICE} (kernel cache: {wp.config.kernel_cache_dir})", file=stream or sys.stderr, flush=True)
    return True
