//! The results panel: summary values, the criteria in green or red, warnings, per-bag and
//! per-vent figures, events, and the list of pinned baselines.

use crate::state::Command;
use crate::state::baselines::Baseline;
use crate::widgets::param::ERROR_COLOR;
use crate::widgets::units::{Unit, format_sig};
use airbag_core::run::outputs::{self, Instance, Output, Owner};
use airbag_core::run::results::{EventKind, Summary, Trace};
use airbag_core::validation::reference::{self, RowReport, fmt_num};
use airbag_core::{Design, Run, SimError};
use egui::{Color32, Grid, RichText, Ui};

/// Colour of a passed check.
const PASS: Color32 = Color32::from_rgb(0x5c, 0xd6, 0x7a);

/// A name / value row whose value label is named by the name label for screen readers (and
/// for tests: the value is the node's accessible value).
fn row(ui: &mut Ui, name: &str, value: String, color: Option<Color32>, tooltip: &str) {
    let name_response = ui.label(name).on_hover_text(tooltip);
    let text = match color {
        Some(c) => RichText::new(&value).color(c).strong(),
        None => RichText::new(&value).strong(),
    };
    let value_response = ui
        .label(text)
        .on_hover_text(tooltip)
        .labelled_by(name_response.id);
    ui.ctx()
        .accesskit_node_builder(value_response.id, |node| node.set_value(value));
    ui.end_row();
}

/// A row of an output: the table's label as its name, its description as the tooltip.
fn output_row(ui: &mut Ui, o: &Output, value: String, color: Option<Color32>) {
    row(ui, o.label, value, color, o.description);
}

/// The value `v` of output `o` in its display unit with about `digits` significant digits; 0
/// when it is below the output's resolution (rounding noise of a zero).
fn shown(o: &Output, v: f64, digits: usize) -> String {
    Unit::of(o.unit).format_digits(o.shown(v), digits)
}

/// `value at time`, or the value alone when it shows as 0 (a zero has no time) or has no
/// time.
fn shown_at(o: &Output, v: f64, t: Option<f64>, digits: usize) -> String {
    match t {
        Some(t) if !o.is_zero(v) => format!("{} at {}", shown(o, v, digits), Unit::MS.format(t)),
        _ => shown(o, v, digits),
    }
}

/// The value of an output of the whole run and of its time, as [`shown_at`] writes them.
fn run_value(o: &'static Output, s: &Summary, digits: usize) -> String {
    let v = o.read(s).unwrap_or(f64::NAN);
    shown_at(o, v, o.at.and_then(|t| t.read(s)), digits)
}

/// A published value (or range, or closed form) for people.
fn published_text(r: &RowReport) -> String {
    let unit = &r.unit;
    match (r.published, r.published_high, r.closed_form) {
        (Some(v), _, true) => format!("{} {unit} (closed form)", fmt_num(v)),
        (Some(lo), Some(hi), _) => format!("{}–{} {unit}", fmt_num(lo), fmt_num(hi)),
        (Some(v), None, _) => format!("{} {unit}", fmt_num(v)),
        (None, ..) => "—".into(),
    }
}

/// When the run's design is a reference case's (a Table 2 set, the validation box, …): what
/// the source published beside our value, and where docs/validation.md explains the difference. Each
/// value's accessible name is `Published <quantity>`, its value the text shown.
fn published_ui(ui: &mut Ui, design: &Design, s: &airbag_core::Summary) {
    let Some(found) = reference::case_for_design(design) else {
        return;
    };
    let case = &found.case;
    ui.add_space(6.0);
    ui.strong(format!("Published: {}", case.name))
        .on_hover_text(format!("{}\n\n{}", case.source, case.notes));
    Grid::new("published_grid")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            for r in reference::compare_summary(case, design, s) {
                let here = r
                    .computed
                    .map_or("—".into(), |c| format!("{} {}", fmt_num(c), r.unit));
                let value = format!("{} · here {here}", published_text(&r));
                let tooltip = format!(
                    "{}: as published, and this run's value. Source: {}",
                    r.label, r.source
                );
                ui.label(RichText::new(&r.label).small())
                    .on_hover_text(&tooltip);
                let response = ui
                    .label(RichText::new(&value).strong())
                    .on_hover_text(&tooltip);
                ui.ctx().accesskit_node_builder(response.id, |node| {
                    node.set_label(format!("Published {}", r.label));
                    node.set_value(value);
                });
                ui.end_row();
            }
        });
    if !case.discussion.is_empty() {
        ui.label(
            RichText::new(format!("Why they differ: {}", case.discussion))
                .small()
                .weak(),
        );
    }
}

/// The landing summary of a rigid-body run: attitude extremes, strike, slide, tip-over, seat
/// loads and the canopy's pull, each coloured against its criterion when the design sets one.
fn landing_ui(ui: &mut Ui, design: &Design, s: &Summary, trace: &Trace) {
    let Some(l) = &s.landing else {
        return;
    };
    let k = &design.criteria;
    // The seats' DRI from the traced seat accelerations (empty without a trace).
    let dri = airbag_core::run::landing_watch::seat_dri(trace);
    let verdict = |ok: bool| Some(if ok { PASS } else { ERROR_COLOR });
    let value = |o: &Output| o.read(s).unwrap_or(f64::NAN);
    ui.add_space(6.0);
    ui.strong("Landing (rigid body)");
    Grid::new("landing_grid").num_columns(2).striped(true).show(ui, |ui| {
        output_row(ui, &outputs::MAX_PITCH, run_value(&outputs::MAX_PITCH, s, 3),
            k.max_pitch_deg.and_then(|m| verdict(value(&outputs::MAX_PITCH) <= m)),
        );
        output_row(ui, &outputs::MAX_ROLL, run_value(&outputs::MAX_ROLL, s, 3),
            k.max_roll_deg.and_then(|m| verdict(value(&outputs::MAX_ROLL) <= m)),
        );
        let strike = match &l.strike {
            Some(st) => format!("{} at {}", st.point, Unit::MS.format(st.time_s)),
            None => "none".into(),
        };
        output_row(ui, &outputs::STRIKE_TIME, strike,
            if k.allow_strike { None } else { verdict(l.strike.is_none()) },
        );
        let margin = shown(&outputs::TIP_MARGIN, value(&outputs::TIP_MARGIN), 4);
        let tip = if l.tipped_over {
            format!("TIPPED OVER (margin {margin})")
        } else {
            format!("no (margin {margin})")
        };
        row(
            ui,
            "Tip-over",
            tip,
            if k.allow_tip_over { None } else { verdict(!l.tipped_over) },
            &format!(
                "Tipped over: the CG passed outside the support polygon of the bags and airframe points and the body kept going. {}",
                outputs::TIP_MARGIN.description
            ),
        );
        output_row(ui, &outputs::SLIDE, format!(
                "{} (end speed {})",
                shown(&outputs::SLIDE, value(&outputs::SLIDE), 4),
                shown(&outputs::END_GROUND_SPEED, value(&outputs::END_GROUND_SPEED), 4)
            ),
            None,
        );
        output_row(ui, &outputs::SEAT_PEAK_G, run_value(&outputs::SEAT_PEAK_G, s, 4),
            k.max_seat_g.and_then(|m| verdict(value(&outputs::SEAT_PEAK_G) <= m)),
        );
        for seat in outputs::instances(&outputs::SEAT_PEAK, s) {
            let Owner::Seat(i) = seat.owner else { continue };
            let peak = seat.value(s, None).unwrap_or(f64::NAN);
            let dri_text = dri
                .get(i)
                .filter(|d| d.is_finite())
                .map_or(String::new(), |d| format!(", DRI {}", format_sig(*d, 3)));
            row(
                ui,
                &format!("Seat {}", seat.owner_name(s)),
                format!(
                    "{}{dri_text}",
                    shown_at(&outputs::SEAT_PEAK, peak, seat.at(s, None), 4)
                ),
                k.max_seat_g.and_then(|m| verdict(peak <= m)),
                &format!(
                    "{} The Dynamic Response Index is the spinal model of the crew-tolerance view, on the traced seat acceleration.",
                    outputs::SEAT_PEAK.description
                ),
            );
        }
        if l.canopy.is_some() {
            canopy_rows(ui, design, s);
        }
        output_row(ui, &outputs::LANDING_END_TIME, run_value(&outputs::LANDING_END_TIME, s, 4),
            None,
        );
    });
}

/// The canopy's rows of a rigid-body run with a canopy pull: its peak pull (and as a share of
/// the weight), the work it did on the body and when it was released.
fn canopy_rows(ui: &mut Ui, design: &Design, s: &Summary) {
    let peak = outputs::CANOPY_PEAK_FORCE.read(s).unwrap_or(f64::NAN);
    let weight = design.payload.mass_kg * design.environment.gravity_mps2;
    let share = peak / weight;
    let share = if share.is_finite() && !outputs::CANOPY_PEAK_FORCE.is_zero(peak) {
        format!(" ({} × the weight)", format_sig(share, 3))
    } else {
        String::new()
    };
    let at = outputs::CANOPY_PEAK_FORCE_TIME
        .read(s)
        .filter(|_| !outputs::CANOPY_PEAK_FORCE.is_zero(peak))
        .map_or(String::new(), |t| format!(" at {}", Unit::MS.format(t)));
    output_row(
        ui,
        &outputs::CANOPY_PEAK_FORCE,
        format!("{}{share}{at}", shown(&outputs::CANOPY_PEAK_FORCE, peak, 4)),
        None,
    );
    output_row(
        ui,
        &outputs::CANOPY_WORK,
        // In joules: the canopy's work is a small share of the landing's, either sign.
        Unit::si("J")
            .format(outputs::CANOPY_WORK.shown(outputs::CANOPY_WORK.read(s).unwrap_or(f64::NAN))),
        None,
    );
    output_row(
        ui,
        &outputs::CANOPY_RELEASED_TIME,
        outputs::CANOPY_RELEASED_TIME.read(s).map_or_else(
            || "not released".to_owned(),
            |t| format!("at {}", Unit::MS.format(t)),
        ),
        None,
    );
}

/// A hinged lid's widest angle and when, for people: `23.4° at 12.30 ms`; `None` for the
/// other vents.
fn lid_angle_text(s: &Summary, vent: &Instance) -> Option<String> {
    let angle = vent.value(s, None)?;
    Some(shown_at(
        &outputs::VENT_MAX_LID_ANGLE,
        angle,
        vent.at(s, None),
        3,
    ))
}

/// `(bag/vent, widest angle)` of every hinged lid in the run's summary, in bag and vent order.
fn lid_angles(s: &Summary) -> Vec<(String, String)> {
    outputs::instances(&outputs::VENT_MAX_LID_ANGLE, s)
        .iter()
        .filter_map(|v| lid_angle_text(s, v).map(|text| (v.owner_name(s), text)))
        .collect()
}

/// The per-bag and per-vent rows: each bag's peak and vented gas, each vent's opening, lid
/// closings and widest angle.
/// `chamber/vent` of vent `v` of chamber `c` (the run's order: the bags' main chambers, then
/// the inner bags).
fn chamber_vent_name(design: &Design, c: usize, v: usize) -> Option<String> {
    let n = design.bags.len();
    let (name, vents) = match design.bags.get(c) {
        Some(bag) => (&bag.name, &bag.vents),
        None => {
            let owner = design.inner_owners().nth(c - n)?;
            let inner = design.bags[owner].inner.as_ref()?;
            (&inner.name, &inner.vents)
        }
    };
    vents.get(v).map(|vent| format!("{name}/{}", vent.name()))
}

/// One row per link between chambers: when it opened, the net mass it passed from side A to
/// side B and its peak mass flow.
fn links_grid(ui: &mut Ui, design: &Design, s: &Summary) {
    for (k, l) in s.links.iter().enumerate() {
        let sides = design
            .links
            .get(k)
            .map_or(String::new(), |d| format!(" ({} – {})", d.a, d.b));
        let opened = match l.open_time_s {
            Some(t) if t > 0.0 => format!("opened {}", Unit::MS.format(t)),
            Some(_) => "open throughout".to_owned(),
            None => "never opened".to_owned(),
        };
        row(
            ui,
            &format!("link {}{sides}", l.name),
            format!(
                "{opened}, net {} from A to B, peak flow {}",
                Unit::si("kg").format(l.transferred_mass_kg),
                Unit::KGPS.format(l.peak_mass_flow_kgps)
            ),
            None,
            "What the link between two chambers did: when its diaphragm burst (or open from the start), the net gas mass it passed from side A to side B by the end of the run (negative: B to A) and its largest mass flow either way.",
        );
    }
}

fn bags_grid(ui: &mut Ui, s: &Summary) {
    let bag_of = |i: &Instance| match i.owner {
        Owner::Bag(b) | Owner::Vent(b, _) => b,
        _ => usize::MAX,
    };
    let vents = outputs::instances(&outputs::VENT_BURST_TIME, s);
    for peak in outputs::instances(&outputs::BAG_PEAK_PRESSURE, s) {
        let name = peak.owner_name(s);
        let o = peak.output;
        let p = peak.value(s, None).unwrap_or(f64::NAN);
        row(
            ui,
            &format!("{name} peak"),
            shown_at(o, p, peak.at(s, None), 4),
            None,
            o.description,
        );
        let vented = Instance {
            output: &outputs::BAG_VENTED,
            owner: peak.owner,
        };
        let initial = Instance {
            output: &outputs::BAG_INITIAL_GAS,
            owner: peak.owner,
        };
        let v = |i: &Instance| i.value(s, None).unwrap_or(f64::NAN);
        row(
            ui,
            &format!("{name} vented"),
            format!(
                "{} of {}",
                format_sig(outputs::BAG_VENTED.shown(v(&vented)), 3),
                shown(&outputs::BAG_INITIAL_GAS, v(&initial), 3)
            ),
            None,
            &format!(
                "{} Of: {}",
                outputs::BAG_VENTED.description,
                outputs::BAG_INITIAL_GAS.description
            ),
        );
        for burst in vents.iter().filter(|v| bag_of(v) == bag_of(&peak)) {
            let of = |o: &'static Output| {
                Instance {
                    output: o,
                    owner: burst.owner,
                }
                .value(s, None)
            };
            let opened = burst.value(s, None).map_or("never opened".to_owned(), |t| {
                format!("opened {}", Unit::MS.format(t))
            });
            let closings = of(&outputs::VENT_LID_CLOSINGS).unwrap_or(0.0);
            let mut lid = if closings > 0.0 {
                format!(
                    ", shut {closings}×, reopened {}×",
                    of(&outputs::VENT_LID_REOPENINGS).unwrap_or(0.0)
                )
            } else {
                String::new()
            };
            let angle = Instance {
                output: &outputs::VENT_MAX_LID_ANGLE,
                owner: burst.owner,
            };
            if let Some(text) = lid_angle_text(s, &angle) {
                lid.push_str(&format!(", max angle {text}"));
            }
            row(
                ui,
                &format!("  {}", burst.owner_name(s)),
                format!("{opened}{lid}"),
                None,
                &format!(
                    "{} {} {}",
                    outputs::VENT_BURST_TIME.description,
                    outputs::VENT_LID_CLOSINGS.description,
                    outputs::VENT_MAX_LID_ANGLE.description
                ),
            );
        }
    }
}

/// What the results panel shows.
pub struct ResultsInput<'a> {
    /// The run on screen and its design.
    pub current: Option<(&'a Design, &'a Run)>,
    /// True when that run is not of the design being edited.
    pub stale: bool,
    /// Why the latest run failed, if it did.
    pub error: Option<&'a SimError>,
    /// The number of validation problems of the edited design.
    pub problems: usize,
}

/// Shows the results; returns commands (pin, baseline edits, cursor moves).
pub fn ui(ui: &mut Ui, input: &ResultsInput<'_>, baselines: &mut [Baseline]) -> Vec<Command> {
    let mut commands = Vec::new();
    if input.problems > 0 {
        ui.colored_label(
            ERROR_COLOR,
            format!(
                "⚠ The design has {} problem(s); these are the results of the last valid run.",
                input.problems
            ),
        );
    }
    if let Some(e) = input.error {
        ui.colored_label(ERROR_COLOR, format!("⚠ The run failed: {e}"));
    }
    let Some((design, run)) = input.current else {
        ui.label("No run yet.");
        return commands;
    };
    let s = &run.summary;
    let verdict = if s.passes {
        RichText::new("✔ PASS: every criterion is met")
            .color(PASS)
            .strong()
    } else {
        RichText::new("✖ FAIL: see the red criteria")
            .color(ERROR_COLOR)
            .strong()
    };
    ui.horizontal(|ui| {
        ui.label(verdict);
        if input.stale {
            ui.label(RichText::new("(stale)").weak());
        }
    });
    ui.add_space(4.0);
    Grid::new("summary_grid").num_columns(2).striped(true).show(ui, |ui| {
        output_row(ui, &outputs::PEAK_G, run_value(&outputs::PEAK_G, s, 4), None);
        let bag = s.bags.get(s.peak_pressure_bag).map_or("", |b| b.name.as_str());
        let p = outputs::PEAK_PRESSURE.read(s).unwrap_or(f64::NAN);
        output_row(ui, &outputs::PEAK_PRESSURE, format!("{} ({bag})", shown(&outputs::PEAK_PRESSURE, p, 4)), None);
        output_row(ui, &outputs::WORK, run_value(&outputs::WORK, s, 4), None);
        output_row(ui, &outputs::WORK_RATIO, format!("{} (ideal {})", run_value(&outputs::WORK_RATIO, s, 3), run_value(&outputs::IDEAL_WORK, s, 4)), None);
        output_row(ui, &outputs::EFFICIENCY, run_value(&outputs::EFFICIENCY, s, 3), None);
        output_row(ui, &outputs::END_HEIGHT, run_value(&outputs::END_HEIGHT, s, 4), None);
        output_row(ui, &outputs::END_VELOCITY, run_value(&outputs::END_VELOCITY, s, 4), None);
        row(ui, "End reason", s.end_reason.describe().to_owned(), None, "The workbench's definition of the end of the stroke (the paper gives none): the payload stops (v = 0), reaches the bottom-out height, or the time limit is reached.");
        output_row(ui, &outputs::END_TIME, run_value(&outputs::END_TIME, s, 4), None);
        let threshold = outputs::G_THRESHOLD.read(s).unwrap_or(f64::NAN);
        row(ui, &format!("Time above {}", shown(&outputs::G_THRESHOLD, threshold, 3)), run_value(&outputs::TIME_ABOVE_THRESHOLD, s, 4), None, outputs::TIME_ABOVE_THRESHOLD.description);
        if outputs::REBOUND_SPEED.read(s).is_some() {
            output_row(ui, &outputs::REBOUND_SPEED, run_value(&outputs::REBOUND_SPEED, s, 4), None);
        }
        if s.lid_reopenings > 0 {
            output_row(ui, &outputs::LID_REOPENINGS, format!("{} (oscillation)", s.lid_reopenings), Some(ERROR_COLOR));
        }
        for (name, text) in lid_angles(s) {
            let o = &outputs::VENT_MAX_LID_ANGLE;
            row(ui, &format!("{} {name}", o.label), text, None, o.description);
        }
    });
    landing_ui(ui, design, s, &run.trace);
    published_ui(ui, design, s);
    ui.add_space(6.0);
    ui.strong("Criteria");
    Grid::new("checks_grid").num_columns(2).striped(true).show(ui, |ui| {
        for c in &s.checks {
            let color = if c.passed { PASS } else { ERROR_COLOR };
            let mark = if c.passed { "✔" } else { "✖" };
            let op = if c.key == "min_g" { "≥" } else { "≤" };
            row(
                ui,
                &format!("{mark} {}", c.label),
                format!("{} {op} {} {}", format_sig(c.value, 4), format_sig(c.limit, 4), c.unit),
                Some(color),
                &format!("Criterion {}: the run's value against its limit (set in the editor's Criteria group).", c.key),
            );
        }
    });
    if s.checks.is_empty() {
        ui.label(RichText::new("No criteria set.").weak());
    }
    for w in &s.warnings {
        ui.colored_label(Color32::from_rgb(0xff, 0xc0, 0x40), format!("⚠ {w}"));
    }
    egui::CollapsingHeader::new("Bags and vents")
        .default_open(false)
        .show(ui, |ui| {
            Grid::new("bags_grid")
                .num_columns(2)
                .striped(true)
                .show(ui, |ui| {
                    bags_grid(ui, s);
                    links_grid(ui, design, s);
                });
            let e = |o: &Output| o.read(s).unwrap_or(f64::NAN);
            ui.label(
                RichText::new(format!(
                    "Energy: W {:.0} J · payload ΔKE+ΔPE {:.0} J · gas-side work {:.0} J",
                    e(&outputs::ENERGY_WORK),
                    e(&outputs::ENERGY_PAYLOAD),
                    e(&outputs::ENERGY_GAS)
                ))
                .small()
                .weak(),
            )
            .on_hover_text(format!(
                "{}\n\n{}\n\n{}",
                outputs::ENERGY_WORK.description,
                outputs::ENERGY_PAYLOAD.description,
                outputs::ENERGY_GAS.description
            ));
        });
    egui::CollapsingHeader::new(format!("Events ({})", run.events.len()))
        .default_open(false)
        .show(ui, |ui| {
            for e in &run.events {
                let who = match (e.bag, e.vent) {
                    (Some(b), Some(v)) => chamber_vent_name(design, b, v).unwrap_or_default(),
                    _ => String::new(),
                };
                let what = match &e.kind {
                    EventKind::VentOpened => format!("{who} opened"),
                    EventKind::LinkOpened => format!(
                        "link {} opened",
                        e.vent
                            .and_then(|k| design.links.get(k))
                            .map_or("", |l| l.name.as_str())
                    ),
                    EventKind::LidClosed => format!("{who} lid shut"),
                    EventKind::LidReopened => format!("{who} lid reopened"),
                    EventKind::EndOfStroke(r) => format!("end of stroke: {}", r.describe()),
                    EventKind::EndOfRebound => "end of rebound".to_owned(),
                    EventKind::Strike(k) => format!(
                        "{} strikes the ground",
                        design
                            .landing
                            .as_ref()
                            .and_then(|l| l.points.get(*k))
                            .map_or("an airframe point", |p| p.name.as_str())
                    ),
                    EventKind::EndOfLanding => "end of landing".to_owned(),
                    EventKind::CanopyReleased => "canopy released".to_owned(),
                };
                if ui
                    .link(format!("{} ms  {what}", format_sig(e.t * 1e3, 4)))
                    .on_hover_text("Move the time cursor here")
                    .clicked()
                {
                    commands.push(Command::SetCursor(e.t));
                }
            }
        });
    ui.add_space(6.0);
    ui.separator();
    ui.horizontal(|ui| {
        ui.strong(format!("Baselines ({})", baselines.len()));
        if ui.button("📌 Pin as baseline").on_hover_text("Keep this run on the plots (dashed) to compare the next changes against it (Ctrl+B).").clicked() {
            commands.push(Command::PinBaseline);
        }
        if !baselines.is_empty() && ui.small_button("Clear").on_hover_text("Remove every baseline").clicked() {
            commands.push(Command::ClearBaselines);
        }
    });
    for (i, b) in baselines.iter_mut().enumerate() {
        ui.push_id(("baseline_row", i), |ui| {
            ui.horizontal(|ui| {
                ui.checkbox(&mut b.visible, "")
                    .accessible_name(format!("Show baseline {}", i + 1))
                    .on_hover_text("Show on the plots");
                let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 4.0), egui::Sense::hover());
                ui.painter().rect_filled(rect, 1.0, b.color());
                ui.add(egui::TextEdit::singleline(&mut b.name).desired_width(110.0))
                    .accessible_name(format!("Baseline {} name", i + 1));
                ui.label(
                    RichText::new(format!("{} g", format_sig(b.run.summary.peak_g, 3))).small(),
                );
                if ui
                    .small_button("↺")
                    .on_hover_text("Make this baseline's design the current design (undoable)")
                    .clicked()
                {
                    commands.push(Command::RestoreBaseline(i));
                }
                if ui
                    .small_button("✖")
                    .on_hover_text("Remove this baseline")
                    .clicked()
                {
                    commands.push(Command::RemoveBaseline(i));
                }
            });
        });
    }
    commands
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::run::results::{BagSummary, VentSummary};

    #[test]
    fn only_hinged_lids_get_a_max_angle_row() {
        let flap = VentSummary {
            name: "flap".into(),
            max_lid_angle_deg: Some(23.45),
            max_lid_angle_time_s: Some(0.0123),
            ..VentSummary::default()
        };
        let fixed = VentSummary {
            name: "burst".into(),
            ..VentSummary::default()
        };
        let mut s = airbag_core::simulate(&airbag_core::Design::default())
            .unwrap()
            .summary;
        s.bags = vec![BagSummary {
            name: "main".into(),
            vents: vec![fixed, flap],
            ..BagSummary::default()
        }];
        assert_eq!(
            lid_angles(&s),
            [("main/flap".to_owned(), "23.4° at 12.30 ms".to_owned())]
        );
    }

    #[test]
    fn rounding_noise_shows_as_zero_without_a_time() {
        // Seen in the window: "Max roll 7.64e-18° at 1635 ms".
        assert_eq!(shown_at(&outputs::MAX_ROLL, 7.64e-18, Some(1.635), 3), "0°");
        assert_eq!(
            shown_at(&outputs::MAX_ROLL, 2.5, Some(1.635), 3),
            "2.50° at 1635 ms"
        );
        assert_eq!(shown(&outputs::STROKE, 2.220e-16, 4), "0 m");
    }
}
