"""The compiled batch: the kernel of ddmr/generated.py (ddmr.codegen's role "kernel", generated
with the rest of the loop's functions under the same SOURCE_HASH) compiled by Numba.

The kernel is plain Python in the committed module; here it is compiled in nopython mode with the
"math" backend's functions it calls, themselves compiled, as its globals (CALLEES: kernel_stage
is the stage with cos and sin of phi and phi_r given: the kernel integrates the reference pose
once per thread and reference start, into a table, and advances blocks of runs that share it,
their sines and cosines first, then the stage's arithmetic, which LLVM vectorises over the
block).  error_model="numpy": a division by zero gives inf, as on the NumPy path, instead of a
test before every division, which keeps the loops over a block from being vectorised.  Numba's own cache
(cache=True) keeps the machine code beside the module (ddmr/__pycache__, or Numba's user-wide
cache directory, NUMBA_CACHE_DIR, where that is not writable), keyed by the module's content:
a regenerated module is compiled again.  Nothing else is cached, nothing is executed from a file.

compiled(config) gives the kernel, or None and why not: Numba is not installed, or ddmr's sources
are not the ones ddmr/generated.py was generated from (then the batch runs its NumPy path, as
it does for what the kernel does not do: a torque disturbance).

The kernel is serial and releases the GIL (nogil); run() gives each core a contiguous share of
the runs in a thread.  Numba's parallel=True (prange) did the same but took 7-9 s of CPU to
compile a configuration, against 2.5-4 s.
"""
from __future__ import annotations

import concurrent.futures
import functools
import importlib
import math
import os
import types
import warnings

import numpy

from . import codegen

__all__ = ["compiled", "threads", "run"]

#: The "math" backend's roles the kernel calls.
CALLEES = ("kernel_stage", "nu_dot", "reference_rates")
#: How the kernel and its callees are compiled: Numba's NumPy error model (see above).
_OPTIONS = {"error_model": "numpy"}


@functools.lru_cache(maxsize=None)
def compiled(config):
    """(the compiled kernel of one LoopConfig, None) or (None, why it is unavailable).

    Compiled on first call (a few seconds; from Numba's cache when it holds this module's
    kernel); once per process and configuration.
    """
    if not codegen.current():
        return None, ("ddmr's sources differ from those ddmr/generated.py was generated from "
                      "(run make generate)")
    try:
        numba = importlib.import_module("numba")
    except ImportError:
        return None, "Numba is not installed (pip install numba)"
    generated = importlib.import_module(f"{__package__}.generated")
    # __name__: Numba's cache rebuilds a loaded function's environment from its module
    namespace = {"__name__": generated.__name__, "math": math, "numpy": numpy}
    for role in CALLEES:
        name = codegen.function_name(role, config, "math")
        namespace[name] = _jit(numba, getattr(generated, name), **_OPTIONS)
    plain = getattr(generated, codegen.function_name("kernel", config, codegen.KERNEL_BACKEND))
    # the same code with the compiled callees as its globals (Numba reads them when it compiles)
    kernel = types.FunctionType(plain.__code__, namespace, plain.__name__)
    return _jit(numba, kernel, nogil=True, **_OPTIONS), None


def threads(n):
    """How many threads run a batch of n runs: one per core this process may use, at most n."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return max(1, min(n, cores))


def run(kernel, n, *arguments):
    """kernel(lo, hi, *arguments) over runs 0..n-1, the runs split into one contiguous share per
    thread (threads(n)); the kernel releases the GIL, so the shares run on every core at once.
    Each run writes only its own entries of the outputs, so the split does not change a bit."""
    count = threads(n)
    bounds = [n * j // count for j in range(count + 1)]
    if count == 1:
        kernel(0, n, *arguments)
        return
    with concurrent.futures.ThreadPoolExecutor(count) as pool:
        for done in [pool.submit(kernel, lo, hi, *arguments) for lo, hi in zip(bounds, bounds[1:])]:
            done.result()


def _jit(numba, function, **options):
    """numba.njit(function) with Numba's cache, or without it where Numba has no writable cache
    directory (a read-only install without NUMBA_CACHE_DIR): compiled in every process then."""
    try:
        return numba.njit(cache=True, **options)(function)
    except RuntimeError as error:   # "cannot cache function ...: no locator available"
        warnings.warn(f"the compiled batch is not cached: {error}", RuntimeWarning, stacklevel=3)
        return numba.njit(**options)(function)
