"""A Sobol sensitivity study of the TL Stream's peak deceleration with SALib.

Which of the impact speed, the aircraft's mass and the vents' discharge coefficient c_D drives
the peak g of the default design (``tl-stream.ron``, vent set 2524)? Saltelli's sampling draws
N·(D + 2) designs; ``airbag.evaluate`` runs them in one call, in parallel inside Rust; SALib
estimates the first-order (S1) and total (ST) indices with their 95 % confidence half-widths.

Run it with ``python examples/sobol.py [N]`` (N a power of two, default 512: 2560 runs).
"""

from __future__ import annotations

import sys
import time

import numpy as np
from SALib.analyze import sobol
from SALib.sample import sobol as sobol_sample

import airbag

PROBLEM = {
    "num_vars": 3,
    "names": ["impact.speed_mps", "payload.mass_kg", "bags[*].vents[*].discharge"],
    # 12 m/s ± 1.5 (the canopy's descent and gusts), the light crew to the MTOW, c_D 0.8 ± 0.1.
    "bounds": [[10.5, 13.5], [450.0, 600.0], [0.7, 0.9]],
}


def main(n: int = 512) -> dict:
    design = airbag.preset("tl-stream")
    x = sobol_sample.sample(PROBLEM, n, calc_second_order=False, seed=29)
    start = time.perf_counter()
    y, reasons = airbag.evaluate(design, PROBLEM["names"], x, ["peak_g"], errors=True)
    elapsed = time.perf_counter() - start
    failed = [r for r in reasons if r is not None]
    if failed:
        raise SystemExit(f"{len(failed)} runs failed, e.g. {failed[0]}")
    si = sobol.analyze(PROBLEM, y[:, 0], calc_second_order=False, seed=29)
    print(f"{len(x)} runs of {design.name} in {elapsed:.2f} s; peak g {y.min():.2f} to {y.max():.2f} g")
    print(f"{'input':<30} {'S1':>12} {'ST':>12}")
    for name, s1, s1c, st, stc in zip(PROBLEM["names"], si["S1"], si["S1_conf"], si["ST"], si["ST_conf"]):
        print(f"{name:<30} {s1:6.3f} ±{s1c:5.3f} {st:6.3f} ±{stc:5.3f}")
    return si


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 512)
