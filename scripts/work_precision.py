#!/usr/bin/env python3
"""Draws work-precision diagrams (error against the converged value vs time per run) from the
CSVs of `cargo run --release -p airbag-integration-tests --example work_precision -- LABEL`.

    python3 scripts/work_precision.py OUT.svg A.csv [B.csv ...]

One panel per design, log-log; per solver (the CSVs' `label` column) the median error over the
design's summary values (solid, dots) and the largest (dashed, crosses), each point a tolerance
(whole decades are labelled with their exponent). Standard library only: no plotting package.
"""

import csv
import math
import sys
from collections import OrderedDict

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]
PANEL_W, PANEL_H = 420, 300
MARGIN_L, MARGIN_R, MARGIN_T, MARGIN_B = 62, 14, 30, 44
COLS = 2


def read(paths):
    """Rows by design, then by label, in file order."""
    designs = OrderedDict()
    for path in paths:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                by_label = designs.setdefault(row["design"], OrderedDict())
                by_label.setdefault(row["label"], []).append(row)
    return designs


def decades(lo, hi):
    """Whole decades covering [lo, hi]."""
    return math.floor(math.log10(lo)), math.ceil(math.log10(hi))


def esc(text):
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def panel(out, x0, y0, design, by_label, labels):
    rows = [r for rs in by_label.values() for r in rs]
    times = [float(r["time_us"]) for r in rows]
    errs = [float(r[k]) for r in rows for k in ("err_median", "err_max")]
    errs = [e for e in errs if e > 0.0]
    if not times or not errs:
        return
    tx = decades(min(times), max(times))
    ty = decades(min(errs), max(errs))
    if tx[0] == tx[1]:
        tx = (tx[0], tx[0] + 1)
    if ty[0] == ty[1]:
        ty = (ty[0], ty[0] + 1)
    w = PANEL_W - MARGIN_L - MARGIN_R
    h = PANEL_H - MARGIN_T - MARGIN_B
    left, top = x0 + MARGIN_L, y0 + MARGIN_T

    def px(t):
        return left + (math.log10(t) - tx[0]) / (tx[1] - tx[0]) * w

    def py(e):
        return top + h - (math.log10(e) - ty[0]) / (ty[1] - ty[0]) * h

    out.append(f'<text x="{left + w / 2}" y="{y0 + 18}" text-anchor="middle" '
               f'font-weight="bold">{esc(design)}</text>')
    out.append(f'<rect x="{left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="#444"/>')
    for k in range(tx[0], tx[1] + 1):
        x = px(10.0**k)
        out.append(f'<line x1="{x}" y1="{top}" x2="{x}" y2="{top + h}" stroke="#ddd"/>')
        out.append(f'<text x="{x}" y="{top + h + 14}" text-anchor="middle">1e{k}</text>')
    for k in range(ty[0], ty[1] + 1):
        y = py(10.0**k)
        out.append(f'<line x1="{left}" y1="{y}" x2="{left + w}" y2="{y}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 4}" y="{y + 4}" text-anchor="end">1e{k}</text>')
    out.append(f'<text x="{left + w / 2}" y="{top + h + 32}" text-anchor="middle">'
               'time per run (µs)</text>')
    out.append(f'<text x="{x0 + 14}" y="{top + h / 2}" text-anchor="middle" '
               f'transform="rotate(-90 {x0 + 14} {top + h / 2})">error (–)</text>')
    for label, rs in by_label.items():
        colour = COLOURS[labels.index(label) % len(COLOURS)]
        for key, dash in (("err_median", ""), ("err_max", ' stroke-dasharray="5,3"')):
            pts = [(px(float(r["time_us"])), py(float(r[key])), r)
                   for r in rs if float(r[key]) > 0.0]
            if not pts:
                continue
            path = " ".join(f"{x:.1f},{y:.1f}" for x, y, _ in pts)
            out.append(f'<polyline points="{path}" fill="none" stroke="{colour}"{dash}/>')
            for x, y, r in pts:
                if key == "err_median":
                    out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="2.5" fill="{colour}"/>')
                    exponent = math.log10(float(r["rtol"]))
                    if abs(exponent - round(exponent)) < 1e-9:
                        out.append(f'<text x="{x + 4:.1f}" y="{y - 4:.1f}" font-size="9" '
                                   f'fill="{colour}">{round(exponent)}</text>')
                else:
                    out.append(f'<path d="M{x - 2.5:.1f},{y - 2.5:.1f}l5,5m0,-5l-5,5" '
                               f'stroke="{colour}"/>')


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    target, paths = sys.argv[1], sys.argv[2:]
    designs = read(paths)
    labels = []
    for by_label in designs.values():
        for label in by_label:
            if label not in labels:
                labels.append(label)
    rows = math.ceil(len(designs) / COLS)
    legend_h = 24
    width, height = COLS * PANEL_W, rows * PANEL_H + legend_h
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="sans-serif" font-size="11">',
           f'<rect width="{width}" height="{height}" fill="white"/>']
    for i, (design, by_label) in enumerate(designs.items()):
        panel(out, (i % COLS) * PANEL_W, (i // COLS) * PANEL_H, design, by_label, labels)
    y = rows * PANEL_H + 14
    x = 20
    for label in labels:
        colour = COLOURS[labels.index(label) % len(COLOURS)]
        out.append(f'<line x1="{x}" y1="{y - 4}" x2="{x + 24}" y2="{y - 4}" stroke="{colour}"/>')
        out.append(f'<text x="{x + 28}" y="{y}">{esc(label)}</text>')
        x += 40 + 7 * len(label)
    out.append(f'<text x="{x + 10}" y="{y}">solid: median error over the summary values; '
               'dashed: largest; numbers: log10 rtol</text>')
    out.append("</svg>")
    with open(target, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
