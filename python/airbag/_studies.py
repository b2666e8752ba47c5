"""Studies over many runs — sweeps, dispersions, landing envelopes — and the weight budget,
as plain Python and NumPy data (DataFrames on request)."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _native
from ._native import Design

SpecLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _spec(spec: SpecLike):
    """``(text, format, source)`` of a spec given as a file path or as a dict of its fields."""
    if isinstance(spec, Mapping):
        return json.dumps(spec), "json", None
    if isinstance(spec, (str, os.PathLike)):
        path = os.fspath(spec)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        return text, ("json" if path.lower().endswith(".json") else "ron"), path
    raise TypeError(f"expected a spec file's path or a dict, got {type(spec).__name__}")


class Report(dict):
    """A report as a plain dict (the layout of the matching ``airbag … --json``), with
    ``to_pandas()`` for its table."""

    _table: str = ""

    def to_pandas(self):
        """The report's table as a ``pandas.DataFrame`` (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self[self._table])


class _EnvelopeReport(Report):
    _table = "directions"


class _BudgetReport(Report):
    _table = "items"


class Sweep:
    """Every grid point of a sweep, in grid order (the last parameter varying fastest).

    Attributes:
        paths: the varied parameter paths.
        values: ``(points, len(paths))`` array of each point's parameter values.
        outputs: key → array per point (``work_j``, ``work_ratio``, ``peak_g``,
            ``peak_pressure_pa``, ``end_height_m``, ``end_velocity_mps``,
            ``time_above_threshold_s``, ``objective``); NaN where the point did not run.
        units: each output's unit, as the output table writes it (the objective's is the
            unit of the output it ranks by).
        status: per point ``"ran"``, ``"invalid"`` (the design failed validation) or
            ``"failed"`` (the run failed); ``errors`` maps a point's index to the reason.
        valid, passes, oscillating: boolean arrays (valid: passed every criterion and, with
            the oscillation filter on, did not oscillate).
        best: indices of the best valid points, best first (``keep_best`` of the spec).
        total, evaluated, valid_count, invalid_designs, failed_runs, oscillating_count: counts.
        objective: what ranks the valid points.
    """

    def __init__(self, raw: Dict[str, Any]) -> None:
        self.paths: List[str] = raw["paths"]
        self.values: np.ndarray = raw["values"]
        self.outputs: Dict[str, np.ndarray] = raw["outputs"]
        self.units: Dict[str, str] = raw["units"]
        self.status: np.ndarray = np.array(raw["status"], dtype=object)
        self.valid: np.ndarray = raw["valid"]
        self.passes: np.ndarray = raw["passes"]
        self.oscillating: np.ndarray = raw["oscillating"]
        self.errors: Dict[int, str] = raw["errors"]
        self.best: List[int] = raw["best"]
        self.objective: str = raw["objective"]
        self.total: int = raw["total"]
        self.evaluated: int = raw["evaluated"]
        self.valid_count: int = raw["valid_count"]
        self.invalid_designs: int = raw["invalid_designs"]
        self.failed_runs: int = raw["failed_runs"]
        self.oscillating_count: int = raw["oscillating_count"]

    def __len__(self) -> int:
        return self.evaluated

    def __repr__(self) -> str:
        return (
            f"<Sweep: {self.evaluated}/{self.total} points, {self.valid_count} valid, "
            f"{self.invalid_designs} invalid, {self.failed_runs} failed>"
        )

    def to_pandas(self, best: bool = False):
        """Every point (or, with ``best=True``, the best valid ones in order) as a
        ``pandas.DataFrame``: the parameters, the outputs, status and flags (needs pandas)."""
        import pandas as pd

        data: Dict[str, Any] = {p: self.values[:, j] for j, p in enumerate(self.paths)}
        data.update(self.outputs)
        data.update(
            status=self.status, valid=self.valid, passes=self.passes, oscillating=self.oscillating
        )
        frame = pd.DataFrame(data)
        return frame.loc[self.best] if best else frame


class Dispersion:
    """Every sample of a dispersion study, and its statistics.

    Attributes:
        report: the statistics as a dict, the layout of ``airbag dispersion --json``
            (``criteria`` with failure probabilities and their intervals, ``percentiles``,
            ``convergence``, ``sensitivity`` (Spearman's rho), ``worst`` samples, ``errors``).
        paths: the dispersed parameter paths.
        inputs: ``(samples, len(paths))`` array of each sample's drawn values.
        outputs: key → array per sample (``peak_g``, ``peak_pressure_pa``, ``end_speed_mps``,
            ``dri``, ``time_above_threshold_s``, ``work_j``, ``end_height_m``; ``units`` gives
            their units); NaN where the sample did not run.
        status: per sample ``"ran"``, ``"invalid"`` or ``"failed"``.
        failed: criterion key → boolean array, True where the sample failed it (a sample that
            did not run fails every criterion).
    """

    def __init__(self, raw: Dict[str, Any]) -> None:
        self.report: Dict[str, Any] = json.loads(raw["report"])
        self.paths: List[str] = raw["paths"]
        self.inputs: np.ndarray = raw["inputs"]
        self.outputs: Dict[str, np.ndarray] = raw["outputs"]
        self.units: Dict[str, str] = raw["units"]
        self.status: np.ndarray = np.array(raw["status"], dtype=object)
        self.failed: Dict[str, np.ndarray] = raw["failed"]

    def __len__(self) -> int:
        return len(self.status)

    @property
    def probability(self) -> Dict[str, float]:
        """Failure probability per criterion key, and ``all`` (any of them)."""
        return {c["key"]: c["probability"] for c in self.report["criteria"]}

    def __repr__(self) -> str:
        p = self.probability.get("all", float("nan"))
        return f"<Dispersion: {len(self)} samples, P(fail any criterion) = {p:.4g}>"

    def to_pandas(self):
        """One row per sample: inputs, outputs, status and the failed criteria (needs pandas)."""
        import pandas as pd

        data: Dict[str, Any] = {p: self.inputs[:, j] for j, p in enumerate(self.paths)}
        data.update(self.outputs)
        data["status"] = self.status
        data.update({f"failed {k}": v for k, v in self.failed.items()})
        return pd.DataFrame(data)


def sweep(spec: SpecLike, design: Optional[Design] = None, *, threads: Optional[int] = None) -> Sweep:
    """Run a design-space sweep (grid search), as ``airbag sweep`` does.

    ``spec`` is a sweep file (RON or JSON, e.g. ``presets/tl-stream-sweep.ron``; its base design
    is read relative to it) or a dict of the same fields, e.g.
    ``{"parameters": [{"path": "payload.mass_kg", "values": {"List": [500, 600]}}]}``.
    ``design`` replaces the spec's base design. Every point runs in parallel inside Rust;
    returns a ``Sweep`` with every point's values and outputs. Raises ``StudyError`` for a
    spec that cannot run and ``DesignError`` for an invalid base design.
    """
    text, fmt, source = _spec(spec)
    return Sweep(_native.sweep(text, fmt, source, design, threads))


def dispersion(
    spec: SpecLike,
    design: Optional[Design] = None,
    *,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
) -> Dispersion:
    """Run a landing dispersion (Monte Carlo or Latin hypercube), as ``airbag dispersion``.

    ``spec`` is a dispersion file (e.g. ``presets/tl-stream-dispersion.ron``) or a dict of its
    fields; ``samples`` and ``seed`` replace the spec's. Sample ``i`` is drawn from its own
    keyed stream, so the same spec and seed give the same samples, bit for bit, on any number
    of threads. Returns a ``Dispersion``.
    """
    text, fmt, source = _spec(spec)
    return Dispersion(_native.dispersion(text, fmt, source, design, samples, seed, threads))


def landing_envelope(
    design: Design,
    *,
    directions_deg: Optional[Sequence[float]] = None,
    max_speed_mps: float = 12.0,
    tolerance_mps: float = 0.05,
    scan_step_mps: float = 1.0,
    threads: Optional[int] = None,
) -> Report:
    """The landing envelope of a rigid-body design, as ``airbag landing-envelope``: for each
    drift direction (degrees, 0 nose-first, 90 to the left; default 0, 15, …, 345) the largest
    drift speed (m/s) that passes every criterion and the criterion that limits it.

    Returns a dict with ``directions`` (one dict per direction: ``direction_deg``,
    ``max_speed_mps`` (``None``: fails without drift), ``failing_speed_mps``, ``limiting``,
    ``runs``), ``runs``, ``max_speed_mps``, ``tolerance_mps``; ``.to_pandas()`` gives the
    directions. Raises ``DesignError`` for a design without a landing section.
    """
    spec: Dict[str, Any] = {
        "max_speed_mps": max_speed_mps,
        "tolerance_mps": tolerance_mps,
        "scan_step_mps": scan_step_mps,
    }
    if directions_deg is not None:
        spec["directions_deg"] = [float(d) for d in directions_deg]
    return _EnvelopeReport(json.loads(_native.landing_envelope(design, json.dumps(spec), threads)))


def budget(design: Design) -> Report:
    """The weight budget of a design (fabric, EDF inflation, power, covers, total mass and the
    rescue system's share of the MTOW), as ``airbag budget --json``: a dict whose ``items``
    are the worksheet's rows (``.to_pandas()`` gives them as a table). Raises ``DesignError``
    for an invalid design."""
    return _BudgetReport(json.loads(_native.budget(design)))
