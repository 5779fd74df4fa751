"""rotorfault: nonlinear rotordynamics with faults, from Python.

A thin layer over the Rust library (the same code as the ``rotorfault`` command). Every
analysis returns the object the CLI prints with ``--json`` -- same fields, same numbers -- with
lists of numbers as numpy ``float64`` arrays. SI units; speeds in r/min.

>>> import rotorfault as rf
>>> case = rf.load_case("cases/ma2013.toml", set={"pedestal[0].support.kb1": 2e4})
>>> case.critical_speeds()["critical_speeds_rpm"]        # doctest: +SKIP
array([1680.5..., 6450.8...])
>>> run = case.simulate(1680, revs=200, transient=100)    # doctest: +SKIP
>>> run["verdict"], run["displacement_m"].shape           # doctest: +SKIP

Errors: :class:`CaseError` (bad input, with the CLI's ``FILE:LINE:COL: key ...`` message) and
:class:`NumericalError` (singular matrix, NaN, divergence).
"""

from __future__ import annotations

import os
import tempfile
from typing import Any, Iterable, Mapping, Sequence, Union

# numpy at import, not inside the first call: every result holds numpy arrays, and the
# extension's first array would otherwise import numpy (and start its BLAS threads) within
# that call, about 0.15 s of CPU charged to the first `simulate` (docs/performance.md).
import numpy as _np  # noqa: F401

from ._rotorfault import (  # noqa: F401
    Case,
    CaseError,
    NumericalError,
    __version__,
    case_to_ross_toml,
    load_case,
    ross_to_case_toml,
)
from ._rotorfault import sweep as _sweep

__all__ = [
    "Case",
    "CaseError",
    "NumericalError",
    "load_case",
    "sweep",
    "from_ross",
    "to_ross",
    "to_frame",
]


def sweep(
    case: Case,
    params: Union[str, Sequence[str]],
    *,
    set: Union[Mapping[str, Any], Sequence[str], None] = None,
    threads: Union[int, None] = None,
    out: Union[str, os.PathLike, None] = None,
    resume: bool = False,
    frame: bool = False,
    **run: Any,
):
    """Sweep case parameters, every point a nonlinear run, in parallel (the GIL is released).

    ``params`` are the CLI's ``--param`` specs: ``"PATH=START:STOP:COUNT[:log]"`` or
    ``"PATH=[v1,v2,..]"``; comma-joined specs move together; a second spec makes a 2-D map.
    ``run`` keywords are those of :meth:`Case.simulate` (``speed_rpm``, ``revs``,
    ``transient``, ``samples_per_rev``, ``node``, ``method``, ``initial``, ``lyapunov``,
    ``floquet``, ...). Results are identical for any ``threads``.

    Returns one dict per point, in point order, with the fields of a point of
    ``rotorfault sweep --json`` (``params``, ``verdict``, ``period``, ``lyapunov``, ...), or
    ``params`` and ``error`` for a failed point. With ``frame=True`` a pandas DataFrame of the
    same (parameters as columns) is returned instead.
    """
    rows = _sweep(
        case,
        params,
        set=set,
        threads=threads,
        out=None if out is None else os.fspath(out),
        resume=resume,
        **run,
    )
    return to_frame(rows) if frame else rows


def to_frame(rows: Iterable[Mapping[str, Any]]):
    """A pandas DataFrame of sweep rows, one column per parameter path then per field."""
    import pandas as pd  # optional dependency

    flat = []
    for r in rows:
        d = dict(r["params"])
        d.update({k: v for k, v in r.items() if k != "params"})
        flat.append(d)
    return pd.DataFrame(flat)


def from_ross(rotor_or_path: Any, *, set: Union[Mapping[str, Any], Sequence[str], None] = None) -> Case:
    """A :class:`Case` from a ROSS rotor: a live ``ross.Rotor`` (saved to a scratch file with
    ``Rotor.save``) or the path of a file it saved. The mapping is that of
    ``rotorfault import-ross`` (ROSS x, y -> rotorfault y, z; z axial -> x)."""
    if isinstance(rotor_or_path, (str, os.PathLike)):
        path = os.fspath(rotor_or_path)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        name = path
    elif hasattr(rotor_or_path, "save"):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "rotor.toml")
            rotor_or_path.save(path)
            with open(path, encoding="utf-8") as f:
                text = f.read()
        name = "<ross.Rotor>"
    else:
        raise TypeError("from_ross: expected a ross.Rotor or the path of a ROSS .toml file")
    return Case.from_toml(ross_to_case_toml(text, name), name=name, set=set)


def to_ross(case: Case, path: Union[str, os.PathLike, None] = None):
    """The ROSS ``Rotor.save()`` text of ``case`` (written to ``path`` when given) and the
    list of warnings naming what ROSS cannot hold (pedestals and their laws, unbalances,
    gravity). ``ross.Rotor.load(path)`` reads the file."""
    text, warnings = case_to_ross_toml(case)
    if path is not None:
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    return text, warnings
