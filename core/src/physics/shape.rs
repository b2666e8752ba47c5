//! Bag shape functions: volume `V(h)`, its derivative `dV/dh`, the footprint and the fabric area.
//!
//! `h` is the bag's current height (m), from the ground to the payload. Every shape keeps the
//! length of its fabric section constant while it strokes (the constant-perimeter assumption of
//! Do 2011, used by Alizadeh et al. 2014); see docs/model.md, 'The shape function', for why the
//! paper's printed Eq. (2) cannot be used as a volume law.
//!
//! The force a bag exerts on the payload is the virtual-work force `(p − p_atm)·dV/dh`, which
//! keeps the work done by the gas equal to the work done on the payload for any shape family.
//! The footprint (contact area under the payload) is reported beside it; for the box, vertical
//! cylinder and horizontal cylinder the two are equal, for the semicylinder and the pillow they
//! are not, and `dV/dh` is the one that drives the payload.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The shape family of one bag, with its inflated (initial) dimensions in metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Shape {
    /// A box / vertical prism of rectangular footprint `length_m × width_m` and initial height
    /// `height_m`. `V = B·h`, `B = length·width` (Lee et al. 1991; Alizadeh et al. 2014).
    Box {
        /// Footprint length (m). No default.
        length_m: f64,
        /// Footprint width (m). No default.
        width_m: f64,
        /// Initial (inflated) height (m). No default.
        height_m: f64,
    },
    /// A vertical cylinder (circular prism) of diameter `diameter_m`: `V = π·D²/4·h`.
    VerticalCylinder {
        /// Diameter (m). No default.
        diameter_m: f64,
        /// Initial (inflated) height (m). No default.
        height_m: f64,
    },
    /// A horizontal cylinder of diameter `diameter_m` (= initial height) and axial length
    /// `length_m`, squashed at constant perimeter: `V = π·L·h·(2D − h)/4`,
    /// footprint `L·π·(D − h)/2` (docs/model.md, 'Shape laws'; Alizadeh et al. 2014).
    HorizontalCylinder {
        /// Diameter, equal to the initial height (m). No default.
        diameter_m: f64,
        /// Axial length (m). No default.
        length_m: f64,
    },
    /// A semicylinder lying on its flat side, radius `radius_m` (= initial height), axial length
    /// `length_m`, constant perimeter: section `R·h·(1 + π/2) − h²`,
    /// footprint `L·(R − h)·(1 + π/2)` (docs/model.md, 'Shape laws'). `dV/dh ≠` footprint: at `h = R` the
    /// footprint is 0 but `dV/dh = (π/2 − 1)·R·L`.
    Semicylinder {
        /// Radius, equal to the initial height (m). No default.
        radius_m: f64,
        /// Axial length (m). No default.
        length_m: f64,
    },
    /// An axisymmetric pillow: flat top and bottom discs joined by a half-torus edge whose tube
    /// diameter is the current height. Derived here with Pappus' theorem; see [`pillow`].
    Pillow {
        /// Outer diameter of the inflated pillow (m); must exceed the height. No default.
        diameter_m: f64,
        /// Initial (inflated) height (m). No default.
        height_m: f64,
    },
    /// A user table of `(h, V)` points, interpolated with a monotone cubic (Fritsch–Carlson).
    /// The last point is the inflated state. `fabric_area_m2` is given by the user.
    Table {
        /// Heights (m), strictly increasing, starting at or above 0. At least two points.
        heights_m: Vec<f64>,
        /// Volumes (m³) at those heights, non-decreasing.
        volumes_m3: Vec<f64>,
        /// Fabric surface area (m²) of the inflated bag.
        fabric_area_m2: f64,
    },
}

impl Default for Shape {
    fn default() -> Self {
        Self::HorizontalCylinder {
            diameter_m: 1.0,
            length_m: 2.0,
        }
    }
}

/// Volume, slope and contact area of a shape at one height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeState {
    /// Volume `V(h)` (m³).
    pub volume_m3: f64,
    /// `dV/dh` (m²): the effective area that turns gauge pressure into payload force.
    pub dvdh_m2: f64,
}

impl Shape {
    /// The shape kinds, for menus: `(kind name, default shape)`.
    pub fn kinds() -> [(&'static str, Shape); 6] {
        [
            (
                "Box",
                Shape::Box {
                    length_m: 2.0,
                    width_m: 1.0,
                    height_m: 1.0,
                },
            ),
            (
                "Vertical cylinder",
                Shape::VerticalCylinder {
                    diameter_m: 1.5,
                    height_m: 1.0,
                },
            ),
            (
                "Horizontal cylinder",
                Shape::HorizontalCylinder {
                    diameter_m: 1.0,
                    length_m: 2.0,
                },
            ),
            (
                "Semicylinder",
                Shape::Semicylinder {
                    radius_m: 1.0,
                    length_m: 2.0,
                },
            ),
            (
                "Pillow",
                Shape::Pillow {
                    diameter_m: 2.0,
                    height_m: 1.0,
                },
            ),
            (
                "Table",
                Shape::Table {
                    heights_m: vec![0.0, 0.5, 1.0],
                    volumes_m3: vec![0.0, 0.9, 1.5],
                    fabric_area_m2: 8.0,
                },
            ),
        ]
    }

    /// The human name of this shape's kind.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Shape::Box { .. } => "Box",
            Shape::VerticalCylinder { .. } => "Vertical cylinder",
            Shape::HorizontalCylinder { .. } => "Horizontal cylinder",
            Shape::Semicylinder { .. } => "Semicylinder",
            Shape::Pillow { .. } => "Pillow",
            Shape::Table { .. } => "Table",
        }
    }

    /// The shortest height interval between two knots of a [`Shape::Table`] (m); `None` for
    /// the closed-form shapes, whose `V(h)` has no thin features an integrator step could skip.
    pub fn finest_segment(&self) -> Option<f64> {
        match self {
            Shape::Table { heights_m, .. } => heights_m
                .windows(2)
                .map(|w| w[1] - w[0])
                .filter(|d| *d > 0.0)
                .reduce(f64::min),
            _ => None,
        }
    }

    /// Initial (inflated) height `h0` (m).
    pub fn initial_height(&self) -> f64 {
        match self {
            Shape::Box { height_m, .. }
            | Shape::VerticalCylinder { height_m, .. }
            | Shape::Pillow { height_m, .. } => *height_m,
            Shape::HorizontalCylinder { diameter_m, .. } => *diameter_m,
            Shape::Semicylinder { radius_m, .. } => *radius_m,
            Shape::Table { heights_m, .. } => heights_m.last().copied().unwrap_or(0.0),
        }
    }

    /// Volume and `dV/dh` at height `h` (m). `h` is clamped to `[0, h0]`: below the ground the
    /// bag has its zero-height volume, above its inflated height it has its inflated volume.
    pub fn state(&self, h: f64) -> ShapeState {
        let h0 = self.initial_height();
        let h = h.clamp(0.0, h0);
        match self {
            Shape::Box {
                length_m, width_m, ..
            } => {
                let b = length_m * width_m;
                ShapeState {
                    volume_m3: b * h,
                    dvdh_m2: b,
                }
            }
            Shape::VerticalCylinder { diameter_m, .. } => {
                let b = PI * diameter_m * diameter_m / 4.0;
                ShapeState {
                    volume_m3: b * h,
                    dvdh_m2: b,
                }
            }
            Shape::HorizontalCylinder {
                diameter_m: d,
                length_m: l,
            } => ShapeState {
                volume_m3: PI * l * h * (2.0 * d - h) / 4.0,
                dvdh_m2: PI * l * (d - h) / 2.0,
            },
            Shape::Semicylinder {
                radius_m: r,
                length_m: l,
            } => {
                let k = 1.0 + PI / 2.0;
                ShapeState {
                    volume_m3: l * (r * h * k - h * h),
                    dvdh_m2: l * (r * k - 2.0 * h),
                }
            }
            Shape::Pillow {
                diameter_m,
                height_m,
            } => pillow(*diameter_m, *height_m, h),
            Shape::Table {
                heights_m,
                volumes_m3,
                ..
            } => table(heights_m, volumes_m3, h),
        }
    }

    /// Volume at height `h` (m³).
    pub fn volume(&self, h: f64) -> f64 {
        self.state(h).volume_m3
    }

    /// `dV/dh` at height `h` (m²).
    pub fn dvdh(&self, h: f64) -> f64 {
        self.state(h).dvdh_m2
    }

    /// Inflated volume `V(h0)` (m³).
    pub fn initial_volume(&self) -> f64 {
        self.volume(self.initial_height())
    }

    /// Contact area under the payload at height `h` (m²), from the shape's geometry.
    /// For the box and both cylinders it equals `dV/dh`; see the type docs for the others.
    pub fn footprint(&self, h: f64) -> f64 {
        let h = h.clamp(0.0, self.initial_height());
        match self {
            Shape::Semicylinder {
                radius_m: r,
                length_m: l,
            } => l * (r - h) * (1.0 + PI / 2.0),
            Shape::Pillow {
                diameter_m,
                height_m,
            } => {
                let a = pillow_flat_radius(*diameter_m, *height_m, h);
                PI * a * a
            }
            _ => self.dvdh(h),
        }
    }

    /// Fabric surface area of the inflated bag (m²), ends and base included.
    ///
    /// Box: `2·L·W + 2·(L + W)·h0`. Vertical cylinder: `2·π·D²/4 + π·D·h0`. Horizontal
    /// cylinder: `π·D·L + 2·π·D²/4`. Semicylinder: `π·R·L + 2·R·L + π·R²` (curved side, flat
    /// base, two half-disc ends). Pillow: two flat discs plus a half torus by Pappus,
    /// `2·π·a² + 2·π²·a·r + 4·π·r²` with `r = h0/2`, `a = D/2 − r`. Table: as given.
    pub fn fabric_area(&self) -> f64 {
        match self {
            Shape::Box {
                length_m,
                width_m,
                height_m,
            } => 2.0 * length_m * width_m + 2.0 * (length_m + width_m) * height_m,
            Shape::VerticalCylinder {
                diameter_m,
                height_m,
            } => PI * diameter_m * diameter_m / 2.0 + PI * diameter_m * height_m,
            Shape::HorizontalCylinder {
                diameter_m,
                length_m,
            } => PI * diameter_m * length_m + PI * diameter_m * diameter_m / 2.0,
            Shape::Semicylinder { radius_m, length_m } => {
                PI * radius_m * length_m + 2.0 * radius_m * length_m + PI * radius_m * radius_m
            }
            Shape::Pillow {
                diameter_m,
                height_m,
            } => {
                let r = height_m / 2.0;
                let a = diameter_m / 2.0 - r;
                2.0 * PI * a * a + 2.0 * PI * PI * a * r + 4.0 * PI * r * r
            }
            Shape::Table { fabric_area_m2, .. } => *fabric_area_m2,
        }
    }
}

/// Radius `a` of the pillow's flat discs at height `h`, from the constant meridian length.
///
/// The meridian (axis → along the top disc → round the half-torus edge → back along the bottom
/// disc) has length `2·a + π·r` with tube radius `r = h/2`. Keeping it at its inflated value
/// gives `a(h) = a0 + π·(h0 − h)/4`, `a0 = D/2 − h0/2` (m).
fn pillow_flat_radius(diameter: f64, h0: f64, h: f64) -> f64 {
    let a0 = diameter / 2.0 - h0 / 2.0;
    a0 + PI * (h0 - h) / 4.0
}

/// Axisymmetric torus-edged pillow at height `h`.
///
/// Derivation (Pappus' centroid theorem): the central cylinder of radius `a` and height `h`
/// holds `π·a²·h`; the edge is a half disc of radius `r = h/2` (area `π·r²/2`, centroid
/// `4·r/(3π)` outside the disc edge) swept round the axis at radius `a + 4r/(3π)`, holding
/// `2π·(a + 4r/(3π))·π·r²/2 = π²·a·r² + (4/3)·π·r³`. So `V = π·a²·h + π²·a·r² + (4/3)·π·r³`
/// with `a(h)` from `pillow_flat_radius`. Differentiating with `da/dh = −π/4`,
/// `dr/dh = 1/2`: `dV/dh = π·a² + π·h²·(8 − π²)/16` (m²).
pub fn pillow(diameter: f64, h0: f64, h: f64) -> ShapeState {
    let a = pillow_flat_radius(diameter, h0, h);
    let r = h / 2.0;
    ShapeState {
        volume_m3: PI * a * a * h + PI * PI * a * r * r + 4.0 / 3.0 * PI * r * r * r,
        dvdh_m2: PI * a * a + PI * h * h * (8.0 - PI * PI) / 16.0,
    }
}

/// Fritsch–Carlson monotone cubic Hermite interpolation of a `(h, V)` table at `h`.
///
/// Slopes at the knots are the harmonic-mean form of Fritsch & Carlson (1980), which keeps the
/// interpolant monotone wherever the data are; outside the table the end values hold.
/// Returns `V` (m³) and `dV/dh` (m²).
pub fn table(hs: &[f64], vs: &[f64], h: f64) -> ShapeState {
    let n = hs.len().min(vs.len());
    if n == 0 {
        return ShapeState {
            volume_m3: 0.0,
            dvdh_m2: 0.0,
        };
    }
    if n == 1 || h <= hs[0] {
        return ShapeState {
            volume_m3: vs[0],
            // Below the first knot the volume is held at vs[0], so dV/dh is 0 there: the
            // knot's slope would push the payload with no gas compressed (the invariant tests
            // found a table from h = 0.05 m whose gas work fell 18 % short of the work done).
            dvdh_m2: if n > 1 && h >= hs[0] {
                knot_slope(hs, vs, 0)
            } else {
                0.0
            },
        };
    }
    if h >= hs[n - 1] {
        return ShapeState {
            volume_m3: vs[n - 1],
            dvdh_m2: knot_slope(hs, vs, n - 1),
        };
    }
    // Interval containing h.
    let i = match hs[..n].partition_point(|&x| x <= h) {
        0 => 0,
        k => (k - 1).min(n - 2),
    };
    let dx = hs[i + 1] - hs[i];
    let t = (h - hs[i]) / dx;
    let (m0, m1) = (knot_slope(hs, vs, i), knot_slope(hs, vs, i + 1));
    let (t2, t3) = (t * t, t * t * t);
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    let d00 = (6.0 * t2 - 6.0 * t) / dx;
    let d10 = 3.0 * t2 - 4.0 * t + 1.0;
    let d01 = (-6.0 * t2 + 6.0 * t) / dx;
    let d11 = 3.0 * t2 - 2.0 * t;
    ShapeState {
        volume_m3: h00 * vs[i] + h10 * dx * m0 + h01 * vs[i + 1] + h11 * dx * m1,
        dvdh_m2: d00 * vs[i] + d10 * m0 + d01 * vs[i + 1] + d11 * m1,
    }
}

/// Fritsch–Carlson slope at knot `i` (m²).
fn knot_slope(hs: &[f64], vs: &[f64], i: usize) -> f64 {
    let n = hs.len().min(vs.len());
    let secant = |k: usize| (vs[k + 1] - vs[k]) / (hs[k + 1] - hs[k]);
    if n < 2 {
        return 0.0;
    }
    if i == 0 {
        return secant(0);
    }
    if i == n - 1 {
        return secant(n - 2);
    }
    let (d0, d1) = (secant(i - 1), secant(i));
    if d0 * d1 <= 0.0 {
        return 0.0;
    }
    // Weighted harmonic mean (Fritsch & Butland 1984 form of the Fritsch–Carlson condition).
    let (w0, w1) = (
        2.0 * (hs[i + 1] - hs[i]) + (hs[i] - hs[i - 1]),
        (hs[i + 1] - hs[i]) + 2.0 * (hs[i] - hs[i - 1]),
    );
    (w0 + w1) / (w0 / d0 + w1 / d1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all_shapes() -> Vec<Shape> {
        let mut v: Vec<Shape> = Shape::kinds().into_iter().map(|(_, s)| s).collect();
        v.push(Shape::Table {
            heights_m: vec![0.0, 0.1, 0.4, 0.7, 1.0],
            volumes_m3: vec![0.0, 0.05, 0.5, 0.6, 1.4],
            fabric_area_m2: 5.0,
        });
        v
    }

    #[test]
    fn dvdh_matches_finite_difference_for_every_shape() {
        for s in all_shapes() {
            let h0 = s.initial_height();
            for k in 1..40 {
                let h = h0 * k as f64 / 40.0 + 1e-4;
                if h >= h0 - 1e-3 {
                    continue;
                }
                let e = 1e-6;
                let fd = (s.volume(h + e) - s.volume(h - e)) / (2.0 * e);
                let an = s.dvdh(h);
                assert!(
                    (fd - an).abs() <= 1e-6 * (1.0 + an.abs()),
                    "{}: h={h} fd={fd} analytic={an}",
                    s.kind_name()
                );
            }
        }
    }

    #[test]
    fn volume_rises_with_height_for_every_shape() {
        for s in all_shapes() {
            let h0 = s.initial_height();
            let mut last = -1.0;
            for k in 0..=100 {
                let v = s.volume(h0 * k as f64 / 100.0);
                assert!(v >= last, "{} not monotone", s.kind_name());
                last = v;
            }
        }
    }

    #[test]
    fn closed_forms_at_the_inflated_state() {
        let hc = Shape::HorizontalCylinder {
            diameter_m: 0.6,
            length_m: 2.0,
        };
        assert!((hc.initial_volume() - PI * 0.09 * 2.0).abs() < 1e-12);
        assert!(hc.dvdh(0.6).abs() < 1e-12);
        let sc = Shape::Semicylinder {
            radius_m: 0.3,
            length_m: 1.0,
        };
        assert!((sc.initial_volume() - PI * 0.09 / 2.0).abs() < 1e-12);
        assert!((sc.dvdh(0.3) - (PI / 2.0 - 1.0) * 0.3).abs() < 1e-12);
        assert_eq!(sc.footprint(0.3), 0.0);
        // Pillow: at full height, a cylinder of radius a0 plus a half torus.
        let p = Shape::Pillow {
            diameter_m: 2.0,
            height_m: 0.5,
        };
        let (a0, r) = (0.75, 0.25);
        let expect = PI * a0 * a0 * 0.5 + PI * PI * a0 * r * r + 4.0 / 3.0 * PI * r * r * r;
        assert!((p.initial_volume() - expect).abs() < 1e-12);
        let b = Shape::Box {
            length_m: 2.4,
            width_m: 1.2,
            height_m: 1.2,
        };
        assert!((b.initial_volume() - 3.456).abs() < 1e-12);
        assert!((b.fabric_area() - (2.0 * 2.88 + 2.0 * 3.6 * 1.2)).abs() < 1e-12);
    }

    #[test]
    fn below_the_first_knot_a_table_holds_its_volume_and_pushes_nothing() {
        let (hs, vs) = ([0.05, 0.1], [0.05, 1.05]);
        let s = table(&hs, &vs, 0.02);
        assert_eq!((s.volume_m3, s.dvdh_m2), (0.05, 0.0));
        assert!(table(&hs, &vs, 0.05).dvdh_m2 > 0.0);
    }

    #[test]
    fn table_interpolates_knots_and_stays_monotone() {
        let hs = [0.0, 0.2, 0.5, 1.0];
        let vs = [0.0, 0.1, 0.1, 2.0];
        for (h, v) in hs.iter().zip(vs) {
            assert!((table(&hs, &vs, *h).volume_m3 - v).abs() < 1e-12);
        }
        // Flat section stays flat (no overshoot).
        for k in 0..=30 {
            let h = 0.2 + 0.3 * k as f64 / 30.0;
            assert!((table(&hs, &vs, h).volume_m3 - 0.1).abs() < 1e-12);
        }
    }
}
