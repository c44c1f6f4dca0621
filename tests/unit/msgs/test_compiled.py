"""Where the compiled kernels' cache goes, and a scalar kernel over arrays from Python."""

import os
from pathlib import Path

import numba
import numpy as np

from egress_msgs_py import compiled


def test_cache_beside_the_sources_when_writable(monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(os, "access", lambda path, mode: True)
    assert compiled._cache_dir() is None  # numba's own choice: __pycache__ beside the module


def test_a_set_numba_cache_dir_is_numba_s(monkeypatch, tmp_path):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(os, "access", lambda path, mode: False)
    assert compiled._cache_dir() is None  # numba reads the variable itself


def test_read_only_package_caches_in_the_user_cache(monkeypatch, tmp_path):
    package = Path(compiled.__file__).parent
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda path, mode: Path(path) != package and real_access(path, mode))
    assert compiled._cache_dir() == str(tmp_path / "egress" / "numba")
    assert (tmp_path / "egress" / "numba").is_dir()


@numba.njit
def _clipped_ratio(a: float, b: float) -> float:
    return min(a / b, 1.0)


def test_elementwise_applies_a_scalar_kernel_over_broadcast_arrays():
    ratio = compiled.elementwise(_clipped_ratio)
    a = np.array([[0.5, 3.0, -2.0]])
    b = np.array([[1.0], [4.0]])
    out = ratio(a, b)
    assert out.shape == (2, 3) and out.dtype == np.float64
    np.testing.assert_array_equal(out, [[0.5, 1.0, -2.0], [0.125, 0.75, -0.5]])
    assert ratio(3.0, 4.0) == 0.75 and np.ndim(ratio(3.0, 4.0)) == 0
