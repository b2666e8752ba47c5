//! The painting of a bag that the vertical side view (`animation`) and the rigid body's side
//! and front views (`landing_view`) share: each shape's
//! cross-section at a height, to scale, and its outline as seen from any direction, the
//! pressure colour, the hinged lids drawn on the bag's walls, an inner bag inside its bag and
//! the markers of the links between chambers.
//!
//! Lengths are metres in the bag's own frame (`x` across the view, `y` up from the bag's
//! bottom) until a view maps them to the screen.

use crate::widgets::sample;
use airbag_core::document::landing_section::bag_length;
use airbag_core::physics::chamber::InnerBag;
use airbag_core::run::results::EventKind;
use airbag_core::{Design, Run, Shape};
use egui::{Align2, Color32, FontId, Painter, Pos2, Stroke, pos2, vec2};
use std::f64::consts::{FRAC_PI_2, PI};

/// The cross-section of a bag across its axis, squashed to height `h`, in metres: width at
/// the base, width of the top contact patch and the radius of its round sides.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Width at the base (m).
    pub base: f64,
    /// Width of the flat top (m).
    pub top: f64,
    /// Radius of the round sides (m); 0 for straight walls.
    pub radius: f64,
}

/// The section across `shape`'s axis at height `h` (clamped to its inflated height), following
/// each shape's constant-perimeter law: a box's width and a vertical cylinder's diameter
/// (straight walls), a horizontal cylinder's stadium, a semicylinder's flat top on quarter
/// circles, a pillow's flat discs on a half-torus edge, a table bag's square of its inflated
/// volume over its height.
pub fn section(shape: &Shape, h: f64) -> Section {
    let h0 = shape.initial_height();
    let h = h.clamp(0.0, h0);
    match shape {
        Shape::Box { width_m, .. } => Section {
            base: *width_m,
            top: *width_m,
            radius: 0.0,
        },
        Shape::VerticalCylinder { diameter_m, .. } => Section {
            base: *diameter_m,
            top: *diameter_m,
            radius: 0.0,
        },
        // Flat patches of width π(D − h)/2 top and bottom, half-circle ends of radius h/2.
        Shape::HorizontalCylinder { diameter_m, .. } => {
            let flat = PI * (diameter_m - h) / 2.0;
            Section {
                base: flat + h,
                top: flat + h,
                radius: h / 2.0,
            }
        }
        // Flat top f = (R − h)(1 + π/2), quarter circles of radius h, base f + 2h.
        Shape::Semicylinder { radius_m, .. } => {
            let f = (radius_m - h) * (1.0 + PI / 2.0);
            Section {
                base: f + 2.0 * h,
                top: f,
                radius: h,
            }
        }
        // Flat discs of radius a = D/2 − h0/2 + π(h0 − h)/4, a half-torus edge of tube h/2.
        Shape::Pillow {
            diameter_m,
            height_m,
        } => {
            let a = diameter_m / 2.0 - height_m / 2.0 + PI * (height_m - h) / 4.0;
            Section {
                base: 2.0 * a + h,
                top: 2.0 * a + h,
                radius: h / 2.0,
            }
        }
        Shape::Table { .. } => {
            let w = bag_length(shape);
            Section {
                base: w,
                top: w,
                radius: 0.0,
            }
        }
    }
}

/// The widest a bag's section gets over its stroke (m).
pub fn max_width(shape: &Shape) -> f64 {
    let h0 = shape.initial_height();
    (0..=10)
        .map(|k| section(shape, h0 * k as f64 / 10.0).base)
        .fold(0.0, f64::max)
}

/// Points on each round corner of an outline.
const ARC_POINTS: usize = 16;

/// The closed outline of `s` at height `h`, centred on `x = 0` and standing on `y = 0`
/// (metres, `y` up), counter-clockwise.
pub fn section_outline(s: &Section, h: f64) -> Vec<[f64; 2]> {
    let h = h.max(0.0);
    let r = s.radius.min(h);
    let mut pts = Vec::new();
    let arc = |pts: &mut Vec<[f64; 2]>, c: [f64; 2], a0: f64, a1: f64| {
        for k in 0..=ARC_POINTS {
            let a = a0 + (a1 - a0) * k as f64 / ARC_POINTS as f64;
            pts.push([c[0] + r * a.cos(), c[1] + r * a.sin()]);
        }
    };
    if r <= 0.0 {
        pts.extend([
            [-s.base / 2.0, 0.0],
            [s.base / 2.0, 0.0],
            [s.top / 2.0, h],
            [-s.top / 2.0, h],
        ]);
    } else if (s.base - s.top).abs() < 1e-9 {
        // Stadium: flat top and bottom, round ends of radius h/2.
        let half = (s.base / 2.0 - r).max(0.0);
        arc(&mut pts, [half, h / 2.0], -FRAC_PI_2, FRAC_PI_2);
        arc(&mut pts, [-half, h / 2.0], FRAC_PI_2, 3.0 * FRAC_PI_2);
    } else {
        // Semicylinder: flat base, flat top, quarter circles of radius h at the sides.
        let half = s.top / 2.0;
        pts.push([-half - r, 0.0]);
        pts.push([half + r, 0.0]);
        arc(&mut pts, [half, 0.0], 0.0, FRAC_PI_2);
        arc(&mut pts, [-half, 0.0], FRAC_PI_2, PI);
    }
    pts
}

/// True for the shapes that look the same from every side (a vertical cylinder, a pillow).
fn axisymmetric(shape: &Shape) -> bool {
    matches!(shape, Shape::VerticalCylinder { .. } | Shape::Pillow { .. })
}

/// The outline of `shape` squashed to height `h` as seen from a direction at `angle_rad` to
/// its axis in the horizontal plane (0: looking along the axis at the cross-section; π/2:
/// from the side, along its length), centred on `x = 0` and standing on `y = 0` (metres, `y`
/// up), counter-clockwise and convex.
///
/// A bag lying along an axis is its cross-section swept along its length (a prism): seen from
/// the view, the section foreshortened by `|cos angle|`, swept by `length·|sin angle|`
/// across. An axisymmetric bag shows its section from every side.
pub fn outline_seen(shape: &Shape, h: f64, angle_rad: f64) -> Vec<[f64; 2]> {
    let s = section(shape, h);
    let h = h.clamp(0.0, shape.initial_height());
    let pts = section_outline(&s, h);
    if axisymmetric(shape) {
        return pts;
    }
    // Exactly side-on or end-on where the angle is a right angle but for rounding, so that
    // the hull's corners are not split by 1e-16 m.
    let snap = |x: f64| if x < 1e-9 { 0.0 } else { x };
    let (sin, cos) = angle_rad.sin_cos();
    let (squeeze, sweep) = (snap(cos.abs()), 0.5 * bag_length(shape) * snap(sin.abs()));
    let mut swept: Vec<[f64; 2]> = pts
        .iter()
        .flat_map(|p| {
            [
                [p[0] * squeeze - sweep, p[1]],
                [p[0] * squeeze + sweep, p[1]],
            ]
        })
        .collect();
    convex_hull(&mut swept)
}

/// The convex hull of `pts`, counter-clockwise (Andrew's monotone chain).
fn convex_hull(pts: &mut [[f64; 2]]) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(pts.len() + 1);
    for pass in 0..2 {
        let start = hull.len();
        let order: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in order {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Pressure colour: blue at ambient to red at `p_max`.
pub fn pressure_color(p: f64, p_max: f64) -> Color32 {
    let x = if p_max > 0.0 {
        (p / p_max).clamp(0.0, 1.0) as f32
    } else {
        0.0
    };
    let lerp = |a: f32, b: f32| (a + (b - a) * x) as u8;
    Color32::from_rgb(lerp(60.0, 235.0), lerp(110.0, 70.0), lerp(200.0, 50.0))
}

/// Gauge pressure of chamber `k` (the run's order: the bags' main chambers, then the inner
/// bags) at time `t`, interpolated from the trace; 0 where the trace has none.
pub fn chamber_pressure(run: &Run, k: usize, t: f64) -> f64 {
    run.trace
        .bags
        .get(k)
        .and_then(|b| sample::at(&run.trace.time_s, &b.gauge_pressure_pa, t))
        .filter(|p| p.is_finite())
        .unwrap_or(0.0)
}

/// The height an inner bag stands to under a payload at `h`: its inflated height until the
/// payload reaches it, then the payload's.
pub fn inner_height(inner: &InnerBag, h: f64) -> f64 {
    h.min(inner.shape.initial_height()).max(0.0)
}

/// Whether link `k` of `design` is open at time `t`: from the start without a diaphragm, else
/// from its burst event in `run`.
pub fn link_open(design: &Design, run: &Run, k: usize, t: f64) -> bool {
    match design.links.get(k) {
        None => false,
        Some(l) if l.burst_pressure_pa.is_none() => true,
        Some(_) => run
            .events
            .iter()
            .any(|e| e.kind == EventKind::LinkOpened && e.vent == Some(k) && e.t <= t),
    }
}

/// Colour of a link's marker.
const LINK_COLOR: Color32 = Color32::from_rgb(0x3f, 0xd0, 0xa0);

/// Paints a link between the chambers at `a` and `b` (screen points): a thin line joining
/// them and a diamond at its middle, filled when the link is open, hollow while its diaphragm
/// holds.
pub fn draw_link(painter: &Painter, a: Pos2, b: Pos2, open: bool) {
    painter.line_segment([a, b], Stroke::new(1.0, LINK_COLOR.gamma_multiply(0.7)));
    let m = a + (b - a) * 0.5;
    let r = 5.0;
    let pts = vec![
        pos2(m.x, m.y - r),
        pos2(m.x + r, m.y),
        pos2(m.x, m.y + r),
        pos2(m.x - r, m.y),
    ];
    let fill = if open {
        LINK_COLOR
    } else {
        Color32::TRANSPARENT
    };
    painter.add(egui::Shape::convex_polygon(
        pts,
        fill,
        Stroke::new(1.5, LINK_COLOR),
    ));
}

/// Colour of a hinged lid's flap.
const FLAP_COLOR: Color32 = Color32::from_rgb(0xff, 0x9f, 0x40);

/// A hinged lid of a bag at the cursor: its length (m) and opening angle (degrees).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlapAt {
    /// Length of the flap from its hinge (m).
    pub length_m: f64,
    /// Opening angle (degrees, 0 shut).
    pub angle_deg: f64,
}

/// The hinged lids of bag `i` at time `t`, their angles interpolated from the trace (shut
/// where the trace has no angle, e.g. before the run).
pub fn bag_flaps(design: &Design, run: &Run, i: usize, t: f64) -> Vec<FlapAt> {
    let Some(bag) = design.bags.get(i) else {
        return Vec::new();
    };
    let ts = &run.trace.time_s;
    let traced = run.trace.bags.get(i);
    bag.vents
        .iter()
        .enumerate()
        .filter_map(|(j, vent)| {
            let flap = vent.flap()?;
            let angle_deg = traced
                .and_then(|b| b.vents.get(j))
                .and_then(|v| sample::at(ts, &v.lid_angle_deg, t))
                .filter(|a| a.is_finite())
                .unwrap_or(0.0);
            Some(FlapAt {
                length_m: flap.length,
                angle_deg,
            })
        })
        .collect()
}

/// A flap as drawn: its hinge, its free edge and its angle (degrees).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawnFlap {
    hinge: Pos2,
    tip: Pos2,
    angle_deg: f64,
}

/// Where a bag's flaps go on its drawn wall: the bag's top and the ground (screen y) and the
/// drawing's scale (points per metre).
pub struct FlapWall {
    /// Screen y of the bag's bottom.
    pub ground_y: f32,
    /// Screen y of the bag's top.
    pub top_y: f32,
    /// Points per metre.
    pub scale: f32,
}

impl FlapWall {
    /// Shortest and longest flap drawn (points): a real flap may be a few centimetres on a
    /// bag of metres, or longer than a squashed bag is high.
    const LENGTH_PX: (f32, f32) = (8.0, 36.0);

    /// The flaps on the bag outlined by `pts` (screen points): alternately on its right and
    /// left walls, centred at mid-height and stacked upwards, each hinged at its top edge and
    /// swung outwards by its angle (0° lies along the wall, 90° sticks straight out).
    pub fn place(&self, pts: &[Pos2], flaps: &[FlapAt]) -> Vec<DrawnFlap> {
        let mut out = Vec::new();
        let mid = 0.5 * (self.ground_y + self.top_y);
        for (k, f) in flaps.iter().enumerate() {
            let (lo, hi) = Self::LENGTH_PX;
            let len = (f.length_m as f32 * self.scale).clamp(lo, hi);
            let right = k % 2 == 0;
            let level = (k / 2) as f32;
            let hinge_y = (mid - 0.5 * len - level * (len + 4.0)).min(self.ground_y - len);
            // The wall where the orifice's middle is (the widest point at the bag's top or
            // bottom when the bag is flatter than the flap).
            let y = (hinge_y + 0.5 * len).clamp(self.top_y, self.ground_y);
            let Some(x) = wall_x(pts, y, right) else {
                continue;
            };
            let hinge = pos2(x, hinge_y);
            let side = if right { 1.0 } else { -1.0 };
            out.push(DrawnFlap {
                hinge,
                tip: flap_tip(hinge, len, f.angle_deg, side),
                angle_deg: f.angle_deg,
            });
        }
        out
    }
}

/// The free edge of a flap of `len` points hinged at `hinge`, hanging down along its wall
/// when shut and swung outwards (`side` +1 to the right, −1 to the left) by `angle_deg`.
fn flap_tip(hinge: Pos2, len: f32, angle_deg: f64, side: f32) -> Pos2 {
    let a = angle_deg.to_radians() as f32;
    pos2(hinge.x + side * len * a.sin(), hinge.y + len * a.cos())
}

/// The outermost x of the closed outline `pts` at height `y`: its right wall if `right`,
/// else its left; `None` if the outline does not reach `y`.
fn wall_x(pts: &[Pos2], y: f32, right: bool) -> Option<f32> {
    let n = pts.len();
    let xs = (0..n).filter_map(|k| {
        let (a, b) = (pts[k], pts[(k + 1) % n]);
        let (y0, y1) = (a.y.min(b.y), a.y.max(b.y));
        if y < y0 || y > y1 {
            return None;
        }
        if (b.y - a.y).abs() < 1e-6 {
            return Some(if right { a.x.max(b.x) } else { a.x.min(b.x) });
        }
        Some(a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y))
    });
    if right {
        xs.reduce(f32::max)
    } else {
        xs.reduce(f32::min)
    }
}

/// Paints one flap: its plate, its hinge and its angle.
pub fn draw_flap(painter: &Painter, f: &DrawnFlap, text: Color32) {
    painter.line_segment([f.hinge, f.tip], Stroke::new(3.0, FLAP_COLOR));
    painter.circle_filled(f.hinge, 2.5, text);
    let right = f.tip.x >= f.hinge.x;
    painter.text(
        f.tip + vec2(if right { 3.0 } else { -3.0 }, 0.0),
        if right {
            Align2::LEFT_CENTER
        } else {
            Align2::RIGHT_CENTER
        },
        format!("{:.0}°", f.angle_deg),
        FontId::proportional(10.0),
        text,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The area of a closed outline (shoelace; positive counter-clockwise).
    fn area(pts: &[[f64; 2]]) -> f64 {
        let n = pts.len();
        0.5 * (0..n)
            .map(|k| {
                let (a, b) = (pts[k], pts[(k + 1) % n]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum::<f64>()
    }

    fn width(pts: &[[f64; 2]]) -> f64 {
        let xs = pts.iter().map(|p| p[0]);
        xs.clone().fold(f64::MIN, f64::max) - xs.fold(f64::MAX, f64::min)
    }

    /// The outline's width at height `y` (m).
    fn width_at(pts: &[[f64; 2]], y: f64) -> f64 {
        let screen: Vec<Pos2> = pts
            .iter()
            .map(|p| pos2(p[0] as f32, -p[1] as f32))
            .collect();
        let (l, r) = (
            wall_x(&screen, -y as f32, false).unwrap(),
            wall_x(&screen, -y as f32, true).unwrap(),
        );
        f64::from(r - l)
    }

    #[test]
    fn sections_keep_their_area_law() {
        // The drawn semicylinder section has the model's area R·h·(1 + π/2) − h², as an
        // outline too (its arcs are chords: within a percent).
        let s = Shape::Semicylinder {
            radius_m: 1.1,
            length_m: 2.0,
        };
        for h in [0.2, 0.5, 1.0] {
            let sec = section(&s, h);
            let exact = sec.top * h + PI * h * h / 2.0;
            let model = 1.1 * h * (1.0 + PI / 2.0) - h * h;
            assert!((exact - model).abs() < 1e-12);
            let drawn = area(&section_outline(&sec, h));
            assert!(
                (drawn / model - 1.0).abs() < 0.01,
                "{drawn} against {model}"
            );
        }
        // A horizontal cylinder's stadium holds the model's V/L = π·h·(2D − h)/4.
        let c = Shape::HorizontalCylinder {
            diameter_m: 1.0,
            length_m: 2.0,
        };
        for h in [0.3, 0.7, 1.0] {
            let drawn = area(&section_outline(&section(&c, h), h));
            let model = PI * h * (2.0 - h) / 4.0;
            assert!(
                (drawn / model - 1.0).abs() < 0.01,
                "{drawn} against {model}"
            );
        }
    }

    #[test]
    fn a_semicylinder_seen_from_ahead_is_its_d_section_and_from_the_side_its_length() {
        let s = Shape::Semicylinder {
            radius_m: 1.1,
            length_m: 2.2,
        };
        // Inflated, along its axis: the half disc, 2.2 m wide on the ground, round on top.
        let ahead = outline_seen(&s, 1.1, 0.0);
        assert!((width(&ahead) - 2.2).abs() < 1e-9);
        assert!((width_at(&ahead, 0.0) - 2.2).abs() < 1e-6);
        assert!(
            width_at(&ahead, 1.0) < 1.0,
            "narrow near the top, not a box"
        );
        assert!((area(&ahead) / (PI * 1.1 * 1.1 / 2.0) - 1.0).abs() < 0.01);
        // From the side (either way round): its length at every height, a rectangle 1.1 m
        // high.
        assert_eq!(outline_seen(&s, 1.1, -FRAC_PI_2).len(), 4);
        let side = outline_seen(&s, 1.1, FRAC_PI_2);
        assert_eq!(side.len(), 4);
        assert!((width_at(&side, 0.05) - 2.2).abs() < 1e-6);
        assert!((width_at(&side, 1.05) - 2.2).abs() < 1e-6);
        assert!((area(&side) - 2.2 * 1.1).abs() < 1e-6);
        // Squashed to 0.4 m: wider than the inflated section, with a flat top f.
        let squashed = outline_seen(&s, 0.4, 0.0);
        let f = 0.7 * (1.0 + PI / 2.0);
        assert!((width(&squashed) - (f + 0.8)).abs() < 1e-9);
        assert!((width_at(&squashed, 0.4) - f).abs() < 1e-6);
    }

    #[test]
    fn a_bag_seen_at_an_angle_spans_its_footprint() {
        // A 2.4 × 1.2 box at 30° to the view: |cos|·width + |sin|·length across.
        let b = Shape::Box {
            length_m: 2.4,
            width_m: 1.2,
            height_m: 1.0,
        };
        let a = 30f64.to_radians();
        let seen = outline_seen(&b, 1.0, a);
        assert!((width(&seen) - (1.2 * a.cos() + 2.4 * a.sin())).abs() < 1e-9);
        assert_eq!(seen.len(), 4, "a box is still a rectangle");
        // A vertical cylinder and a pillow look the same from every side.
        for shape in [
            Shape::VerticalCylinder {
                diameter_m: 1.5,
                height_m: 0.8,
            },
            Shape::Pillow {
                diameter_m: 1.5,
                height_m: 0.5,
            },
        ] {
            let h = 0.8 * shape.initial_height();
            assert_eq!(outline_seen(&shape, h, 0.3), outline_seen(&shape, h, 1.2));
        }
    }

    #[test]
    fn a_flap_hangs_along_its_wall_when_shut_and_swings_out() {
        let hinge = pos2(100.0, 50.0);
        let shut = flap_tip(hinge, 20.0, 0.0, 1.0);
        assert!((shut.x - 100.0).abs() < 1e-4 && (shut.y - 70.0).abs() < 1e-4);
        let out = flap_tip(hinge, 20.0, 90.0, 1.0);
        assert!((out.x - 120.0).abs() < 1e-4 && (out.y - 50.0).abs() < 1e-4);
        let left = flap_tip(hinge, 20.0, 90.0, -1.0);
        assert!((left.x - 80.0).abs() < 1e-4);
    }

    #[test]
    fn flaps_sit_on_the_walls_of_the_drawn_bag() {
        // A box 2 m across, 1 m high, at 100 pt/m on a ground at y = 300 around x = 200.
        let shape = Shape::Box {
            length_m: 1.0,
            width_m: 2.0,
            height_m: 1.0,
        };
        let screen = |h: f64| -> Vec<Pos2> {
            section_outline(&section(&shape, h), h)
                .iter()
                .map(|p| pos2(200.0 + 100.0 * p[0] as f32, 300.0 - 100.0 * p[1] as f32))
                .collect()
        };
        let pts = screen(1.0);
        assert_eq!(wall_x(&pts, 250.0, true), Some(300.0));
        assert_eq!(wall_x(&pts, 250.0, false), Some(100.0));
        assert_eq!(wall_x(&pts, 100.0, true), None, "above the bag");
        let wall = FlapWall {
            ground_y: 300.0,
            top_y: 200.0,
            scale: 100.0,
        };
        let flap = |angle_deg| FlapAt {
            length_m: 0.2,
            angle_deg,
        };
        let drawn = wall.place(&pts, &[flap(0.0), flap(45.0)]);
        assert_eq!(drawn.len(), 2);
        // The first on the right wall, 20 pt long, centred at mid-height; the second on the
        // left, swung out to the left.
        assert_eq!(drawn[0].hinge, pos2(300.0, 240.0));
        assert!((drawn[0].tip.y - 260.0).abs() < 1e-4);
        assert_eq!(drawn[1].hinge.x, 100.0);
        assert!(drawn[1].tip.x < 100.0);
        // The stroke's end: a bag flatter than the flap still shows it, above the ground.
        let low = FlapWall {
            ground_y: 300.0,
            top_y: 298.0,
            scale: 100.0,
        };
        let drawn = low.place(&screen(0.02), &[flap(10.0)]);
        assert_eq!(drawn.len(), 1);
        assert!(drawn[0].hinge.y <= 300.0 - 20.0 + 1e-4);
    }
}
