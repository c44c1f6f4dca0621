"""Validation suite of the flow solver: cases chosen by name, each against a named reference.

``run(case, resolution, out)`` runs one case and writes its CSV data, a PNG plot, ``case.json``
(its geometry) and ``result.json`` (error figures, the reference, the resolution and settings) into ``out``;
``convergence(case, resolution, out)`` runs ``resolution`` and ``2 * resolution`` and reports
the observed order of the case's error figure, ``p = log2(e_N / e_2N)``.

Cases (``resolution`` meaning in brackets):

* ``hydrostatic`` -- still tank stays still, pressure hydrostatic [cells per metre of tank];
* ``dam_break`` -- square column collapse against Koshizuka & Oka (1996) [cells per column width];
* ``floating_box`` -- box of density 500 settles to the Archimedes draft [cells per box width];
* ``bollard_pull`` -- disc thrust from the momentum balance vs K_T(0) rho n^2 D^4 [cells per diameter].

Each case declares its geometry, its reference and its error figures (:class:`~.common.Case`) and
writes its outputs through :func:`~.common.report`. Command line (:mod:`.command`):
``egress validate CASE [--resolution N] [--single] --out DIR``, or the same arguments to
``python -m egress_flow.validation``.
"""

from __future__ import annotations

import importlib
import math
from pathlib import Path

from .common import write_json

CASES = ("hydrostatic", "dam_break", "floating_box", "bollard_pull")
"""The cases, each the module of its name (imported when it runs: the command line needs only the names)."""

DEFAULT_RESOLUTION = {"hydrostatic": 20, "dam_break": 16, "floating_box": 10, "bollard_pull": 8}
"""Resolution of each case when none is given (the coarser of the two runs of docs/flow.md)."""

ROUND_OFF = 1e-9
"""Errors below this are at round-off: no order of convergence is reported for them."""


def _check(case: str, resolution: int) -> None:
    if case not in CASES:
        raise ValueError(f"validation case {case!r} is not allowed: expected one of {', '.join(CASES)}")
    if isinstance(resolution, bool) or not isinstance(resolution, int) or resolution < 2:
        raise ValueError(f"resolution {resolution!r} is not allowed: expected an integer >= 2")


def run(case: str, resolution: int, out: Path) -> dict:
    """Run one validation case at ``resolution`` and write its outputs into ``out``; returns result.json's content."""
    _check(case, resolution)
    return importlib.import_module(f"{__name__}.{case}").run_case(resolution, Path(out))


def observed_order(e_coarse: float, e_fine: float, ratio: float = 2.0) -> float | None:
    """Observed order of convergence log(e_coarse / e_fine) / log(ratio); None at round-off or if the error grew."""
    if e_coarse < ROUND_OFF or e_fine < ROUND_OFF or not (e_coarse > 0 and e_fine > 0):
        return None
    return math.log(e_coarse / e_fine) / math.log(ratio)


def convergence(case: str, resolution: int, out: Path) -> dict:
    """Run ``case`` at ``resolution`` and ``2 * resolution`` (sub-directories) and report the observed order."""
    _check(case, resolution)
    out = Path(out)
    coarse = run(case, resolution, out / f"n{resolution}")
    fine = run(case, 2 * resolution, out / f"n{2 * resolution}")
    summary = {
        "case": case,
        "resolutions": [resolution, 2 * resolution],
        "errors": [coarse["error"], fine["error"]],
        "observed_order": observed_order(coarse["error"], fine["error"]),
        "reference": coarse["reference"],
        "passed": [coarse["passed"], fine["passed"]],
    }
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "convergence.json", summary)
    return summary


__all__ = ["CASES", "DEFAULT_RESOLUTION", "run", "convergence", "observed_order"]
