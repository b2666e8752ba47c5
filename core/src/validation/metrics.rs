//! Error metrics of a simulation against a measured drop test, and the curves to overlay.
//!
//! For each measured channel (pressure, acceleration, displacement, lid position), over a
//! comparison window that is by default the simulated stroke `[0, t_end]` (the simulation's
//! end of stroke, [`crate::run::results::EndReason`]):
//! - **peak error** (%): `100·(x̂_sim − x̂_meas)/|x̂_meas|`, the peaks being the largest values
//!   in the window (the simulated pressure and acceleration peaks are the summary's, refined
//!   between integrator steps);
//! - **time-of-peak error** (s): `t̂_sim − t̂_meas`;
//! - **RMSE** (SI unit of the channel): `sqrt(mean((x_meas(t_k) − x_sim(t_k))²))` over the
//!   measured samples `t_k` in the window, the simulation interpolated linearly at `t_k`;
//!   also as a percentage of the measured peak magnitude (NRMSE).
//!
//! Positive errors mean the simulation is higher, or later.

use crate::document::design::Design;
use crate::document::validate::fmt_value;
use crate::physics::atmosphere::STANDARD_GRAVITY;
use crate::physics::vent::Vent;
use crate::run::results::Run;
use crate::run::simulation::{SimError, simulate};
use crate::validation::cfc::Cfc;
use crate::validation::droptest::{
    AlignedTest, Alignment, CsvFormat, DropTest, DropTestError, Quantity, align,
};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a comparison could not be made.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum CompareError {
    /// The simulation failed.
    #[error("simulation: {0}")]
    Simulation(#[from] SimError),
    /// The measured test could not be aligned or filtered.
    #[error(transparent)]
    DropTest(#[from] DropTestError),
    /// The bag asked for is not in the design.
    #[error("no bag `{name}` in the design (it has {})", available.join(", "))]
    UnknownBag {
        /// The name asked for.
        name: String,
        /// The design's bags.
        available: Vec<String>,
    },
    /// The run has no trace (it was run summary-only).
    #[error("the run has no trace to compare against")]
    NoTrace,
    /// The comparison window is empty or inverted.
    #[error("the comparison window {} s to {} s is empty", fmt_value(*.0), fmt_value(*.1))]
    BadWindow(f64, f64),
}

/// The simulated series a measured test is compared with, on the simulation's time base, in
/// the drop test's conventions (see [`crate::validation::droptest`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimulatedChannels {
    /// Index of the bag whose pressure and lid are compared.
    pub bag: usize,
    /// That bag's name.
    pub bag_name: String,
    /// Time since touch-down (s).
    pub time_s: Vec<f64>,
    /// The bag's gauge pressure (Pa).
    pub pressure_pa: Vec<f64>,
    /// Payload acceleration, up positive (m/s²): the trace's `accel_g` times the design's `g`.
    pub accel_mps2: Vec<f64>,
    /// Travel down since touch-down `h0 − h` (m).
    pub displacement_m: Vec<f64>,
    /// The bag's first variable vent's open area over its full area (–), or its first vent's
    /// when it has no variable vent; `None` for a sealed bag.
    pub lid_fraction: Option<Vec<f64>>,
    /// End of the stroke (s).
    pub stroke_end_s: f64,
    /// The bag's refined pressure peak `(Pa, s)` over the stroke.
    pub pressure_peak: (f64, f64),
    /// The refined deceleration peak `(m/s², s)` over the stroke.
    pub accel_peak: (f64, f64),
}

impl SimulatedChannels {
    /// The channels of `run` (a run of `design` with a trace), for bag `bag` (default: the bag
    /// with the largest pressure peak).
    pub fn from_run(design: &Design, run: &Run, bag: Option<usize>) -> Result<Self, CompareError> {
        let tr = &run.trace;
        if tr.is_empty() || tr.bags.is_empty() {
            return Err(CompareError::NoTrace);
        }
        let s = &run.summary;
        let b = bag
            .unwrap_or(s.peak_pressure_bag)
            .min(tr.bags.len().saturating_sub(1));
        let g = design.environment.gravity_mps2;
        let h0 = tr.height_m[0];
        let bt = &tr.bags[b];
        let vents = design
            .bags
            .get(b)
            .map(|x| x.vents.as_slice())
            .unwrap_or(&[]);
        let lid_index = vents
            .iter()
            .position(|v| matches!(v, Vent::Variable { .. }))
            .or((!vents.is_empty()).then_some(0));
        let lid_fraction = lid_index.and_then(|j| {
            let max = vents[j].max_area();
            bt.vents
                .get(j)
                .map(|vt| vt.area_m2.iter().map(|a| a / max).collect())
        });
        let bag_peak = s
            .bags
            .get(b)
            .map_or((s.peak_pressure_pa, s.peak_pressure_time_s), |bs| {
                (bs.peak_pressure_pa, bs.peak_pressure_time_s)
            });
        Ok(Self {
            bag: b,
            bag_name: bt.name.clone(),
            time_s: tr.time_s.clone(),
            pressure_pa: bt.gauge_pressure_pa.clone(),
            accel_mps2: tr.accel_g.iter().map(|a| a * g).collect(),
            displacement_m: tr.height_m.iter().map(|h| h0 - h).collect(),
            lid_fraction,
            stroke_end_s: s.end_time_s,
            pressure_peak: bag_peak,
            accel_peak: (s.peak_g * g, s.peak_g_time_s),
        })
    }

    /// A simulated channel (`Time` gives the time stamps).
    pub fn channel(&self, q: Quantity) -> Option<&[f64]> {
        match q {
            Quantity::Time => Some(&self.time_s),
            Quantity::Pressure => Some(&self.pressure_pa),
            Quantity::Acceleration => Some(&self.accel_mps2),
            Quantity::Displacement => Some(&self.displacement_m),
            Quantity::LidPosition => self.lid_fraction.as_deref(),
        }
    }

    /// The refined peak `(value, time)` where the simulation has one (pressure, acceleration).
    fn refined_peak(&self, q: Quantity) -> Option<(f64, f64)> {
        match q {
            Quantity::Pressure => Some(self.pressure_peak),
            Quantity::Acceleration => Some(self.accel_peak),
            _ => None,
        }
    }
}

/// How to compare.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CompareOptions {
    /// How measured time is put on the simulation's clock. Default: as measured.
    pub alignment: Alignment,
    /// SAE J211 CFC low-pass filter for the measured acceleration. Default none.
    pub filter: Option<Cfc>,
    /// The bag whose pressure and lid were measured, by name. Default: the bag with the
    /// largest pressure peak.
    pub bag: Option<String>,
    /// Comparison window `(from, to)` in simulation time (s). Default: the stroke.
    pub window_s: Option<(f64, f64)>,
}

/// A time series in SI, for plotting.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Time since touch-down (s).
    pub time_s: Vec<f64>,
    /// Values (the quantity's SI unit).
    pub values: Vec<f64>,
}

/// One channel measured against simulated, ready to plot on one axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Overlay {
    /// The quantity.
    pub quantity: Quantity,
    /// Its SI unit.
    pub unit: String,
    /// The measured, aligned (and for acceleration, filtered) series: the whole record.
    pub measured: Series,
    /// The measured acceleration before filtering, when a filter was applied.
    pub measured_unfiltered: Option<Series>,
    /// The simulated series.
    pub simulated: Series,
}

/// The error metrics of one channel (see the module documentation for the definitions).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChannelMetrics {
    /// The quantity.
    pub quantity: Quantity,
    /// SI unit of the peaks and the RMSE.
    pub unit: String,
    /// Measured peak in the window (SI).
    pub measured_peak: f64,
    /// Its time (s, simulation clock).
    pub measured_peak_time_s: f64,
    /// Simulated peak (SI).
    pub simulated_peak: f64,
    /// Its time (s).
    pub simulated_peak_time_s: f64,
    /// `100·(sim − meas)/|meas|` (%); `None` when the measured peak is 0.
    pub peak_error_pct: Option<f64>,
    /// `t_sim − t_meas` of the peaks (s).
    pub peak_time_error_s: f64,
    /// Root-mean-square difference over the window (SI).
    pub rmse: f64,
    /// RMSE over the measured peak magnitude (%); `None` when that is 0.
    pub nrmse_pct: Option<f64>,
    /// Measured samples in the window.
    pub samples: usize,
}

/// A simulation against a measured drop test: metrics per channel and the overlays.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// The design's name.
    pub design: String,
    /// The test's source (file).
    pub test: String,
    /// The format the test was read in.
    pub format: CsvFormat,
    /// The alignment asked for.
    pub alignment: Alignment,
    /// The measured time of touch-down that was subtracted (s).
    pub offset_s: f64,
    /// The CFC class applied to the acceleration, if any.
    pub filter_cfc: Option<u32>,
    /// The bag compared.
    pub bag: String,
    /// The comparison window `(from, to)` (s).
    pub window_s: (f64, f64),
    /// The simulated end of stroke (s).
    pub stroke_end_s: f64,
    /// Metrics, one per measured channel the simulation has.
    pub metrics: Vec<ChannelMetrics>,
    /// Curves, one per measured channel the simulation has.
    pub overlays: Vec<Overlay>,
    /// Notes for people (import decisions, channels not compared).
    pub notes: Vec<String>,
}

impl Comparison {
    /// The metrics of one channel.
    pub fn channel(&self, q: Quantity) -> Option<&ChannelMetrics> {
        self.metrics.iter().find(|m| m.quantity == q)
    }
}

/// Trace spacing used for comparisons (s) when the design records only integrator steps: fine
/// enough that linear interpolation between trace points is far below measurement noise.
pub const COMPARE_TRACE_INTERVAL_S: f64 = 1e-4;

/// Simulates `design` and compares it with `test`. The run is made with a trace spacing of at
/// most [`COMPARE_TRACE_INTERVAL_S`] and at most the test's sample period (the dense output
/// adds points; the physics is unchanged).
pub fn compare(
    design: &Design,
    test: &DropTest,
    options: &CompareOptions,
) -> Result<Comparison, CompareError> {
    let mut d = design.clone();
    let sample = test
        .time_s
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let want = COMPARE_TRACE_INTERVAL_S.min(sample.max(1e-6));
    d.solver.output_interval_s = Some(d.solver.output_interval_s.map_or(want, |x| x.min(want)));
    let run = simulate(&d)?;
    compare_run(&d, &run, test, options)
}

/// Compares an existing run of `design` (with a trace) with `test`, e.g. the run a GUI already
/// shows.
pub fn compare_run(
    design: &Design,
    run: &Run,
    test: &DropTest,
    options: &CompareOptions,
) -> Result<Comparison, CompareError> {
    let bag = match &options.bag {
        None => None,
        Some(name) => Some(
            design
                .bags
                .iter()
                .position(|b| &b.name == name)
                .ok_or_else(|| CompareError::UnknownBag {
                    name: name.clone(),
                    available: design.bags.iter().map(|b| b.name.clone()).collect(),
                })?,
        ),
    };
    let sim = SimulatedChannels::from_run(design, run, bag)?;
    let aligned = align(test, options.alignment, options.filter, &sim.time_s, |q| {
        sim.channel(q).map(<[f64]>::to_vec)
    })?;
    compare_aligned(design, &sim, &aligned, options.window_s)
}

/// Compares an aligned test with simulated channels over `window_s` (default the stroke).
pub fn compare_aligned(
    design: &Design,
    sim: &SimulatedChannels,
    aligned: &AlignedTest,
    window_s: Option<(f64, f64)>,
) -> Result<Comparison, CompareError> {
    let window = window_s.unwrap_or((0.0, sim.stroke_end_s));
    if !(window.0.is_finite() && window.1.is_finite() && window.1 > window.0) {
        return Err(CompareError::BadWindow(window.0, window.1));
    }
    let test = &aligned.test;
    let mut notes = test.notes.clone();
    let mut metrics = Vec::new();
    let mut overlays = Vec::new();
    for q in test.quantities() {
        let (Some(mx), Some(sx)) = (test.channel(q), sim.channel(q)) else {
            notes.push(format!(
                "{q} is measured but the simulated bag `{}` has no vent to compare it with",
                sim.bag_name
            ));
            continue;
        };
        match channel_metrics(
            q,
            (&test.time_s, mx),
            (&sim.time_s, sx),
            window,
            sim.refined_peak(q),
        ) {
            Some(m) => metrics.push(m),
            None => notes.push(format!(
                "{q}: no measured sample in the window {:.4}–{:.4} s",
                window.0, window.1
            )),
        }
        overlays.push(Overlay {
            quantity: q,
            unit: q.si_unit().into(),
            measured: Series {
                time_s: test.time_s.clone(),
                values: mx.to_vec(),
            },
            measured_unfiltered: match (q, &aligned.unfiltered_accel_mps2) {
                (Quantity::Acceleration, Some(raw)) => Some(Series {
                    time_s: test.time_s.clone(),
                    values: raw.clone(),
                }),
                _ => None,
            },
            simulated: Series {
                time_s: sim.time_s.clone(),
                values: sx.to_vec(),
            },
        });
    }
    Ok(Comparison {
        design: design.name.clone(),
        test: test.source.clone(),
        format: test.format,
        alignment: aligned.alignment,
        offset_s: aligned.offset_s,
        filter_cfc: aligned.filter.map(Cfc::class),
        bag: sim.bag_name.clone(),
        window_s: window,
        stroke_end_s: sim.stroke_end_s,
        metrics,
        overlays,
        notes,
    })
}

/// Linear interpolation of `(t, x)` at `at`, held constant outside the samples. `t` must be
/// increasing (not necessarily strictly: repeated event points take the later value).
pub fn interpolate(t: &[f64], x: &[f64], at: f64) -> f64 {
    let n = t.len().min(x.len());
    if n == 0 {
        return f64::NAN;
    }
    if at <= t[0] {
        return x[0];
    }
    if at >= t[n - 1] {
        return x[n - 1];
    }
    let k = t[..n].partition_point(|&v| v <= at);
    let (t0, t1) = (t[k - 1], t[k]);
    if t1 <= t0 {
        return x[k];
    }
    x[k - 1] + (x[k] - x[k - 1]) * (at - t0) / (t1 - t0)
}

/// The metrics of one channel over `window`: peaks (the simulated one from `sim_peak` when
/// given, else the largest trace value in the window), peak error, time-of-peak error and RMSE
/// (module documentation). `None` when no measured sample falls in the window.
pub fn channel_metrics(
    quantity: Quantity,
    (mt, mx): (&[f64], &[f64]),
    (st, sx): (&[f64], &[f64]),
    window: (f64, f64),
    sim_peak: Option<(f64, f64)>,
) -> Option<ChannelMetrics> {
    let inside = |t: f64| t >= window.0 && t <= window.1;
    let mut samples = 0usize;
    let mut sum_sq = 0.0;
    let mut peak = (f64::NEG_INFINITY, 0.0);
    for (&t, &x) in mt.iter().zip(mx) {
        if !inside(t) {
            continue;
        }
        samples += 1;
        let r = x - interpolate(st, sx, t);
        sum_sq += r * r;
        if x > peak.0 {
            peak = (x, t);
        }
    }
    if samples == 0 {
        return None;
    }
    let (sp, spt) = sim_peak.unwrap_or_else(|| {
        st.iter().zip(sx).filter(|(t, _)| inside(**t)).fold(
            (f64::NEG_INFINITY, 0.0),
            |best, (&t, &x)| {
                if x > best.0 { (x, t) } else { best }
            },
        )
    });
    let rmse = (sum_sq / samples as f64).sqrt();
    let scale = mt
        .iter()
        .zip(mx)
        .filter(|(t, _)| inside(**t))
        .fold(0.0f64, |m, (_, x)| m.max(x.abs()));
    Some(ChannelMetrics {
        quantity,
        unit: quantity.si_unit().into(),
        measured_peak: peak.0,
        measured_peak_time_s: peak.1,
        simulated_peak: sp,
        simulated_peak_time_s: spt,
        peak_error_pct: (peak.0 != 0.0).then(|| 100.0 * (sp - peak.0) / peak.0.abs()),
        peak_time_error_s: spt - peak.1,
        rmse,
        nrmse_pct: (scale > 0.0).then(|| 100.0 * rmse / scale),
        samples,
    })
}

/// How to make a synthetic measurement from a simulation, for tests and demonstrations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SyntheticSpec {
    /// Sample rate (Hz); the paper's logger ran at 5000 (section 1.7).
    pub sample_rate_hz: f64,
    /// Logger time of touch-down (s): the record starts `offset_s` before the impact, with the
    /// payload in free fall.
    pub offset_s: f64,
    /// Record length after touch-down (s).
    pub duration_s: f64,
    /// Peak-to-peak amplitude of the uniform noise on the pressure (Pa).
    pub pressure_noise_pa: f64,
    /// Peak-to-peak amplitude of the uniform noise on the acceleration (m/s²).
    pub accel_noise_mps2: f64,
    /// Seed of the noise generator.
    pub seed: u64,
}

/// A small deterministic noise source: the 64-bit linear congruential generator of Knuth
/// (MMIX: `x ← 6364136223846793005·x + 1442695040888963407 mod 2⁶⁴`), top 53 bits as a
/// uniform number in `[−0.5, 0.5)`.
#[derive(Clone, Debug)]
pub struct Lcg(u64);

impl Lcg {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next uniform number in `[−0.5, 0.5)`.
    pub fn next_centered(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// A synthetic drop test from simulated channels: sampled at `spec.sample_rate_hz` on a logger
/// clock whose touch-down is at `spec.offset_s` (before it: free fall, `−g`, no pressure, no
/// stroke), the simulation interpolated linearly, uniform noise added to pressure and
/// acceleration. After the simulated end the last values are held.
pub fn synthetic_test(sim: &SimulatedChannels, spec: &SyntheticSpec) -> DropTest {
    let mut rng = Lcg::new(spec.seed);
    let dt = 1.0 / spec.sample_rate_hz;
    let n = ((spec.offset_s + spec.duration_s) * spec.sample_rate_hz).round() as usize + 1;
    let mut t = Vec::with_capacity(n);
    let (mut p, mut a, mut s) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..n {
        let tl = k as f64 * dt;
        let ts = tl - spec.offset_s;
        let (pv, av, sv) = if ts < 0.0 {
            (0.0, -STANDARD_GRAVITY, 0.0)
        } else {
            (
                interpolate(&sim.time_s, &sim.pressure_pa, ts),
                interpolate(&sim.time_s, &sim.accel_mps2, ts),
                interpolate(&sim.time_s, &sim.displacement_m, ts),
            )
        };
        t.push(tl);
        p.push(pv + spec.pressure_noise_pa * rng.next_centered());
        a.push(av + spec.accel_noise_mps2 * rng.next_centered());
        s.push(sv);
    }
    DropTest {
        source: "synthetic".into(),
        format: CsvFormat {
            delimiter: ',',
            decimal_comma: false,
        },
        columns: Vec::new(),
        time_s: t,
        pressure_pa: Some(p),
        accel_mps2: Some(a),
        displacement_m: Some(s),
        lid_fraction: None,
        notes: Vec::new(),
    }
}

/// The comparison as a plain-text table for people: how the test was read and aligned, then
/// one row per channel (acceleration in g, the rest in SI).
pub fn format_table(c: &Comparison) -> String {
    use crate::validation::reference::fmt_num;
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "{} against {}", c.design, c.test);
    let _ = writeln!(
        s,
        "  read with delimiter `{}` and a decimal {}",
        if c.format.delimiter == '\t' {
            "tab".to_owned()
        } else {
            c.format.delimiter.to_string()
        },
        if c.format.decimal_comma {
            "comma"
        } else {
            "point"
        }
    );
    let _ = writeln!(
        s,
        "  alignment: {}; measured touch-down at {} s",
        c.alignment.describe(),
        fmt_num(c.offset_s)
    );
    let _ = writeln!(
        s,
        "  acceleration filter: {}",
        c.filter_cfc
            .map_or("none".to_owned(), |k| format!("SAE J211 CFC {k}"))
    );
    let _ = writeln!(
        s,
        "  window: {} to {} s (simulated stroke ends at {} s); bag `{}`",
        fmt_num(c.window_s.0),
        fmt_num(c.window_s.1),
        fmt_num(c.stroke_end_s),
        c.bag
    );
    let _ = writeln!(
        s,
        "  {:<26} {:>11} {:>9} {:>11} {:>9} {:>9} {:>10} {:>11} {:>8}",
        "channel",
        "meas. peak",
        "at [s]",
        "sim. peak",
        "at [s]",
        "peak err",
        "dt peak",
        "RMSE",
        "NRMSE"
    );
    for m in &c.metrics {
        let (scale, unit) = if m.quantity == Quantity::Acceleration {
            (1.0 / STANDARD_GRAVITY, "g")
        } else {
            (1.0, m.unit.as_str())
        };
        let _ = writeln!(
            s,
            "  {:<26} {:>11} {:>9} {:>11} {:>9} {:>9} {:>10} {:>11} {:>8}",
            format!("{} [{unit}]", m.quantity.label()),
            fmt_num(m.measured_peak * scale),
            fmt_num(m.measured_peak_time_s),
            fmt_num(m.simulated_peak * scale),
            fmt_num(m.simulated_peak_time_s),
            m.peak_error_pct
                .map_or("—".to_owned(), |e| format!("{e:+.2} %")),
            format!("{:+.4} s", m.peak_time_error_s),
            fmt_num(m.rmse * scale),
            m.nrmse_pct.map_or("—".to_owned(), |e| format!("{e:.2} %")),
        );
    }
    for n in &c.notes {
        let _ = writeln!(s, "  note: {n}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;

    #[test]
    fn interpolation_is_linear_and_held_outside() {
        let t = [0.0, 1.0, 1.0, 2.0];
        let x = [0.0, 1.0, 3.0, 5.0];
        assert_eq!(interpolate(&t, &x, 0.5), 0.5);
        assert_eq!(interpolate(&t, &x, 1.5), 4.0);
        assert_eq!(interpolate(&t, &x, -1.0), 0.0);
        assert_eq!(interpolate(&t, &x, 9.0), 5.0);
    }

    #[test]
    fn metrics_of_a_known_difference() {
        let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
        let sim: Vec<f64> = t
            .iter()
            .map(|&t| (std::f64::consts::PI * t).sin())
            .collect();
        let meas: Vec<f64> = sim.iter().map(|x| 1.1 * x).collect();
        let m = channel_metrics(
            Quantity::Pressure,
            (&t, &meas),
            (&t, &sim),
            (0.0, 1.0),
            None,
        )
        .unwrap();
        assert!((m.peak_error_pct.unwrap() - 100.0 * (1.0 / 1.1 - 1.0)).abs() < 1e-9);
        assert!(m.peak_time_error_s.abs() < 1e-12);
        // RMS of 0.1·sin over a half period is 0.1/√2.
        assert!((m.rmse - 0.1 / 2f64.sqrt()).abs() < 2e-3, "{}", m.rmse);
        assert_eq!(m.samples, 101);
        assert!(
            channel_metrics(
                Quantity::Pressure,
                (&t, &meas),
                (&t, &sim),
                (5.0, 6.0),
                None
            )
            .is_none()
        );
    }

    #[test]
    fn a_noisy_offset_copy_of_a_run_is_recovered() {
        let d = preset("lee-1991-box.ron").unwrap().unwrap();
        let mut dense = d.clone();
        dense.solver.output_interval_s = Some(COMPARE_TRACE_INTERVAL_S);
        let run = simulate(&dense).unwrap();
        let sim = SimulatedChannels::from_run(&dense, &run, None).unwrap();
        let spec = SyntheticSpec {
            sample_rate_hz: 5000.0,
            offset_s: 0.0123,
            duration_s: 0.3,
            pressure_noise_pa: 100.0,
            accel_noise_mps2: 0.5,
            seed: 7,
        };
        let test = synthetic_test(&sim, &spec);
        let c = compare(
            &d,
            &test,
            &CompareOptions {
                alignment: Alignment::Pressure {
                    threshold_pa: 2000.0,
                },
                ..CompareOptions::default()
            },
        )
        .unwrap();
        assert!((c.offset_s - spec.offset_s).abs() < 2e-4, "{}", c.offset_s);
        let p = c.channel(Quantity::Pressure).unwrap();
        assert!(p.peak_error_pct.unwrap().abs() < 1.0, "{p:?}");
        assert!(p.peak_time_error_s.abs() < 2e-3, "{p:?}");
        assert!(p.nrmse_pct.unwrap() < 1.0, "{p:?}");
    }

    #[test]
    fn lcg_is_deterministic_and_centered() {
        let mut a = Lcg::new(1);
        let mut b = Lcg::new(1);
        let xs: Vec<f64> = (0..10_000).map(|_| a.next_centered()).collect();
        assert!(xs.iter().all(|&x| (-0.5..0.5).contains(&x)));
        assert_eq!(
            xs[..5],
            (0..5).map(|_| b.next_centered()).collect::<Vec<_>>()[..]
        );
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        assert!(mean.abs() < 0.01, "{mean}");
    }
}
