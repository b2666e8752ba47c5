#!/usr/bin/env python3
"""Run a rigid-body design at one drift speed over drift directions and touch-down attitude
corners, and print which criteria fail where: the screening grid of docs/drift-safe.md.

    python3 cli/scripts/corner_grid.py DESIGN [--speed 5] [--directions 0,45,...] \
        [--corners 5:5,-5:5] [--airbag target/release/airbag] [--set PATH=VALUE ...]

Each run is `airbag simulate DESIGN --json` with the touch-down's drift speed, direction, pitch
and roll set (`--set`), one run at a time. Standard library only. Exit 0 when every run passes.
"""

import argparse
import json
import subprocess
import sys


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("design")
    ap.add_argument("--speed", type=float, default=5.0, help="drift speed (m/s)")
    ap.add_argument("--directions", default="0,45,90,135,180,225,270,315", help="degrees, 0 nose-first")
    ap.add_argument("--corners", default="5:5,5:-5,-5:5,-5:-5", help="pitch:roll pairs (degrees)")
    ap.add_argument("--airbag", default="target/release/airbag", help="the airbag binary")
    ap.add_argument("--set", action="append", default=[], help="a design parameter, as simulate --set")
    a = ap.parse_args()
    dirs = [float(x) for x in a.directions.split(",")]
    corners = [tuple(float(v) for v in c.split(":")) for c in a.corners.split(",")]
    worst = {"peak_g": 0.0, "seat_peak_g": 0.0, "end_height_m": 0.0, "max_pitch_deg": 0.0}
    failed = 0
    print(f"{'pitch':>6} {'roll':>6} {'dir':>5}  {'n_max':>6} {'seat':>6} {'s_end':>6} {'pitch':>6}  failing")
    for pitch, roll in corners:
        for d in dirs:
            sets = a.set + [
                f"landing.touchdown.drift_speed_mps={a.speed}",
                f"landing.touchdown.drift_direction_deg={d}",
                f"landing.touchdown.pitch_deg={pitch}",
                f"landing.touchdown.roll_deg={roll}",
            ]
            cmd = [a.airbag, "simulate", a.design, "--json"] + [x for s in sets for x in ("--set", s)]
            p = subprocess.run(cmd, capture_output=True, text=True)
            if not p.stdout.strip():
                print(f"{pitch:6.1f} {roll:6.1f} {d:5.0f}  run failed: {p.stderr.strip()}")
                failed += 1
                continue
            r = json.loads(p.stdout)
            bad = [c["key"] for c in r["checks"] if not c["passed"]]
            failed += bool(bad)
            for k in worst:
                worst[k] = max(worst[k], r.get(k) or 0.0)
            print(f"{pitch:6.1f} {roll:6.1f} {d:5.0f}  {r['peak_g']:6.2f} {r.get('seat_peak_g', 0):6.2f} "
                  f"{r['end_height_m']:6.3f} {r.get('max_pitch_deg', 0):6.1f}  {', '.join(bad) or '-'}")
    n = len(corners) * len(dirs)
    print(f"{n - failed} of {n} pass; worst n_max {worst['peak_g']:.2f} g, seat {worst['seat_peak_g']:.2f} g, "
          f"s_end {worst['end_height_m']:.3f} m, pitch {worst['max_pitch_deg']:.1f} deg")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
