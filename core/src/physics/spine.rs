//! The lumped spine model behind the Dynamic Response Index (DRI): a single-degree-of-freedom
//! spring–damper driven by an acceleration history (Stech & Payne 1969, *Dynamic models of the
//! human body*, AMRL-TR-66-157; the model of MIL-S-9479 and NATO STANAG 4569 / AEP-55):
//!
//! `δ'' + 2·ζ·ω·δ' + ω²·δ = a(t)`, `ω` = 52.9 rad/s, `ζ` = 0.224, `DRI = ω²·δ_max/g`,
//!
//! with `δ` the spinal compression (m) and `a(t)` the seat acceleration (m/s²). The formula
//! lives here, in the bottom layer, so that every study can compute it; what a run feeds it and
//! the crew-tolerance report are in `sizing::crew`.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Natural frequency of the spine model `ω` (rad/s) (Stech & Payne 1969).
pub const SPINE_OMEGA_RAD_S: f64 = 52.9;
/// Damping ratio of the spine model `ζ` (–) (Stech & Payne 1969).
pub const SPINE_ZETA: f64 = 0.224;

/// The usual DRI limit (–): MIL-S-9479 ejection seats, ≈ 5 % spinal-injury risk.
pub const DRI_LIMIT: f64 = 18.0;

/// Standard gravity for the DRI's `g` (m/s²).
const G0: f64 = crate::physics::atmosphere::STANDARD_GRAVITY;

/// The lumped spine model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpineModel {
    /// Natural frequency `ω` (rad/s). Default 52.9.
    pub omega_rad_s: f64,
    /// Damping ratio `ζ` (–). Default 0.224.
    pub zeta: f64,
}

impl Default for SpineModel {
    fn default() -> Self {
        Self {
            omega_rad_s: SPINE_OMEGA_RAD_S,
            zeta: SPINE_ZETA,
        }
    }
}

impl SpineModel {
    /// Damped period `2π/(ω·√(1 − ζ²))` (s); the undamped one when `ζ ≥ 1`.
    pub fn damped_period_s(&self) -> f64 {
        let s = (1.0 - self.zeta * self.zeta).max(0.0).sqrt();
        2.0 * PI / (self.omega_rad_s * if s > 0.0 { s } else { 1.0 })
    }

    /// Peak DRI for a constant input `a` (g) applied at rest at `t = 0`:
    /// `a·(1 + exp(−ζ·π/√(1 − ζ²)))` (the step response's overshoot), `2·a` for `ζ = 0`.
    pub fn step_dri(&self, a_g: f64) -> f64 {
        let z = self.zeta;
        if z >= 1.0 {
            return a_g;
        }
        a_g * (1.0 + (-z * PI / (1.0 - z * z).sqrt()).exp())
    }
}

/// The spine's response to an acceleration history.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DriResponse {
    /// `DRI = ω²·δ_max/g` (–); 0 when the spine is never compressed.
    pub dri: f64,
    /// Largest spinal compression `δ_max` (m).
    pub max_compression_m: f64,
    /// When it occurs (s, on the input's clock).
    pub peak_time_s: f64,
}

/// The spine's response to the acceleration `accel_g` (g, spineward positive) sampled at
/// `time_s` (s), linear between samples, held at its last value for `hold_s` (s) after the last
/// sample; the spine starts at rest and unloaded at the first sample. Samples with non-finite
/// values and intervals that do not advance in time are skipped; an empty input gives 0.
pub fn dri_response(
    time_s: &[f64],
    accel_g: &[f64],
    spine: SpineModel,
    hold_s: f64,
) -> DriResponse {
    let w = spine.omega_rad_s;
    let z = spine.zeta;
    let mut out = DriResponse {
        dri: 0.0,
        max_compression_m: 0.0,
        peak_time_s: 0.0,
    };
    if !(w.is_finite() && w > 0.0 && z.is_finite() && z >= 0.0) {
        out.dri = f64::NAN;
        return out;
    }
    // δ in units of g·s² (the input is in g); DRI = ω²·δ_max.
    let rhs = |d: f64, v: f64, u: f64| (v, u - 2.0 * z * w * v - w * w * d);
    let h_max = 2.0 * PI / w / 400.0;
    let (mut d, mut v) = (0.0_f64, 0.0_f64);
    let mut best = (0.0_f64, 0.0_f64);
    let pts: Vec<(f64, f64)> = time_s
        .iter()
        .zip(accel_g)
        .filter(|(t, a)| t.is_finite() && a.is_finite())
        .map(|(t, a)| (*t, *a))
        .collect();
    let Some(&(t_last, a_last)) = pts.last() else {
        return out;
    };
    let mut advance = |t0: f64, u0: f64, t1: f64, u1: f64, d: &mut f64, v: &mut f64| {
        let span = t1 - t0;
        if span.is_nan() || span <= 0.0 {
            return;
        }
        let n = (span / h_max).ceil().max(1.0) as usize;
        let h = span / n as f64;
        let slope = (u1 - u0) / span;
        for i in 0..n {
            let ta = h * i as f64;
            let u = |tau: f64| u0 + slope * tau;
            let k1 = rhs(*d, *v, u(ta));
            let k2 = rhs(*d + h / 2.0 * k1.0, *v + h / 2.0 * k1.1, u(ta + h / 2.0));
            let k3 = rhs(*d + h / 2.0 * k2.0, *v + h / 2.0 * k2.1, u(ta + h / 2.0));
            let k4 = rhs(*d + h * k3.0, *v + h * k3.1, u(ta + h));
            let (d0, v0) = (*d, *v);
            *d += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            *v += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            if *d > best.0 {
                best = (*d, t0 + ta + h);
            }
            if v0 > 0.0 && *v <= 0.0 {
                // A maximum inside the sub-step: refine it on the cubic Hermite of (δ, δ').
                let (s, peak) = hermite_max(d0, v0, *d, *v, h);
                if peak > best.0 {
                    best = (peak, t0 + ta + s * h);
                }
            }
        }
    };
    for p in pts.windows(2) {
        advance(p[0].0, p[0].1, p[1].0, p[1].1, &mut d, &mut v);
    }
    if hold_s > 0.0 && hold_s.is_finite() {
        advance(t_last, a_last, t_last + hold_s, a_last, &mut d, &mut v);
    }
    out.dri = w * w * best.0;
    out.max_compression_m = best.0 * G0;
    out.peak_time_s = best.1;
    out
}

/// The largest value of the cubic Hermite through `(0, y0, y0')` and `(h, y1, y1')` on
/// `[0, h]`, with `y0' > 0 ≥ y1'`: `(s, y)` at the fraction `s` of the step. The derivative
/// `p'(s)/h = a·s² + b·s + c` with `a = 6(y0 − y1)/h + 3(y0' + y1')`,
/// `b = −6(y0 − y1)/h − 4y0' − 2y1'`, `c = y0'` has one root in `[0, 1]`.
fn hermite_max(y0: f64, v0: f64, y1: f64, v1: f64, h: f64) -> (f64, f64) {
    let dy = (y0 - y1) / h;
    let a = 6.0 * dy + 3.0 * (v0 + v1);
    let b = -6.0 * dy - 4.0 * v0 - 2.0 * v1;
    let c = v0;
    let root = if a.abs() < 1e-300 {
        if b != 0.0 { -c / b } else { 1.0 }
    } else {
        let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
        let r1 = (-b - disc) / (2.0 * a);
        let r2 = (-b + disc) / (2.0 * a);
        if (0.0..=1.0).contains(&r1) { r1 } else { r2 }
    };
    let s = root.clamp(0.0, 1.0);
    let (s2, s3) = (s * s, s * s * s);
    let y = (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * h * v0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * h * v1;
    (s, y)
}
