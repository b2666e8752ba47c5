#!/usr/bin/env python3
"""Volume law V(h) of the Bertin balloon-skirt airbag of Lee (1988), NATICK/TR-88/059.

Printed geometry (Fig. 1A/2A): balloon = frustum of fabric, top diameter 19.7 in (0.500 m) at
the payload platform, bottom 27.6 in (0.701 m) at the intermediate platform, height 15.8 in
(0.401 m); skirt = fabric cylinder 31.5 in (0.800 m) diameter, 9.84 in (0.250 m) high, between
the intermediate platform and the bottom platform. Platforms rigid and flat, fabric inextensible.

Assumptions (stated in the reference cases and docs/validation.md):
1. Each fabric wall keeps its printed meridian length and takes the form of a circular arc
   bulging outward between its two attachment circles; where the arc would leave the space
   between the platforms, the fabric lies flat on the platform and the arc meets it tangentially.
2. The volume of each part follows from Pappus' theorem (revolved wall segment plus the cone
   frustum under the chord).
3. The gas is at one pressure (no choke), so the free intermediate platform settles where the
   two parts' dV/dh are equal: the bag takes the split h = h_b + h_s of largest total volume.
   (The no-choke drops had no intermediate platform; their joint is taken as a ring at the
   printed radii, the same law.)
4. The knots are the flat bag (0, 0), then every 0.02 m from 0.04 m up to the inflated height
   (the arcs' tangency solve is not used below 0.04 m, where the stroke ends anyway).
The inflated (unloaded) height is where the total volume is largest (dV/dh = 0).
Prints the (h, V) knots of the `Table` shape of the reference cases `lee-1988-*.ron`
(run: python3 lee-1988-volume-law.py; plain Python 3, a minute or two).
"""
import math

IN = 0.0254


def theta_of(ratio):
    """Half-angle t of a circular arc with chord/length = sin t / t (0 <= t <= pi)."""
    if ratio >= 1.0:
        return 0.0
    lo, hi = 0.0, math.pi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if math.sin(mid) / mid > ratio:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def arc(p0, p1, length):
    """Volume of revolution under the arc from p0=(r0,z0) to p1=(r1,z1), bulging to +r, and the
    tangent angles (from +r, radians) at both ends. Volume = region between the axis, the arc
    and the horizontal planes through the ends."""
    (r0, z0), (r1, z1) = p0, p1
    dr, dz = r1 - r0, z1 - z0
    c = math.hypot(dr, dz)
    t = theta_of(c / length)
    phi = math.atan2(dz, dr)
    cone = math.pi * dz * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0
    if t < 1e-12:
        return cone, phi, phi
    big_r = length / (2.0 * t)
    seg = big_r * big_r * (2.0 * t - math.sin(2.0 * t)) / 2.0
    d = 4.0 * big_r * math.sin(t) ** 3 / (3.0 * (2.0 * t - math.sin(2.0 * t)))
    nr = dz / c  # outward normal's r component
    mr = 0.5 * (r0 + r1)
    xc = mr + nr * (d - big_r * math.cos(t))
    return cone + 2.0 * math.pi * xc * seg, phi - t, phi + t


def wall_volume(r_bot, r_top, length, h):
    """Volume between two flat discs a height h apart joined by a fabric wall of meridian length
    `length` attached at radii r_bot (bottom) and r_top (top)."""
    if h <= 0.0:
        return 0.0

    def with_flats(fb, ft):
        p0, p1 = (r_bot + fb, 0.0), (r_top + ft, h)
        # Fabric lying flat on a platform encloses no height; the arc starts where it ends.
        return arc(p0, p1, length - fb - ft)

    v, a0, a1 = with_flats(0.0, 0.0)
    if a0 >= 0.0 and a1 <= math.pi:
        return v

    def solve_top(fb):
        # Flat on top until the arc meets the top platform tangentially (a1 = pi).
        lo, hi = 0.0, length - fb - h
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            _, _, a1 = with_flats(fb, mid)
            if a1 > math.pi:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    def solve_bot(ft):
        lo, hi = 0.0, length - ft - h
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            _, a0, _ = with_flats(mid, ft)
            if a0 < 0.0:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    fb = ft = 0.0
    for _ in range(30):  # alternate until both tangency conditions hold
        old = (fb, ft)
        _, a0, a1 = with_flats(fb, ft)
        if a1 > math.pi + 1e-12 or ft > 0.0:
            ft = solve_top(fb)
        _, a0, a1 = with_flats(fb, ft)
        if a0 < -1e-12 or fb > 0.0:
            fb = solve_bot(ft)
        if abs(fb - old[0]) + abs(ft - old[1]) < 1e-10:
            break
    v, _, _ = with_flats(fb, ft)
    return v


R_TOP, R_MID, H_B = 19.7 * IN / 2, 27.6 * IN / 2, 15.8 * IN
R_SK, H_SK = 31.5 * IN / 2, 9.84 * IN
L_B = math.hypot(R_MID - R_TOP, H_B)
L_S = H_SK


def balloon(h):
    return wall_volume(R_MID, R_TOP, L_B, h)


def skirt(h):
    return wall_volume(R_SK, R_SK, L_S, h)


def total(h):
    """Largest balloon + skirt volume with h_b + h_s = h (golden-section on the split)."""
    lo, hi = max(0.0, h - L_S), min(h, H_B)
    f = lambda hb: balloon(hb) + skirt(h - hb)
    g = (math.sqrt(5) - 1) / 2
    a, b = lo, hi
    for _ in range(40):
        c1, c2 = b - g * (b - a), a + g * (b - a)
        if f(c1) > f(c2):
            b = c2
        else:
            a = c1
    hb = 0.5 * (a + b)
    best = max((f(lo), lo), (f(hi), hi), (f(hb), hb))
    return best[0], best[1]


def table():
    """(h, V) knots from the flat bag to the inflated height h0 (largest volume)."""
    g = (math.sqrt(5) - 1) / 2
    a, b = 0.55, 0.60
    for _ in range(25):
        c1, c2 = b - g * (b - a), a + g * (b - a)
        if total(c1)[0] > total(c2)[0]:
            b = c2
        else:
            a = c1
    h0 = 0.5 * (a + b)
    hs = [0.0] + [0.04 + 0.02 * i for i in range(int((h0 - 0.04) / 0.02) + 1)]
    if h0 - hs[-1] < 0.01:
        hs.pop()
    hs.append(h0)
    vs = [0.0] + [total(h)[0] for h in hs[1:]]
    return hs, vs


if __name__ == "__main__":
    hs, vs = table()
    print("printed prisms: balloon %.4f m3 + skirt %.4f m3, %.4f m high" % (
        math.pi * H_B * (R_TOP**2 + R_TOP * R_MID + R_MID**2) / 3, math.pi * R_SK**2 * H_SK,
        H_B + H_SK))
    print("inflated (largest volume): h0 = %.4f m, V0 = %.5f m3" % (hs[-1], vs[-1]))
    print("fabric (balloon + skirt walls): %.3f m2" % (
        math.pi * (R_TOP + R_MID) * L_B + 2 * math.pi * R_SK * L_S))
    for h in (0.1, 0.2, 0.3, 0.4, 0.5):
        dv = (total(h + 1e-4)[0] - total(h - 1e-4)[0]) / 2e-4
        print("dV/dh at h = %.1f m: %.3f m2 (balloon height %.3f m)" % (h, dv, total(h)[1]))
    print("heights_m: [" + ", ".join("%.4f" % h for h in hs) + "],")
    print("volumes_m3: [" + ", ".join("%.5f" % v for v in vs) + "],")
