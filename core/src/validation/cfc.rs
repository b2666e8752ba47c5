//! Channel-frequency-class (CFC) low-pass filtering of measured signals, after SAE J211-1
//! (*Instrumentation for Impact Test, Part 1: Electronic Instrumentation*), Appendix C.
//!
//! J211's digital CFC filter is a 4-pole phaseless Butterworth: a 2-pole Butterworth low-pass
//! (bilinear transform, pre-warped) run once forward and once backward over the record, so the
//! phase shifts cancel and the magnitudes multiply. Its coefficients, for a sample period `T`
//! (s) and a class number `CFC` (the `60` of CFC 60):
//!
//! ```text
//! ω_d = 2π·CFC·2.0775                      (rad/s; design corner of one 2-pole pass)
//! ω_a = sin(ω_d·T/2) / cos(ω_d·T/2)        (pre-warped, = tan(ω_d·T/2))
//! a0  = ω_a² / (1 + √2·ω_a + ω_a²)
//! a1  = 2·a0,   a2 = a0
//! b1  = −2·(ω_a² − 1) / (1 + √2·ω_a + ω_a²)
//! b2  = (−1 + √2·ω_a − ω_a²) / (1 + √2·ω_a + ω_a²)
//! Y[t] = a0·X[t] + a1·X[t−1] + a2·X[t−2] + b1·Y[t−1] + b2·Y[t−2]
//! ```
//!
//! The factor 2.0775 puts the −3 dB point of the two passes together at `F_H = 5/3·CFC` Hz
//! (J211's corridor: 100 Hz for CFC 60, 300 for 180, 1000 for 600, 1650 for 1000): each pass
//! is a 2-pole Butterworth of corner `f_c`, `|H|² = 1/(1 + (f/f_c)⁴)`, and two passes lose
//! 3 dB where one loses 1.5 dB, at `f = 0.8014·f_c`.
//!
//! J211 asks for pre- and post-event data so the filter's start-up transient falls outside the
//! event. A measured file does not always have enough, so both ends are padded here with an
//! odd (point-mirrored) extension of the record before filtering and the padding is dropped
//! afterwards (the usual `filtfilt` practice; this choice is ours, not J211's).

use crate::document::validate::fmt_value;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A standard SAE J211 channel frequency class.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Cfc {
    /// CFC 60 (`F_H` = 100 Hz): J211's class for whole-body (sled, vehicle) kinematics.
    Cfc60,
    /// CFC 180 (`F_H` = 300 Hz).
    Cfc180,
    /// CFC 600 (`F_H` = 1000 Hz).
    Cfc600,
    /// CFC 1000 (`F_H` = 1650 Hz): head accelerations.
    Cfc1000,
}

/// Why a signal could not be filtered.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum CfcError {
    /// The class number is not one of J211's 60, 180, 600, 1000.
    #[error("CFC {0} is not a J211 channel frequency class (use 60, 180, 600 or 1000)")]
    UnknownClass(u32),
    /// The sample period is not a positive finite number.
    #[error("the sample period {} s is not a positive number", fmt_value(*.0))]
    BadSamplePeriod(f64),
    /// The sampling is too slow for the class: `ω_d·T/2` reaches π/2 and the pre-warped
    /// frequency is infinite. J211 asks for a sample rate of at least 10·`F_H`.
    #[error(
        "a sample rate of {} Hz is too low for CFC {class} (needs more than {} Hz; J211 recommends at least {} Hz)",
        fmt_value(.rate_hz.round()),
        fmt_value(.min_hz.round()),
        fmt_value(.recommended_hz.round())
    )]
    SampleRateTooLow {
        /// The class number.
        class: u32,
        /// The record's sample rate (Hz).
        rate_hz: f64,
        /// Below this the filter cannot be built (Hz).
        min_hz: f64,
        /// J211's recommendation, 10·`F_H` (Hz).
        recommended_hz: f64,
    },
    /// The samples are not equally spaced in time (the filter needs a constant `T`).
    #[error(
        "the samples are not equally spaced: step {step_s:.3e} s at sample {index} against a median step of {median_s:.3e} s (the CFC filter needs a constant sample period)"
    )]
    NonUniformSampling {
        /// 0-based index of the first sample whose step is off.
        index: usize,
        /// That step (s).
        step_s: f64,
        /// The median step (s).
        median_s: f64,
    },
    /// A sample is NaN or infinite.
    #[error("sample {0} is not a finite number")]
    NonFinite(usize),
}

/// The J211 design factor between `CFC` and the corner of one 2-pole pass, `ω_d = 2π·CFC·2.0775`.
pub const J211_CORNER_FACTOR: f64 = 2.0775;

/// Largest relative deviation of a sample step from the median step that still counts as
/// uniform sampling (–). Data loggers' time stamps are rounded; 1 % keeps the filter's corner
/// within 1 %.
pub const UNIFORM_STEP_TOLERANCE: f64 = 0.01;

impl Cfc {
    /// Every class, lowest first.
    pub const ALL: [Cfc; 4] = [Cfc::Cfc60, Cfc::Cfc180, Cfc::Cfc600, Cfc::Cfc1000];

    /// The class for a J211 class number (60, 180, 600, 1000).
    pub fn from_class(class: u32) -> Result<Self, CfcError> {
        match class {
            60 => Ok(Cfc::Cfc60),
            180 => Ok(Cfc::Cfc180),
            600 => Ok(Cfc::Cfc600),
            1000 => Ok(Cfc::Cfc1000),
            other => Err(CfcError::UnknownClass(other)),
        }
    }

    /// The class number, e.g. 60.
    pub fn class(self) -> u32 {
        match self {
            Cfc::Cfc60 => 60,
            Cfc::Cfc180 => 180,
            Cfc::Cfc600 => 600,
            Cfc::Cfc1000 => 1000,
        }
    }

    /// J211's nominal −3 dB frequency of the whole (two-pass) filter, `F_H = 5/3·CFC` (Hz)
    /// (J211 rounds it to 100, 300, 1000 and 1650 Hz).
    pub fn f_h_hz(self) -> f64 {
        5.0 / 3.0 * f64::from(self.class())
    }

    /// The 2-pole coefficients `(a0, a1, a2, b1, b2)` of J211 Appendix C for sample period
    /// `dt_s` (s); see the module documentation for the formulas.
    pub fn coefficients(self, dt_s: f64) -> Result<[f64; 5], CfcError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(CfcError::BadSamplePeriod(dt_s));
        }
        let wd = 2.0 * std::f64::consts::PI * f64::from(self.class()) * J211_CORNER_FACTOR;
        let half = wd * dt_s / 2.0;
        // tan(ω_d·T/2) is finite and positive only below π/2; stay clear of the pole.
        if half >= 0.49 * std::f64::consts::PI {
            return Err(CfcError::SampleRateTooLow {
                class: self.class(),
                rate_hz: 1.0 / dt_s,
                min_hz: wd / (0.98 * std::f64::consts::PI),
                recommended_hz: 10.0 * self.f_h_hz(),
            });
        }
        let wa = half.sin() / half.cos();
        let s2 = std::f64::consts::SQRT_2;
        let den = 1.0 + s2 * wa + wa * wa;
        let a0 = wa * wa / den;
        let b1 = -2.0 * (wa * wa - 1.0) / den;
        let b2 = (-1.0 + s2 * wa - wa * wa) / den;
        Ok([a0, 2.0 * a0, a0, b1, b2])
    }

    /// Filters `x`, sampled every `dt_s` seconds, with the 4-pole phaseless J211 filter: the
    /// 2-pole recursion forward, then backward, over an odd-extended record (module docs).
    /// Records of fewer than 3 samples are returned unchanged.
    pub fn filter(self, x: &[f64], dt_s: f64) -> Result<Vec<f64>, CfcError> {
        let c = self.coefficients(dt_s)?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(CfcError::NonFinite(i));
        }
        let n = x.len();
        if n < 3 {
            return Ok(x.to_vec());
        }
        // Padding: about three time constants of the corner, at most the record less one.
        let pad = ((3.0 / (f64::from(self.class()) * dt_s)).ceil() as usize).min(n - 1);
        let (first, last) = (x[0], x[n - 1]);
        let mut y: Vec<f64> = Vec::with_capacity(n + 2 * pad);
        y.extend((1..=pad).rev().map(|k| 2.0 * first - x[k]));
        y.extend_from_slice(x);
        y.extend((1..=pad).map(|k| 2.0 * last - x[n - 1 - k]));
        pass(&mut y, &c);
        y.reverse();
        pass(&mut y, &c);
        y.reverse();
        Ok(y[pad..pad + n].to_vec())
    }

    /// Filters a record with its time stamps `t_s` (s), which must be equally spaced within
    /// [`UNIFORM_STEP_TOLERANCE`] of their median step.
    pub fn filter_timed(self, t_s: &[f64], x: &[f64]) -> Result<Vec<f64>, CfcError> {
        let dt = uniform_step(t_s)?;
        match dt {
            Some(dt) => self.filter(x, dt),
            None => Ok(x.to_vec()),
        }
    }
}

/// The constant sample period (s) of time stamps `t_s`, checked against the median step within
/// [`UNIFORM_STEP_TOLERANCE`]; `None` for fewer than two samples.
pub fn uniform_step(t_s: &[f64]) -> Result<Option<f64>, CfcError> {
    if t_s.len() < 2 {
        return Ok(None);
    }
    let mut steps: Vec<f64> = t_s.windows(2).map(|w| w[1] - w[0]).collect();
    let mut sorted = steps.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    if !(median.is_finite() && median > 0.0) {
        return Err(CfcError::BadSamplePeriod(median));
    }
    for (i, s) in steps.drain(..).enumerate() {
        let uniform = (s - median).abs() <= UNIFORM_STEP_TOLERANCE * median;
        if !uniform {
            return Err(CfcError::NonUniformSampling {
                index: i + 1,
                step_s: s,
                median_s: median,
            });
        }
    }
    Ok(Some((t_s[t_s.len() - 1] - t_s[0]) / (t_s.len() - 1) as f64))
}

/// One forward pass of the 2-pole recursion in place, started at rest on the first sample
/// (`X[−1] = X[−2] = Y[−1] = Y[−2] = X[0]`, so a constant passes unchanged).
fn pass(y: &mut [f64], c: &[f64; 5]) {
    let [a0, a1, a2, b1, b2] = *c;
    let x0 = y[0];
    let (mut x1, mut x2, mut y1, mut y2) = (x0, x0, x0, x0);
    for v in y.iter_mut() {
        let x = *v;
        let out = a0 * x + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2;
        x2 = x1;
        x1 = x;
        y2 = y1;
        y1 = out;
        *v = out;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Steady-state amplitude of the filtered sine of frequency `f` (Hz), sampled at `fs`,
    /// measured in the middle of a long record.
    fn gain(cfc: Cfc, f: f64, fs: f64) -> f64 {
        let n = (fs * 2.0) as usize;
        let x: Vec<f64> = (0..n)
            .map(|k| (2.0 * PI * f * k as f64 / fs).sin())
            .collect();
        let y = cfc.filter(&x, 1.0 / fs).unwrap();
        y[n / 4..3 * n / 4]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
    }

    #[test]
    fn classes_round_trip_and_unknown_ones_are_refused() {
        for c in Cfc::ALL {
            assert_eq!(Cfc::from_class(c.class()).unwrap(), c);
        }
        assert_eq!(Cfc::from_class(100), Err(CfcError::UnknownClass(100)));
    }

    #[test]
    fn coefficients_have_unit_dc_gain_and_match_j211_for_cfc60_at_10khz() {
        for c in Cfc::ALL {
            let [a0, a1, a2, b1, b2] = c.coefficients(1e-4).unwrap();
            assert!(((a0 + a1 + a2) / (1.0 - b1 - b2) - 1.0).abs() < 1e-12);
        }
        // J211 Appendix C evaluated independently (Python, double precision):
        // ω_d = 2π·60·2.0775 = 783.199 rad/s, ω_a = tan(0.0391600) = 0.0391800.
        let [a0, _, _, b1, b2] = Cfc::Cfc60.coefficients(1e-4).unwrap();
        assert!((a0 - 0.001_452_367_47).abs() < 1e-11, "{a0}");
        assert!((b1 - 1.889_343_224_2).abs() < 1e-9, "{b1}");
        assert!((b2 + 0.895_152_694_1).abs() < 1e-9, "{b2}");
    }

    #[test]
    fn the_two_passes_lose_3_db_at_f_h_and_pass_low_frequencies() {
        for c in Cfc::ALL {
            let fs = 40.0 * c.f_h_hz();
            let g = gain(c, c.f_h_hz(), fs);
            // −3 dB = 0.708; the bilinear warp moves it a little at finite sample rates.
            assert!(
                (g - 0.708).abs() < 0.03,
                "CFC {}: gain {g} at F_H",
                c.class()
            );
            assert!(gain(c, 0.1 * c.f_h_hz(), fs) > 0.99, "CFC {}", c.class());
            assert!(gain(c, 5.0 * c.f_h_hz(), fs) < 0.01, "CFC {}", c.class());
        }
    }

    #[test]
    fn the_filter_is_phaseless_and_keeps_a_constant() {
        // A smooth pulse keeps its peak time.
        let fs = 5000.0;
        let x: Vec<f64> = (0..1000)
            .map(|k| {
                let t = k as f64 / fs;
                (-((t - 0.1) / 0.01).powi(2)).exp()
            })
            .collect();
        let y = Cfc::Cfc60.filter(&x, 1.0 / fs).unwrap();
        let argmax = |v: &[f64]| {
            v.iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .unwrap()
                .0
        };
        assert_eq!(argmax(&y), argmax(&x));
        let c = Cfc::Cfc180.filter(&[3.0; 50], 1e-4).unwrap();
        assert!(c.iter().all(|v| (v - 3.0).abs() < 1e-12));
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        assert!(matches!(
            Cfc::Cfc1000.filter(&[0.0; 10], 1e-3),
            Err(CfcError::SampleRateTooLow { class: 1000, .. })
        ));
        assert!(matches!(
            Cfc::Cfc60.filter(&[0.0, f64::NAN, 1.0], 1e-4),
            Err(CfcError::NonFinite(1))
        ));
        assert!(matches!(
            Cfc::Cfc60.filter(&[0.0; 4], 0.0),
            Err(CfcError::BadSamplePeriod(_))
        ));
        assert!(matches!(
            Cfc::Cfc60.filter_timed(&[0.0, 1e-4, 2e-4, 4e-4], &[0.0; 4]),
            Err(CfcError::NonUniformSampling { index: 3, .. })
        ));
        assert_eq!(
            Cfc::Cfc60.filter(&[1.0, 2.0], 1e-4).unwrap(),
            vec![1.0, 2.0]
        );
    }
}
