"""A simulation's result: the summary, the checks and, when asked for, the trace."""

from __future__ import annotations

from typing import Any, Dict, Iterator, List, Mapping, NamedTuple, Optional, Tuple

import numpy as np

from ._display import result_html


class Check(NamedTuple):
    """One pass/fail check against a design criterion: the run's ``value`` against ``limit``
    (both in ``unit``)."""

    key: str
    label: str
    value: float
    limit: float
    unit: str
    passed: bool


class Trace(Mapping[str, np.ndarray]):
    """A run's time series: column key → 1-D NumPy array, one value per trace point.

    Keys follow the summary's style: ``time_s``, ``height_m``, ``velocity_mps``,
    ``acceleration_g`` (up positive: the deceleration of the fall), ``force_n``, then per bag
    ``bags[i].gauge_pressure_pa``, ``.volume_m3``, ``.gas_mass_kg``, ``.temperature_k``,
    ``.mass_flow_kgps`` and per vent ``bags[i].vents[j].area_m2``, ``.mass_flow_kgps``,
    ``.regime`` (0 closed, 1 no flow, 2 subsonic, 3 choked) and ``.lid_angle_deg`` (hinged
    lids); rigid-body runs add ``pitch_deg``, ``roll_deg``, ``yaw_deg``, ``pitch_rate_dps``,
    ``roll_rate_dps``, ``x_m``, ``y_m``, ``z_m``, ``ground_speed_mps``,
    ``seats[k].acceleration_g``, ``points[k].clearance_m``, ``bags[i].stroke_m`` and, with a
    canopy, ``canopy.force_n`` (``_x_n``, ``_y_n``). ``units`` and ``labels`` give each
    column's unit and a label with the bag, vent, seat or point names.
    """

    def __init__(self, columns: List[Any]) -> None:
        self._columns: Dict[str, np.ndarray] = {}
        self.units: Dict[str, str] = {}
        self.labels: Dict[str, str] = {}
        for key, unit, label, values in columns:
            values.flags.writeable = False
            self._columns[key] = values
            self.units[key] = unit
            self.labels[key] = label

    def __getitem__(self, key: str) -> np.ndarray:
        try:
            return self._columns[key]
        except KeyError:
            raise KeyError(f"no trace column {key!r}; known: {', '.join(self._columns)}") from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._columns)

    def __len__(self) -> int:
        return len(self._columns)

    def __repr__(self) -> str:
        n = len(self._columns["time_s"]) if "time_s" in self._columns else 0
        return f"<Trace: {len(self)} columns x {n} points>"

    def to_pandas(self):
        """The trace as a ``pandas.DataFrame``, one column per key (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(dict(self._columns))


class Result:
    """The result of ``airbag.simulate``.

    Attributes:
        name: the design's name.
        summary: every number of the run by key (floats; flags such as ``passes`` are 1.0/0.0,
            a value that JSON would print as ``null`` is NaN): the outputs of the output table
            (``airbag.outputs()``) the run has, then the crew report's limits and verdicts and
            the flags. Each equals the number ``airbag simulate --json`` prints under that key
            to the bit (``end_speed_mps``, which the JSON leaves out, is
            ``abs(end_velocity_mps)``).
        units: each summary key's unit as the output table writes it (``"–"`` for ratios,
            counts and flags, ``"°"`` for angles; a criterion's value and limit in the
            criterion's unit), read-only.
        labels: each summary key's label for people, with the bag, vent or seat it belongs
            to (``"Peak pressure (main)"``), read-only.
        passed: every check passed.
        checks: the ``Check`` of each criterion.
        warnings: the model's warnings (e.g. a discharge fit used outside its range).
        end_reason: why the stroke ended (``stopped``, ``bottomed_out``, ``time_limit``,
            ``tipped_over``).
        trace: the time series (``Trace``), or ``None`` unless simulated with ``trace=True``.
    """

    __slots__ = ("name", "summary", "units", "labels", "passed", "checks", "warnings", "end_reason", "trace")

    def __init__(self, raw: Tuple[Any, ...]) -> None:
        name, summary, units, labels, passed, checks, warnings, end_reason, trace = raw
        self.name: str = name
        self.summary: Dict[str, float] = summary
        self.units: Mapping[str, str] = units
        self.labels: Mapping[str, str] = labels
        self.passed: bool = passed
        self.checks: List[Check] = list(map(Check._make, checks))
        self.warnings: List[str] = warnings
        self.end_reason: str = end_reason
        self.trace: Optional[Trace] = None if trace is None else Trace(trace)

    def __getitem__(self, key: str) -> float:
        """``result["peak_g"]`` is ``result.summary["peak_g"]``."""
        return self.summary[key]

    def __repr__(self) -> str:
        s = self.summary
        verdict = "PASS" if self.passed else "FAIL"
        return (
            f"<Result {self.name!r}: {verdict}, peak {s['peak_g']:.3f} g, "
            f"peak pressure {s['peak_pressure_pa']:.0f} Pa, stroke {s['stroke_m']:.3f} m>"
        )

    def to_pandas(self):
        """The trace as a ``pandas.DataFrame`` (simulate with ``trace=True``; needs pandas)."""
        if self.trace is None:
            raise ValueError("this result has no trace: simulate with trace=True")
        return self.trace.to_pandas()

    def _repr_html_(self) -> str:
        return result_html(self)
