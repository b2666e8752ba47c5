"""Simulate vented impact-attenuation airbags under small aircraft, from Python.

The airbag workbench's core (Rust) for notebooks, SALib, OpenMDAO and SciPy, without files in
between::

    import airbag

    design = airbag.preset("tl-stream")
    result = airbag.simulate(design, trace=True)
    result.summary["peak_g"], result.passed
    airbag.evaluate(design, ["impact.speed_mps"], [[10.0], [12.0]], ["peak_g"])

SI units throughout; every key and parameter path carries its unit as a suffix (``_m``,
``_pa``, ``_mps``, ``_g`` for a deceleration in g). The model, its sources and the parameter
paths are described in the repository's ``docs/``.
"""

from __future__ import annotations

import os
from typing import Dict, List, Optional, Sequence, Union

import numpy as np

from . import _native
from ._errors import (
    AirbagError,
    DesignError,
    InternalError,
    OutputError,
    Problem,
    SimulationError,
    StudyError,
)
from ._native import Design
from ._result import Check, Result, Trace
from ._studies import (
    Dispersion,
    Report,
    Sweep,
    budget,
    dispersion,
    landing_envelope,
    sweep,
)

__version__: str = _native.__version__

__all__ = [
    "AirbagError",
    "Check",
    "Design",
    "DesignError",
    "Dispersion",
    "InternalError",
    "OutputError",
    "Problem",
    "Report",
    "Result",
    "SimulationError",
    "StudyError",
    "Sweep",
    "Trace",
    "budget",
    "dispersion",
    "evaluate",
    "landing_envelope",
    "load",
    "outputs",
    "parameters",
    "preset",
    "presets",
    "simulate",
]

DesignLike = Union[Design, str, "os.PathLike[str]"]


def load(path: Union[str, "os.PathLike[str]"]) -> Design:
    """Load a design file: ``.json`` as JSON, anything else as RON (the workbench's format).

    Raises ``FileNotFoundError``/``OSError`` when the file cannot be read and ``DesignError``
    (with ``line`` and ``column``) when it does not parse. The design is not validated here.
    """
    return _native.load(os.fspath(path))


def presets() -> Dict[str, Design]:
    """The built-in presets by file name (``"tl-stream.ron"`` first: the default design)."""
    return {name: Design.from_ron(text, name) for name, text in _native.preset_texts()}


def preset(name: str) -> Design:
    """One built-in preset by file name, with or without ``.ron``: ``preset("tl-stream")``."""
    file = name if name.endswith(".ron") else name + ".ron"
    for n, text in _native.preset_texts():
        if n == file:
            return Design.from_ron(text, n)
    known = ", ".join(n for n, _ in _native.preset_texts())
    raise KeyError(f"no built-in preset named {name!r}; known: {known}")


def parameters() -> List[Dict[str, object]]:
    """The parameter table: one dict per numeric field a path can name, with ``path`` (generic:
    ``bags[B].vents[V].area_m2``; ``B``/``V`` an index, a name or ``*``), ``label``, ``unit``,
    the editor's ``min``/``max``, ``when`` (the variant it applies to) and ``description``."""
    return _native.parameters()


def outputs() -> List[Dict[str, object]]:
    """The output table: one dict per number a run reports, the keys ``Result.summary`` holds
    and ``evaluate`` reads, with ``key`` (generic: ``bags[B].vents[V].burst_time_s``, ``B``/``V``
    a bag's or vent's index or name, ``S`` a seat, ``K`` a criterion's key), ``label``,
    ``symbol``, ``unit`` (SI; ``"–"`` for a pure number), ``resolution`` (the finest value worth
    showing: smaller magnitudes are rounding noise of a zero), ``scope`` (``"run"``, ``"bag"``,
    ``"vent"``, ``"seat"``, ``"check"``), ``needs`` (``"landing"``: rigid-body designs only,
    ``"trace"``: computed from the trace, or ``None``), ``json`` (a top-level key of
    ``airbag simulate --json``), ``description`` and ``source``. The same table as
    ``airbag outputs`` and the repository's ``docs/outputs.md``, then the crew report's limits
    and verdicts and the run's flags (``passes``, ``oscillating``, ``tipped_over``)."""
    return _native.outputs()


def _as_design(design: DesignLike) -> Design:
    if isinstance(design, Design):
        return design
    if isinstance(design, (str, os.PathLike)):
        return load(design)
    raise TypeError(f"expected an airbag.Design or a design file's path, got {type(design).__name__}")


def simulate(design: DesignLike, trace: bool = False) -> Result:
    """Simulate one design (validated first), as ``airbag simulate --json`` does.

    Returns a ``Result``: ``.summary`` (dict of floats by key: ``peak_g`` in g,
    ``peak_pressure_pa`` in Pa, ``work_j`` in J, ``dri``, ``passes`` as 1.0/0.0, …; ``.units``
    gives each key's unit), ``.passed``, ``.checks``, ``.warnings``, ``.end_reason`` and, with
    ``trace=True``, ``.trace`` (column key → 1-D NumPy array) and ``.to_pandas()``.

    Raises ``DesignError`` (every problem with its path) for an invalid design and
    ``SimulationError`` when the run fails.
    """
    return Result(_native.simulate(_as_design(design), trace))


def evaluate(
    design: DesignLike,
    paths: Sequence[str],
    X: "np.typing.ArrayLike",
    outputs: Sequence[str],
    *,
    errors: bool = False,
    threads: Optional[int] = None,
):
    """Run a batch of designs and return their outputs as a ``(len(X), len(outputs))`` array.

    Row ``i`` is ``design`` with ``paths[j]`` set to ``X[i, j]`` (every field a path selects
    gets the value, as ``Design.set``), simulated and read at the summary keys ``outputs``
    (``"peak_g"``, ``"work_j"``, ``"dri"``, ``"bags[0].peak_pressure_pa"``, ``"passes"``, …).
    The rows run in parallel inside Rust (``threads`` workers, default all cores) with the GIL
    released; the result does not depend on the thread count.

    A row whose design is invalid or whose run fails is NaN; with ``errors=True`` the call
    returns ``(Y, reasons)``, ``reasons[i]`` the message for row ``i`` (``None`` when it ran).
    A path that is unknown or selects nothing in ``design`` raises ``DesignError``; an output
    key that no run reports raises ``OutputError`` listing the keys there are.

    ``X`` is anything NumPy reads as a 2-D float array (a 1-D array is one row, or one column
    when there is one path): SALib's samples, an OpenMDAO input vector, a SciPy point.
    """
    d = _as_design(design)
    paths = [str(p) for p in paths]
    outputs = [outputs] if isinstance(outputs, str) else [str(o) for o in outputs]
    x = np.asarray(X, dtype=np.float64)
    if x.ndim == 1:
        x = x[:, None] if len(paths) == 1 and x.shape[0] != 1 else x[None, :]
    if x.ndim != 2:
        raise ValueError(f"X must be 2-D (rows x paths), got shape {x.shape}")
    y, reasons = _native.evaluate(d, paths, np.ascontiguousarray(x), outputs, threads)
    return (y, reasons) if errors else y
