"""Notebook display: a result as an HTML table with pass/fail and inline SVG curves."""

from __future__ import annotations

import html
import math
from typing import Any, List, Mapping, Optional, Protocol, Sequence, Tuple

import numpy as np


class Shown(Protocol):
    """What the display reads of a run's result (``Result`` is one)."""

    @property
    def name(self) -> str: ...

    @property
    def summary(self) -> Mapping[str, float]: ...

    @property
    def units(self) -> Mapping[str, str]: ...

    @property
    def passed(self) -> bool: ...

    @property
    def checks(self) -> Sequence[Any]: ...

    @property
    def warnings(self) -> Sequence[str]: ...

    @property
    def end_reason(self) -> str: ...

    @property
    def trace(self) -> Optional[Any]: ...

# The summary rows shown first; every other key is in the collapsed table below them.
HEADLINE = (
    "peak_g",
    "peak_pressure_pa",
    "work_j",
    "work_ratio",
    "stroke_m",
    "end_velocity_mps",
    "end_height_m",
    "time_above_threshold_s",
    "dri",
    "seat_peak_g",
    "max_pitch_deg",
    "max_roll_deg",
)

COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")


def _number(v: float) -> str:
    if isinstance(v, float) and not math.isfinite(v):
        return "–"
    if v == 0 or 1e-3 <= abs(v) < 1e6:
        return f"{v:.4g}"
    return f"{v:.3e}"


def _rows(result: Shown, keys: Sequence[str]) -> str:
    out = []
    for k in keys:
        v = result.summary[k]
        out.append(
            f"<tr><td><code>{html.escape(k)}</code></td>"
            f"<td style='text-align:right'>{_number(v)}</td>"
            f"<td>{html.escape(result.units.get(k, ''))}</td></tr>"
        )
    return "".join(out)


def _ticks(lo: float, hi: float) -> Tuple[float, float]:
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return (lo - 1.0, hi + 1.0) if math.isfinite(lo) else (0.0, 1.0)
    pad = 0.05 * (hi - lo)
    return lo - pad, hi + pad


def svg_plot(
    title: str,
    t: np.ndarray,
    series: List[Tuple[str, np.ndarray]],
    unit: str,
    width: int = 340,
    height: int = 200,
) -> str:
    """A small line chart as inline SVG: ``series`` of ``(label, values)`` against ``t`` (s,
    drawn in ms)."""
    left, right, top, bottom = 52, 10, 22, 30
    w, h = width - left - right, height - top - bottom
    t_ms = np.asarray(t, dtype=float) * 1e3
    finite = [np.asarray(v, dtype=float) for _, v in series]
    lo = min((float(np.nanmin(v)) for v in finite if v.size), default=0.0)
    hi = max((float(np.nanmax(v)) for v in finite if v.size), default=1.0)
    y0, y1 = _ticks(lo, hi)
    x0, x1 = (float(t_ms[0]), float(t_ms[-1])) if t_ms.size > 1 else (0.0, 1.0)
    if x1 <= x0:
        x1 = x0 + 1.0

    def px(x: np.ndarray) -> np.ndarray:
        return left + (x - x0) / (x1 - x0) * w

    def py(y: np.ndarray) -> np.ndarray:
        return top + (1.0 - (y - y0) / (y1 - y0)) * h

    parts = [
        f"<svg xmlns='http://www.w3.org/2000/svg' width='{width}' height='{height}' "
        f"font-family='sans-serif' font-size='10'>",
        f"<text x='{left}' y='14' font-size='12'>{html.escape(title)}</text>",
        f"<rect x='{left}' y='{top}' width='{w}' height='{h}' fill='none' stroke='#999'/>",
    ]
    for frac in (0.0, 0.5, 1.0):
        yv = y0 + frac * (y1 - y0)
        yp = float(py(np.array(yv)))
        parts.append(f"<text x='{left - 4}' y='{yp + 3:.1f}' text-anchor='end'>{_number(yv)}</text>")
        xv = x0 + frac * (x1 - x0)
        xp = float(px(np.array(xv)))
        parts.append(
            f"<text x='{xp:.1f}' y='{top + h + 12}' text-anchor='middle'>{_number(xv)}</text>"
        )
    parts.append(
        f"<text x='{left + w / 2:.1f}' y='{height - 4}' text-anchor='middle'>time [ms]</text>"
    )
    parts.append(
        f"<text x='12' y='{top + h / 2:.1f}' transform='rotate(-90 12 {top + h / 2:.1f})' "
        f"text-anchor='middle'>[{html.escape(unit)}]</text>"
    )
    step = max(1, t_ms.size // 600)
    for k, ((label, _), v) in enumerate(zip(series, finite)):
        ok = np.isfinite(v)
        xs, ys = px(t_ms[ok][::step]), py(v[ok][::step])
        points = " ".join(f"{a:.1f},{b:.1f}" for a, b in zip(xs, ys))
        colour = COLOURS[k % len(COLOURS)]
        parts.append(
            f"<polyline fill='none' stroke='{colour}' stroke-width='1.5' points='{points}'/>"
        )
        if len(series) > 1:
            parts.append(
                f"<text x='{left + w - 4}' y='{top + 12 + 11 * k}' text-anchor='end' "
                f"fill='{colour}'>{html.escape(label)}</text>"
            )
    parts.append("</svg>")
    return "".join(parts)


def result_html(result: Shown) -> str:
    """The HTML of a result: verdict, checks, headline numbers, every number (collapsed) and,
    with a trace, the deceleration and pressure curves."""
    ok = result.passed
    verdict = (
        f"<span style='color:{'#2ca02c' if ok else '#d62728'};font-weight:bold'>"
        f"{'PASS' if ok else 'FAIL'}</span>"
    )
    out = [
        f"<div><p><b>{html.escape(result.name)}</b> — {verdict} "
        f"(end of stroke: {html.escape(result.end_reason)})</p>"
    ]
    if result.checks:
        out.append("<table><tr><th>criterion</th><th>value</th><th>limit</th><th></th></tr>")
        for c in result.checks:
            mark = (
                "<span style='color:#2ca02c'>pass</span>"
                if c.passed
                else "<span style='color:#d62728;font-weight:bold'>FAIL</span>"
            )
            out.append(
                f"<tr><td>{html.escape(c.label)}</td><td style='text-align:right'>"
                f"{_number(c.value)} {html.escape(c.unit)}</td><td style='text-align:right'>"
                f"{_number(c.limit)} {html.escape(c.unit)}</td><td>{mark}</td></tr>"
            )
        out.append("</table>")
    head = [k for k in HEADLINE if k in result.summary]
    rest = [k for k in result.summary if k not in head]
    out.append(f"<table>{_rows(result, head)}</table>")
    out.append(
        f"<details><summary>all {len(result.summary)} numbers</summary>"
        f"<table>{_rows(result, rest)}</table></details>"
    )
    for w in result.warnings:
        out.append(f"<p style='color:#ff7f0e'>warning: {html.escape(w)}</p>")
    tr = result.trace
    if tr is not None and "time_s" in tr:
        pressures = [
            (tr.labels[k].replace(" gauge pressure", ""), tr[k] / 1e3)
            for k in tr
            if k.endswith(".gauge_pressure_pa")
        ]
        out.append("<div style='display:flex;gap:12px'>")
        out.append(svg_plot("deceleration", tr["time_s"], [("payload", tr["acceleration_g"])], "g"))
        out.append(svg_plot("gauge pressure", tr["time_s"], pressures, "kPa"))
        out.append("</div>")
    else:
        out.append("<p><i>simulate with trace=True for the curves</i></p>")
    out.append("</div>")
    return "".join(out)
