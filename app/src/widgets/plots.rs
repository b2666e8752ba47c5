//! The stacked plots: one per quantity, sharing a linked time axis and cursor, with limit
//! lines, vent opening pressures, event markers, baselines and a hover readout. A rigid-body
//! run adds its pitch and roll, seat accelerations and airframe clearances, and the canopy's
//! pull when its design has one.

use crate::state::Command;
use crate::state::baselines::Baseline;
use crate::state::view::{Curve, ViewSettings};
use crate::widgets::sample;
use crate::widgets::units::{Unit, format_sig};
use airbag_core::run::results::EventKind;
use airbag_core::{Design, Run, Vent};
use egui::{Color32, Id, Rect, RichText, Sense, Stroke, Ui};
use egui_plot::{
    GridInput, GridMark, HLine, Line, LineStyle, Plot, PlotPoint, PlotPoints, Text, VLine,
};
use std::collections::HashSet;

/// Colours of the current run's series, in turn.
const SERIES: [Color32; 8] = [
    Color32::from_rgb(0x4e, 0xa8, 0xff),
    Color32::from_rgb(0xff, 0x9f, 0x40),
    Color32::from_rgb(0x5c, 0xd6, 0x7a),
    Color32::from_rgb(0xe0, 0x6c, 0xe0),
    Color32::from_rgb(0xff, 0xd8, 0x4a),
    Color32::from_rgb(0x4a, 0xe0, 0xd8),
    Color32::from_rgb(0xff, 0x6b, 0x8a),
    Color32::from_rgb(0xa8, 0x9c, 0xff),
];

/// Colour of limit lines.
const LIMIT: Color32 = Color32::from_rgb(0xff, 0x55, 0x44);
/// Colour of the time cursor.
const CURSOR: Color32 = Color32::from_rgb(0xff, 0xff, 0xff);
/// Colour of measured drop-test curves.
const MEASURED: Color32 = Color32::from_rgb(0xf0, 0xf0, 0xf0);

/// Grid lines closer than this (px) are not drawn; the plots set it so that [`time_grid`]
/// can turn egui_plot's `base_step_size` back into milliseconds per pixel.
const GRID_MIN_PX: f32 = 8.0;
/// Spacing (px) of labelled time ticks at least: egui_plot hides x tick labels closer than
/// 60 px and fades them in up to 80 px.
const TIME_LABEL_PX: f64 = 80.0;

/// The labelled time step (ms): the smallest 1-2-5 step whose ticks are at least
/// [`TIME_LABEL_PX`] apart at `ms_per_px`. egui_plot's default decade grid labels only
/// steps of 1, 10, 100 …: a 94 ms stroke across 530 px has its 10 ms ticks 56 px apart
/// (too close to label) and a single 100 ms tick, "0", in range.
fn time_step_ms(ms_per_px: f64) -> f64 {
    let want = (TIME_LABEL_PX * ms_per_px).max(f64::MIN_POSITIVE);
    let decade = 10f64.powf(want.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&step| step >= want * (1.0 - 1e-9))
        .unwrap_or(10.0 * decade)
}

/// The time axis' grid: labelled ticks every [`time_step_ms`], thin lines between them (a
/// fifth of a 1 or 5 step, a quarter of a 2 step) and thick ones every ten labelled steps;
/// and the labelled step (ms), whose [`tick_decimals`] every label uses.
fn time_grid(input: GridInput) -> (Vec<GridMark>, f64) {
    let (lo, hi) = input.bounds;
    let ms_per_px = input.base_step_size / f64::from(GRID_MIN_PX);
    if !(lo.is_finite() && hi.is_finite() && ms_per_px.is_finite() && ms_per_px > 0.0) {
        return (Vec::new(), 1.0);
    }
    let step = time_step_ms(ms_per_px);
    // 2·10^k splits in quarters, 1·10^k and 5·10^k in fifths.
    let leading = step / 10f64.powf(step.log10().floor());
    let parts: i64 = if (leading - 2.0).abs() < 1e-6 { 4 } else { 5 };
    let fine = step / parts as f64;
    let (first, last) = ((lo / fine).ceil(), (hi / fine).floor());
    // At most one fine line per GRID_MIN_PX of a very wide plot; more is a degenerate range.
    let count = last - first;
    if count.is_nan() || count >= 100_000.0 {
        return (Vec::new(), step);
    }
    let marks = (first as i64..=last as i64)
        .map(|k| GridMark {
            value: k as f64 * fine,
            step_size: if k % (10 * parts) == 0 {
                10.0 * step
            } else if k % parts == 0 {
                step
            } else {
                fine
            },
        })
        .collect();
    (marks, step)
}

/// Decimals that show a multiple of `step` exactly: 0 for 1, 2, 5, 10 …, 1 for 0.1, 0.2,
/// 0.5, 2 for 0.05 … (egui_plot's default rounds log10 of the step, so a 0.5 step got no
/// decimals and 1.5 showed as "2").
fn tick_decimals(step: f64) -> usize {
    (-step.log10() - 1e-9).ceil().clamp(0.0, 12.0) as usize
}

/// A time tick's label (ms) with `decimals` decimals ([`tick_decimals`] of the labelled
/// step), the same for every label of the axis: "0.5", "1.0", "1.5" on a 0.5 ms step.
fn time_tick(value_ms: f64, decimals: usize) -> String {
    let text = format!("{value_ms:.decimals$}");
    // No "-0" at the origin.
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_owned()
    } else {
        text
    }
}

/// One named series of a run, in display units.
struct Series {
    name: String,
    points: Vec<[f64; 2]>,
}

/// The plots' persistent state: a pending zoom reset, whether the time axis shows the whole
/// run or its stroke, the legend entries hidden per plot, and the height a legend strip took
/// in the last frame (to share the height between the plots).
#[derive(Debug)]
pub struct Plots {
    reset: bool,
    /// The time axis fits its range again next frame (the first, after a reset or a switch
    /// between the stroke and the whole run); after that it keeps fitting it until the user
    /// zooms, and again after a double-click.
    fit: bool,
    /// The time axis shows the whole run rather than the stroke.
    whole_run: bool,
    hidden: HashSet<(Curve, String)>,
    legend_h: f32,
}

impl Default for Plots {
    fn default() -> Self {
        Self {
            reset: false,
            fit: true,
            whole_run: false,
            hidden: HashSet::new(),
            legend_h: 0.0,
        }
    }
}

/// The payload counts as stopped once its speed is below this share of the impact speed and
/// its acceleration below this share of its largest, for [`stroke_end_s`].
const SETTLED: f64 = 0.05;

/// The end of a run's stroke for the plots' first view (s): the first time after the peak
/// deceleration that the payload has stopped (speed and acceleration below [`SETTLED`] of the
/// impact speed and of the peak: free fall at a rebound's apex is not stopped), with a quarter
/// of that time after it. `None` when the payload never stops or that is most of the run
/// anyway, so the whole run is shown. (A design that bottoms out slowly creeps on for a second
/// after its ~0.1 s stroke, and a landing slides on: the whole run squeezes the stroke into
/// the axis' first tenth.)
pub fn stroke_end_s(run: &Run) -> Option<f64> {
    let tr = &run.trace;
    let v0 = tr.velocity_mps.first()?.abs();
    let n_peak = tr.accel_g.iter().fold(0.0_f64, |m, n| m.max(n.abs()));
    let stopped = tr
        .time_s
        .iter()
        .zip(tr.velocity_mps.iter().zip(&tr.accel_g))
        .find(|&(t, (v, n))| {
            *t >= run.summary.peak_g_time_s
                && v.abs() <= SETTLED * v0
                && n.abs() <= SETTLED * n_peak
        })
        .map(|(t, _)| *t)?;
    let end = 1.25 * stopped;
    (end > 0.0 && end < 0.6 * run_end_s(run)).then_some(end)
}

/// The run's last time (s): the end of the stroke, or of the trace when it goes on after.
fn run_end_s(run: &Run) -> f64 {
    run.summary
        .end_time_s
        .max(run.trace.time_s.last().copied().unwrap_or(0.0))
}

/// How a legend entry's line is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Swatch {
    /// The current run.
    Solid,
    /// A pinned baseline.
    Dashed,
    /// A measured drop test.
    Dotted,
}

/// One entry of a plot's legend strip.
struct LegendEntry {
    name: String,
    color: Color32,
    swatch: Swatch,
}

/// The legend strip above a plot: one entry per series, baseline and measured curve, each
/// clickable to hide or show it. Above the plot, so it never covers the curves (the built-in
/// plot legend sits on the data; six vent series fill a 120-pixel plot).
fn legend_strip(
    ui: &mut Ui,
    curve: Curve,
    entries: &[LegendEntry],
    hidden: &mut HashSet<(Curve, String)>,
) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 10.0;
        for e in entries {
            let key = (curve, e.name.clone());
            let off = hidden.contains(&key);
            let color = if off {
                e.color.gamma_multiply(0.3)
            } else {
                e.color
            };
            let response = ui
                .scope(|ui| {
                    ui.spacing_mut().item_spacing.x = 3.0;
                    let (rect, _) = ui.allocate_exact_size(egui::vec2(16.0, 8.0), Sense::hover());
                    let (a, b) = (rect.left_center(), rect.right_center());
                    let stroke = Stroke::new(2.0, color);
                    match e.swatch {
                        Swatch::Solid => {
                            ui.painter().line_segment([a, b], stroke);
                        }
                        Swatch::Dashed => {
                            ui.painter().extend(egui::Shape::dashed_line(
                                &[a, b],
                                stroke,
                                4.0,
                                2.0,
                            ));
                        }
                        Swatch::Dotted => {
                            ui.painter()
                                .extend(egui::Shape::dotted_line(&[a, b], color, 3.0, 1.0));
                        }
                    }
                    let text = RichText::new(&e.name).small();
                    let text = if off {
                        text.weak().strikethrough()
                    } else {
                        text.color(color)
                    };
                    ui.add(egui::Label::new(text).sense(Sense::click()))
                })
                .inner
                .on_hover_text(if off {
                    "Hidden: click to show"
                } else {
                    "Click to hide this curve"
                });
            if response.clicked() {
                if off {
                    hidden.remove(&key);
                } else {
                    hidden.insert(key);
                }
            }
        }
    });
}

/// The y unit of each plot.
fn unit_of(curve: Curve) -> Unit {
    match curve {
        Curve::Height => Unit::M,
        Curve::Velocity => Unit::MPS,
        Curve::Acceleration => Unit::G,
        Curve::Pressure => Unit::KPA,
        Curve::VentArea => Unit::M2,
        Curve::MassFlow => Unit::KGPS,
        Curve::LidAngle => Unit::DEG,
        Curve::Force => Unit::KN,
        Curve::Volume => Unit::M3,
        Curve::Temperature => Unit::K,
        Curve::Attitude => Unit::DEG,
        Curve::SeatG => Unit::G,
        Curve::Clearance => Unit::M,
        Curve::CanopyPull => Unit::N,
    }
}

/// `(name, SI values)` of each series of `curve` in `run`.
fn columns(curve: Curve, run: &Run) -> Vec<(String, &[f64])> {
    let tr = &run.trace;
    match curve {
        Curve::Height => vec![("h".into(), &tr.height_m[..])],
        Curve::Velocity => vec![("v (up +)".into(), &tr.velocity_mps[..])],
        Curve::Acceleration => vec![("n".into(), &tr.accel_g[..])],
        Curve::Force => vec![("F".into(), &tr.force_n[..])],
        Curve::Pressure => tr
            .bags
            .iter()
            .map(|b| (b.name.clone(), &b.gauge_pressure_pa[..]))
            .collect(),
        Curve::Volume => tr
            .bags
            .iter()
            .map(|b| (b.name.clone(), &b.volume_m3[..]))
            .collect(),
        Curve::Temperature => tr
            .bags
            .iter()
            .map(|b| (b.name.clone(), &b.temperature_k[..]))
            .collect(),
        Curve::VentArea => tr
            .bags
            .iter()
            .flat_map(|b| {
                b.vents
                    .iter()
                    .map(move |v| (format!("{}/{}", b.name, v.name), &v.area_m2[..]))
            })
            .collect(),
        Curve::MassFlow => tr
            .bags
            .iter()
            .flat_map(|b| {
                b.vents
                    .iter()
                    .map(move |v| (format!("{}/{}", b.name, v.name), &v.mass_flow_kgps[..]))
            })
            .collect(),
        Curve::LidAngle => tr
            .bags
            .iter()
            .flat_map(|b| {
                b.vents
                    .iter()
                    .filter(|v| !v.lid_angle_deg.is_empty())
                    .map(move |v| (format!("{}/{}", b.name, v.name), &v.lid_angle_deg[..]))
            })
            .collect(),
        Curve::Attitude => tr.landing.as_ref().map_or_else(Vec::new, |l| {
            vec![
                ("pitch (nose up +)".into(), &l.pitch_deg[..]),
                ("roll (right wing down +)".into(), &l.roll_deg[..]),
            ]
        }),
        Curve::SeatG => tr.landing.as_ref().map_or_else(Vec::new, |l| {
            l.seat_g
                .iter()
                .map(|s| (s.name.clone(), &s.values[..]))
                .collect()
        }),
        Curve::Clearance => tr.landing.as_ref().map_or_else(Vec::new, |l| {
            l.clearance_m
                .iter()
                .map(|s| (s.name.clone(), &s.values[..]))
                .collect()
        }),
        Curve::CanopyPull => tr
            .landing
            .as_ref()
            .filter(|l| !l.canopy_force_n.is_empty())
            .map_or_else(Vec::new, |l| {
                vec![("canopy pull".into(), &l.canopy_force_n[..])]
            }),
    }
}

fn series(curve: Curve, run: &Run) -> Vec<Series> {
    let unit = unit_of(curve);
    let ts = &run.trace.time_s;
    columns(curve, run)
        .into_iter()
        .map(|(name, ys)| Series {
            name,
            points: ts
                .iter()
                .zip(ys)
                .map(|(t, y)| [t * 1e3, unit.show(*y)])
                .collect(),
        })
        .collect()
}

/// Horizontal reference lines of a plot: `(label, y in display units, dashed)`.
fn references(curve: Curve, design: &Design) -> Vec<(String, f64, bool)> {
    let mut out: Vec<(String, f64, bool)> = Vec::new();
    match curve {
        Curve::Acceleration => {
            if let Some(g) = design.criteria.max_g {
                out.push((format!("limit {g} g"), g, false));
            }
            let thr = design.criteria.g_threshold;
            if design.criteria.max_g != Some(thr) {
                out.push((format!("threshold {thr} g"), thr, true));
            }
        }
        Curve::Height => {
            if let Some(s) = design.criteria.max_end_height_m {
                out.push((format!("s_end limit {s} m"), s, true));
            }
        }
        Curve::SeatG => {
            if let Some(g) = design.criteria.max_seat_g {
                out.push((format!("seat limit {g} g"), g, false));
            }
        }
        Curve::Attitude => {
            let k = &design.criteria;
            let limits = match (k.max_pitch_deg, k.max_roll_deg) {
                (Some(p), Some(r)) if p == r => vec![("pitch and roll", p)],
                (p, r) => [("pitch", p), ("roll", r)]
                    .into_iter()
                    .filter_map(|(n, v)| v.map(|v| (n, v)))
                    .collect(),
            };
            for (name, a) in limits {
                out.push((format!("{name} limit ±{a}°"), a, false));
                out.push((String::new(), -a, false));
            }
        }
        Curve::Clearance => out.push(("ground".into(), 0.0, false)),
        Curve::Velocity => {
            if let Some(v) = design.criteria.max_end_speed_mps {
                out.push((format!("|v_end| limit {v} m/s"), -v, true));
            }
        }
        Curve::Pressure => {
            let mut add = |label: String, pa: f64, dashed: bool| {
                let y = Unit::KPA.show(pa);
                if !out.iter().any(|(_, v, _)| (v - y).abs() < 1e-9) {
                    out.push((label, y, dashed));
                }
            };
            // The bags' vents and their inner bags'.
            let vents = design
                .bags
                .iter()
                .flat_map(|b| b.vents.iter().chain(b.inner.iter().flat_map(|n| &n.vents)));
            {
                for vent in vents {
                    match vent {
                        Vent::Fixed {
                            open_pressure_pa, ..
                        } if *open_pressure_pa > 0.0 => {
                            add(
                                format!(
                                    "{} p_fix-open {}",
                                    vent.name(),
                                    Unit::KPA.format(*open_pressure_pa)
                                ),
                                *open_pressure_pa,
                                false,
                            );
                        }
                        Vent::Variable {
                            open_pressure_pa,
                            min_pressure_pa,
                            max_pressure_pa,
                            ..
                        } => {
                            add(
                                format!(
                                    "{} p_A-open {}",
                                    vent.name(),
                                    Unit::KPA.format(*open_pressure_pa)
                                ),
                                *open_pressure_pa,
                                false,
                            );
                            add(
                                format!(
                                    "{} p_A-min {}",
                                    vent.name(),
                                    Unit::KPA.format(*min_pressure_pa)
                                ),
                                *min_pressure_pa,
                                true,
                            );
                            add(
                                format!(
                                    "{} p_A-max {}",
                                    vent.name(),
                                    Unit::KPA.format(*max_pressure_pa)
                                ),
                                *max_pressure_pa,
                                true,
                            );
                        }
                        Vent::Hinged {
                            open_pressure_pa,
                            crack_pressure_pa,
                            ..
                        } => {
                            if *open_pressure_pa > 0.0 {
                                add(
                                    format!(
                                        "{} p_open {}",
                                        vent.name(),
                                        Unit::KPA.format(*open_pressure_pa)
                                    ),
                                    *open_pressure_pa,
                                    false,
                                );
                            }
                            add(
                                format!(
                                    "{} p_crack {}",
                                    vent.name(),
                                    Unit::KPA.format(*crack_pressure_pa)
                                ),
                                *crack_pressure_pa,
                                true,
                            );
                        }
                        Vent::Fixed { .. } => {}
                    }
                }
            }
        }
        Curve::LidAngle => out.extend(lid_angle_references(design)),
        _ => {}
    }
    out
}

/// The lid-angle plot's lines: each hinged lid's opening limit (solid) and, when it comes
/// before the limit, the angle at which its orifice is fully open (dashed), in degrees.
fn lid_angle_references(design: &Design) -> Vec<(String, f64, bool)> {
    let mut out: Vec<(String, f64, bool)> = Vec::new();
    let vents = design
        .bags
        .iter()
        .flat_map(|b| b.vents.iter().chain(b.inner.iter().flat_map(|n| &n.vents)));
    for vent in vents {
        let Some(flap) = vent.flap() else {
            continue;
        };
        let limit = flap.max_angle.to_degrees();
        let full = flap.full_open_angle().to_degrees();
        let mut add = |label: String, y: f64, dashed: bool| {
            if y.is_finite() && !out.iter().any(|(_, v, _)| (v - y).abs() < 1e-9) {
                out.push((label, y, dashed));
            }
        };
        add(format!("{} θ_max {limit:.1}°", vent.name()), limit, false);
        if full < limit - 1e-9 {
            add(format!("{} full open {full:.1}°", vent.name()), full, true);
        }
    }
    out
}

/// What the plots need to draw.
pub struct PlotInput<'a> {
    /// The current run and the design that made it.
    pub current: Option<(&'a Design, &'a Run)>,
    /// Pinned baselines.
    pub baselines: &'a [Baseline],
    /// The time cursor (s).
    pub cursor_s: f64,
    /// True when the current run is not of the design being edited (invalid or running).
    pub stale: bool,
    /// Measured drop-test curves to overlay (from the drop-test window), SI units.
    pub measured: &'a [airbag_core::validation::metrics::Overlay],
}

/// The measured curves that belong on a plot, in its display units (time in ms).
fn measured_series(
    curve: Curve,
    measured: &[airbag_core::validation::metrics::Overlay],
) -> Vec<Series> {
    use airbag_core::validation::droptest::Quantity;
    let g = airbag_core::physics::atmosphere::STANDARD_GRAVITY;
    measured
        .iter()
        .filter_map(|o| {
            // Pressure in Pa → kPa; acceleration m/s² → g (the plot's unit).
            let scale = match (curve, o.quantity) {
                (Curve::Pressure, Quantity::Pressure) => 1e-3,
                (Curve::Acceleration, Quantity::Acceleration) => 1.0 / g,
                _ => return None,
            };
            let points = o
                .measured
                .time_s
                .iter()
                .zip(&o.measured.values)
                .map(|(t, v)| [t * 1e3, v * scale])
                .collect();
            Some(Series {
                name: format!("measured {}", o.quantity.label()),
                points,
            })
        })
        .collect()
}

impl Plots {
    /// Asks for the zoom to be reset on the next frame.
    pub fn reset_zoom(&mut self) {
        self.reset = true;
        self.fit = true;
    }

    /// Draws the plots; returns commands and the screen rectangle they cover.
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        view: &ViewSettings,
        input: &PlotInput<'_>,
    ) -> (Vec<Command>, Rect) {
        let Self {
            reset,
            fit,
            whole_run,
            hidden,
            legend_h: last_legend_h,
        } = self;
        let mut commands = Vec::new();
        let top = ui.cursor().min;
        let Some((design, run)) = input.current else {
            ui.centered_and_justified(|ui| {
                ui.label("No run yet: fix the design's problems (left) to see its plots.");
            });
            return (commands, Rect::from_min_size(top, ui.available_size()));
        };
        let stroke_ms = stroke_end_s(run).map(|t| t * 1e3);
        let run_ms = run_end_s(run).max(1e-6) * 1e3;
        // One click between the stroke and the whole run, when they differ.
        let switch = stroke_ms.map(|stroke_ms| {
            if *whole_run {
                (
                    format!("Stroke (0–{} ms)", format_sig(stroke_ms, 3)),
                    "Show the stroke on the time axis.",
                )
            } else {
                (
                    format!("Whole run (0–{} ms)", format_sig(run_ms, 4)),
                    "Show the whole run on the time axis: the slow settling after the stroke too.",
                )
            }
        });
        if readout(ui, run, input.cursor_s, input.stale, switch) {
            *whole_run = !*whole_run;
            *fit = true;
        }
        // The rigid body's plots only for its runs.
        let rigid = run.trace.landing.is_some();
        // The lid-angle plot only for runs with a hinged lid, the canopy's for runs with one.
        let hinged = has_lid_angles(run);
        let canopy = has_canopy_pull(run);
        let curves: Vec<Curve> = view
            .curves
            .iter()
            .copied()
            .filter(|c| rigid || !c.landing_only())
            .filter(|&c| hinged || c != Curve::LidAngle)
            .filter(|&c| canopy || c != Curve::CanopyPull)
            .collect();
        let curves = &curves;
        if curves.is_empty() {
            ui.label("No plots selected (View > Plots).");
            return (commands, Rect::from_min_size(top, egui::Vec2::ZERO));
        }
        let group = Id::unique("airbag_plots");
        let n = curves.len() as f32;
        let spacing = ui.spacing().item_spacing.y;
        // Legend strips take one line of small text above their plots.
        let shown_baselines = view.baselines && input.baselines.iter().any(|b| b.visible);
        let legend_h = last_legend_h.max(ui.text_style_height(&egui::TextStyle::Small) + spacing);
        let legends = curves
            .iter()
            .filter(|&&c| {
                view.legend
                    && (shown_baselines
                        || columns(c, run).len() > 1
                        || !measured_series(c, input.measured).is_empty())
            })
            .count() as f32;
        let height =
            ((ui.available_height() - spacing * (n - 1.0) - legends * legend_h) / n).max(90.0);
        // The time axis: the stroke, or the whole run when asked or when that is the stroke.
        let t_end_ms = match stroke_ms {
            Some(stroke) if !*whole_run => stroke,
            _ => run_ms,
        };
        let mut rect = Rect::NOTHING;
        let do_reset = std::mem::take(reset);
        let do_fit = std::mem::take(fit) || do_reset;
        egui::ScrollArea::vertical()
            .id_salt("plots_scroll")
            .auto_shrink([false, false])
            .show(ui, |ui| {
                for (k, &curve) in curves.iter().enumerate() {
                    let last = k + 1 == curves.len();
                    let unit = unit_of(curve);
                    let current = series(curve, run);
                    let measured = measured_series(curve, input.measured);
                    let base: Vec<(&Baseline, Vec<Series>)> = if view.baselines {
                        input
                            .baselines
                            .iter()
                            .filter(|b| b.visible)
                            .map(|b| (b, series(curve, &b.run)))
                            .collect()
                    } else {
                        Vec::new()
                    };
                    let refs = if view.limit_lines {
                        references(curve, design)
                    } else {
                        Vec::new()
                    };
                    // The grid spacer finds the labelled step; the tick formatter, called
                    // after it, shows every label with that step's decimals.
                    let decimals_out = std::rc::Rc::new(std::cell::Cell::new(0_usize));
                    let decimals_in = decimals_out.clone();
                    let mut plot = Plot::new(("plot", curve))
                        .height(height)
                        .link_axis(group, [true, false])
                        .link_cursor(group, [true, false])
                        .allow_drag(false)
                        .allow_scroll(false)
                        .allow_zoom([true, false])
                        .default_x_bounds(0.0, t_end_ms)
                        .grid_spacing(egui::Rangef::new(GRID_MIN_PX, 300.0))
                        .x_grid_spacer(move |input| {
                            let (marks, step) = time_grid(input);
                            decimals_out.set(tick_decimals(step));
                            marks
                        })
                        .x_axis_formatter(move |mark, _| time_tick(mark.value, decimals_in.get()))
                        .y_axis_label(format!("{} [{}]", curve.axis_label(), unit.symbol))
                        .y_axis_min_width(56.0)
                        .label_formatter(move |hover| {
                            use egui_plot::HoverPosition;
                            Some(match hover {
                                HoverPosition::NearDataPoint {
                                    plot_name,
                                    position,
                                    ..
                                } => format!(
                                    "{plot_name}\nt = {} ms\n{} {}",
                                    format_sig(position.x, 4),
                                    format_sig(position.y, 4),
                                    unit.symbol
                                ),
                                HoverPosition::Elsewhere { position } => format!(
                                    "t = {} ms\n{} {}",
                                    format_sig(position.x, 4),
                                    format_sig(position.y, 4),
                                    unit.symbol
                                ),
                            })
                        });
                    if view.legend
                        && (current.len() > 1 || !base.is_empty() || !measured.is_empty())
                    {
                        let mut entries: Vec<LegendEntry> = current
                            .iter()
                            .enumerate()
                            .map(|(i, s)| LegendEntry {
                                name: s.name.clone(),
                                color: SERIES[i % SERIES.len()],
                                swatch: Swatch::Solid,
                            })
                            .collect();
                        entries.extend(base.iter().map(|(b, _)| LegendEntry {
                            name: b.name.clone(),
                            color: b.color(),
                            swatch: Swatch::Dashed,
                        }));
                        entries.extend(measured.iter().map(|s| LegendEntry {
                            name: s.name.clone(),
                            color: MEASURED,
                            swatch: Swatch::Dotted,
                        }));
                        let top = ui.cursor().min.y;
                        legend_strip(ui, curve, &entries, hidden);
                        *last_legend_h = ui.cursor().min.y - top;
                    }
                    let shown = |name: &str| !hidden.contains(&(curve, name.to_owned()));
                    let base: Vec<_> = base.into_iter().filter(|(b, _)| shown(&b.name)).collect();
                    let measured: Vec<Series> =
                        measured.into_iter().filter(|s| shown(&s.name)).collect();
                    let current: Vec<(usize, Series)> = current
                        .into_iter()
                        .enumerate()
                        .filter(|(_, s)| shown(&s.name))
                        .collect();
                    if last {
                        plot = plot.x_axis_label("time since touch-down t [ms]");
                    }
                    if matches!(
                        curve,
                        Curve::VentArea
                            | Curve::MassFlow
                            | Curve::Pressure
                            | Curve::Clearance
                            | Curve::LidAngle
                            | Curve::CanopyPull
                    ) {
                        plot = plot.include_y(0.0);
                    }
                    if do_reset {
                        plot = plot.reset();
                    }
                    let events = &run.events;
                    let markers = view.event_markers;
                    let stale = input.stale;
                    let cursor_ms = input.cursor_s * 1e3;
                    let response = plot.show(ui, |pui| {
                        for (bi, (b, list)) in base.into_iter().enumerate() {
                            for s in list {
                                pui.line(
                                    Line::new(b.name.clone(), PlotPoints::new(s.points))
                                        .color(b.color().gamma_multiply(0.85))
                                        .style(LineStyle::dashed_dense())
                                        .width(1.3)
                                        .id(("baseline", bi, curve, s.name.as_str())),
                                );
                            }
                        }
                        for s in measured {
                            pui.line(
                                Line::new(s.name, PlotPoints::new(s.points))
                                    .color(MEASURED)
                                    .style(LineStyle::dotted_dense())
                                    .width(1.5),
                            );
                        }
                        for (i, s) in current {
                            let color = SERIES[i % SERIES.len()];
                            let color = if stale {
                                color.gamma_multiply(0.45)
                            } else {
                                color
                            };
                            pui.line(
                                Line::new(s.name, PlotPoints::new(s.points))
                                    .color(color)
                                    .width(2.0),
                            );
                        }
                        for (label, y, dashed) in refs {
                            let color = LIMIT.gamma_multiply(if dashed { 0.6 } else { 0.9 });
                            let line = HLine::new("", y).color(color).width(1.0).allow_hover(false);
                            pui.hline(if dashed {
                                line.style(LineStyle::dashed_loose())
                            } else {
                                line
                            });
                            pui.text(
                                Text::new(
                                    "",
                                    PlotPoint::new(0.5 * t_end_ms, y),
                                    RichText::new(label).small().color(color),
                                )
                                .anchor(egui::Align2::LEFT_BOTTOM)
                                .allow_hover(false),
                            );
                        }
                        if markers {
                            for e in events {
                                let (color, style) = match e.kind {
                                    EventKind::VentOpened | EventKind::LinkOpened => (
                                        Color32::from_rgb(0xff, 0xd8, 0x4a),
                                        LineStyle::dotted_dense(),
                                    ),
                                    EventKind::LidClosed | EventKind::LidReopened => (
                                        Color32::from_rgb(0x4a, 0xe0, 0xd8),
                                        LineStyle::dotted_loose(),
                                    ),
                                    EventKind::EndOfStroke(_) => (
                                        Color32::from_rgb(0xe0, 0xe0, 0xe0),
                                        LineStyle::dashed_loose(),
                                    ),
                                    EventKind::Strike(_) => {
                                        (Color32::from_rgb(0xff, 0x50, 0x50), LineStyle::Solid)
                                    }
                                    EventKind::CanopyReleased => (
                                        Color32::from_rgb(0xc0, 0x8a, 0xff),
                                        LineStyle::dashed_dense(),
                                    ),
                                    EventKind::EndOfRebound | EventKind::EndOfLanding => (
                                        Color32::from_rgb(0xa0, 0xa0, 0xa0),
                                        LineStyle::dashed_loose(),
                                    ),
                                };
                                pui.vline(
                                    VLine::new("", e.t * 1e3)
                                        .color(color.gamma_multiply(0.7))
                                        .style(style)
                                        .width(1.0)
                                        .allow_hover(false),
                                );
                            }
                        }
                        pui.vline(
                            VLine::new("", cursor_ms)
                                .color(CURSOR.gamma_multiply(0.8))
                                .width(1.0)
                                .allow_hover(false),
                        );
                        if do_fit {
                            // Fit the time axis to its range, and keep fitting it (as edits
                            // change the run) until the user zooms.
                            pui.set_auto_bounds(true);
                        }
                        let r = pui.response();
                        if r.clicked() || r.dragged() {
                            pui.pointer_coordinate().map(|p| p.x / 1e3)
                        } else {
                            None
                        }
                    });
                    // The plot is named by its title for screen readers (and tests), its value
                    // the time range it shows.
                    let (t0, t1) = (
                        response.transform.bounds().min()[0],
                        response.transform.bounds().max()[0],
                    );
                    ui.ctx()
                        .accesskit_node_builder(response.response.id, |node| {
                            node.set_label(curve.title());
                            node.set_value(format!(
                                "t {} to {} ms",
                                format_sig(t0, 4),
                                format_sig(t1, 4)
                            ));
                        });
                    rect = rect.union(response.response.rect);
                    if let Some(t) = response.inner {
                        commands.push(Command::SetCursor(t.max(0.0)));
                    }
                }
            });
        (commands, rect)
    }
}

/// True when `run` traced a hinged lid's angle.
fn has_lid_angles(run: &Run) -> bool {
    run.trace
        .bags
        .iter()
        .any(|b| b.vents.iter().any(|v| !v.lid_angle_deg.is_empty()))
}

/// True when `run` traced a canopy's pull after touch-down.
fn has_canopy_pull(run: &Run) -> bool {
    run.trace
        .landing
        .as_ref()
        .is_some_and(|l| !l.canopy_force_n.is_empty())
}

/// The values at the time cursor, one line above the plots, after the button `switch`
/// (its label and hover text), if any; true when the button was clicked.
fn readout(ui: &mut Ui, run: &Run, t: f64, stale: bool, switch: Option<(String, &str)>) -> bool {
    let tr = &run.trace;
    let ts = &tr.time_s;
    let at = |ys: &[f64]| sample::at(ts, ys, t).unwrap_or(f64::NAN);
    let mut parts = vec![
        format!("t = {} ms", format_sig(t * 1e3, 4)),
        format!("h {}", Unit::M.format(at(&tr.height_m))),
        format!("v {}", Unit::MPS.format(at(&tr.velocity_mps))),
        format!("n {}", Unit::G.format(at(&tr.accel_g))),
    ];
    for b in &tr.bags {
        parts.push(format!(
            "{} {}",
            b.name,
            Unit::KPA.format(at(&b.gauge_pressure_pa))
        ));
    }
    for b in &tr.bags {
        for v in b.vents.iter().filter(|v| !v.lid_angle_deg.is_empty()) {
            parts.push(format!(
                "{}/{} {}",
                b.name,
                v.name,
                Unit::DEG.format(at(&v.lid_angle_deg))
            ));
        }
    }
    if let Some(l) = tr.landing.as_ref().filter(|l| !l.canopy_force_n.is_empty()) {
        parts.push(format!("canopy {}", Unit::N.format(at(&l.canopy_force_n))));
    }
    ui.horizontal_wrapped(|ui| {
        let clicked = switch.is_some_and(|(label, hover)| {
            ui.small_button(label).on_hover_text(hover).clicked()
        });
        if stale {
            ui.label(RichText::new("last valid run").color(crate::widgets::param::ERROR_COLOR).small());
        }
        ui.label(RichText::new(format!("Cursor  {}", parts.join("  ·  "))).monospace().small())
            .on_hover_text("Values at the time cursor. Click or drag in a plot to move it; the animation follows. Hover a curve for its value; box-zoom with the right mouse button, Ctrl+scroll to zoom, double-click to reset.\n\nMarkers: yellow dotted = a vent opened, cyan = a lid shut or reopened, white dashed = end of stroke, violet dashed = the canopy released. Red lines: limits (solid) and vent pressures.");
        clicked
    })
    .inner
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The labelled ticks of a plot `width_px` wide showing `0..t_end_ms`, as shown.
    fn labels(t_end_ms: f64, width_px: f64) -> Vec<String> {
        let base = f64::from(GRID_MIN_PX) * t_end_ms / width_px;
        let (marks, step) = time_grid(GridInput {
            bounds: (0.0, t_end_ms),
            base_step_size: base,
        });
        let ms_per_px = t_end_ms / width_px;
        // egui_plot draws a label when its step is at least 60 px wide.
        marks
            .into_iter()
            .filter(|m| m.step_size / ms_per_px >= 60.0)
            .map(|m| time_tick(m.value, tick_decimals(step)))
            .collect()
    }

    #[test]
    fn the_plots_open_on_the_stroke_of_a_run_that_creeps_on() {
        // The default design bottoms out slowly: its stroke is over in about 150 ms of 1.36 s.
        let run = airbag_core::simulate(&airbag_core::document::presets::default_design()).unwrap();
        let end = stroke_end_s(&run).unwrap();
        assert!(end > 0.14 && end < 0.25, "{end}");
        assert!(end > run.summary.peak_g_time_s);
        assert!(run_end_s(&run) > 5.0 * end);
        // A rigid-body landing slides on after its stroke.
        let level = airbag_core::document::presets::preset("tl-stream-level.ron")
            .unwrap()
            .unwrap();
        let run = airbag_core::simulate(&level).unwrap();
        assert!(stroke_end_s(&run).is_some_and(|t| t < 0.3));
        // The Lee box bounces to the end of its short run: the whole run is the stroke.
        let lee = airbag_core::document::presets::preset("lee-1991-box.ron")
            .unwrap()
            .unwrap();
        assert_eq!(stroke_end_s(&airbag_core::simulate(&lee).unwrap()), None);
    }

    #[test]
    fn only_runs_with_a_hinged_lid_have_lid_angles() {
        let mut d = airbag_core::document::presets::default_design();
        let run = airbag_core::simulate(&d).unwrap();
        assert!(!has_lid_angles(&run));
        assert!(columns(Curve::LidAngle, &run).is_empty());
        assert!(lid_angle_references(&d).is_empty());
        let flap = d.bags[0].vents[1].hinged_like(0.6, 0.8, 0.2, 30.0).unwrap();
        d.bags[0].vents[1] = flap;
        let run = airbag_core::simulate(&d).unwrap();
        assert!(has_lid_angles(&run));
        let cols = columns(Curve::LidAngle, &run);
        assert_eq!(cols.len(), 1);
        assert_eq!(
            cols[0].0,
            format!("{}/{}", d.bags[0].name, d.bags[0].vents[1].name())
        );
        assert_eq!(cols[0].1.len(), run.trace.time_s.len());
        // The proportional law is full open at its limit: one line, θ_max.
        let refs = lid_angle_references(&d);
        assert_eq!(refs.len(), 1);
        assert!((refs[0].1 - 30.0).abs() < 1e-9);
        // The curtain law uncovers a square orifice before a 90° limit: a dashed line too.
        if let Vent::Hinged {
            area_law,
            max_angle_deg,
            ..
        } = &mut d.bags[0].vents[1]
        {
            *area_law = airbag_core::physics::hinged_lid::LidAreaLaw::Curtain;
            *max_angle_deg = 90.0;
        }
        let refs = lid_angle_references(&d);
        assert_eq!(refs.len(), 2);
        assert!(refs[1].2 && refs[1].1 < 90.0, "{refs:?}");
    }

    #[test]
    fn only_runs_with_a_canopy_pull_have_its_plot() {
        let mut d = airbag_core::document::presets::preset("tl-stream-crosswind.ron")
            .unwrap()
            .unwrap();
        let run = airbag_core::simulate(&d).unwrap();
        assert!(!has_canopy_pull(&run));
        assert!(columns(Curve::CanopyPull, &run).is_empty());
        d.landing.as_mut().unwrap().canopy = Some(Default::default());
        let run = airbag_core::simulate(&d).unwrap();
        assert!(has_canopy_pull(&run));
        let cols = columns(Curve::CanopyPull, &run);
        assert_eq!(cols.len(), 1);
        assert_eq!(cols[0].1.len(), run.trace.time_s.len());
        assert!(cols[0].1.iter().any(|f| *f > 0.0));
        assert_eq!(unit_of(Curve::CanopyPull), Unit::N);
    }

    #[test]
    fn a_94_ms_stroke_gets_more_than_one_time_label() {
        // The 5000 kg TL Stream: a 94 ms stroke across a 530-pixel plot showed only "0".
        assert_eq!(labels(94.0, 530.0), ["0", "20", "40", "60", "80"]);
        // The default design's 1359 ms: 200 ms steps would be 78 px apart.
        assert_eq!(labels(1359.0, 530.0), ["0", "500", "1000"]);
    }

    #[test]
    fn short_strokes_get_decimals() {
        // Every label carries the labelled step's decimals.
        assert_eq!(labels(2.0, 530.0), ["0.0", "0.5", "1.0", "1.5", "2.0"]);
        assert_eq!(
            labels(0.6, 530.0),
            ["0.0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6"]
        );
        assert_eq!(
            labels(0.02, 530.0),
            ["0.000", "0.005", "0.010", "0.015", "0.020"]
        );
        assert_eq!(time_tick(-0.0001, 2), "0.00", "no -0");
    }

    #[test]
    fn time_steps_are_1_2_5_and_wide_enough() {
        for ms_per_px in [1e-6, 3e-4, 0.0177, 0.177, 0.5, 2.6, 41.0] {
            let step = time_step_ms(ms_per_px);
            assert!(
                step / ms_per_px >= TIME_LABEL_PX * (1.0 - 1e-9),
                "{ms_per_px}"
            );
            assert!(step / ms_per_px < 2.5 * TIME_LABEL_PX + 1e-9, "{ms_per_px}");
            let lead = step / 10f64.powf(step.log10().floor());
            assert!(
                [1.0, 2.0, 5.0].iter().any(|m| (lead - m).abs() < 1e-6),
                "{step}"
            );
        }
        assert!(
            time_grid(GridInput {
                bounds: (0.0, f64::INFINITY),
                base_step_size: 1.0
            })
            .0
            .is_empty()
        );
        assert!(
            time_grid(GridInput {
                bounds: (0.0, 1.0),
                base_step_size: 0.0
            })
            .0
            .is_empty()
        );
    }
}
