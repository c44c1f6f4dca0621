"""Compiled kernels: numba's ``njit`` and ``vectorize`` with the compiled machine code cached on disk.

The flow's per-cell and per-face loops (VOF fluxes, momentum transport sweeps, CG iterations, signed
distances to the solids' outlines, bilinear sampling) and the vehicle's per-wheel formulas (contact, tyre,
suspension, traction and slip) are written as plain loops, numpy expressions or scalar functions and
compiled by numba (Lam, Pitrou & Seibert 2015, "Numba: a LLVM-based Python JIT compiler"). Compiling them
takes seconds; with ``cache=True`` numba stores the result next to the module (``__pycache__/*.nbi``,
``*.nbc``, beside the sources of an editable install) and later runs load it in milliseconds. Where that
directory is not writable (an installed, read-only package) and ``NUMBA_CACHE_DIR`` is not set, the cache
goes to the user's cache directory (``$XDG_CACHE_HOME/egress/numba``, default ``~/.cache``) or, failing
that, to the temporary directory, so that a read-only installation still compiles only once per machine.
"""

from __future__ import annotations

import functools
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba
import numpy as np


def _cache_dir() -> str | None:
    """Where numba should cache, or None for its own choice (beside the sources)."""
    if os.environ.get("NUMBA_CACHE_DIR") or os.access(Path(__file__).parent, os.W_OK):
        return None
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    for candidate in (base / "egress" / "numba", Path(tempfile.gettempdir()) / f"egress-numba-{os.getuid()}"):
        try:
            candidate.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(candidate, os.W_OK):
            return str(candidate)
    return None


_dir = _cache_dir()
if _dir is not None:
    numba.config.CACHE_DIR = _dir

jit = functools.partial(numba.njit, cache=True)
"""``numba.njit`` with the on-disk cache; the project's kernels are decorated with it."""

ufunc = functools.partial(numba.vectorize, cache=True)
"""``numba.vectorize`` with the on-disk cache: a scalar kernel compiled to a numpy ufunc, callable from
numpy (arrays broadcast) and from the other kernels. Each is compiled, or loaded from the cache, when the
module defining it is imported, a :data:`jit` kernel only at its first call, and loading a ufunc costs
several times what loading a jit kernel does (``bench/vehicle_step.py`` prints the vehicle model's
start-up)."""


def elementwise(kernel: Any) -> Callable[..., Any]:
    """A scalar :data:`jit` kernel applied from Python to the elements of numpy arrays (broadcast against
    each other; floats give a 0-d array): :class:`numpy.vectorize` of the kernel, one compiled call per
    element. For a few values from Python (a test, a one-off evaluation); a step's inner loop calls the
    kernel from another kernel instead. Unlike a :data:`ufunc` it costs nothing at import: the kernel is
    loaded from the cache at its first call."""
    return np.vectorize(kernel, otypes=[float])
