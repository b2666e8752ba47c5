//! The results panel: summary values, the criteria in green or red, warnings, per-bag and
//! per-vent figures, events, and the list of pinned baselines.

use crate::state::Command;
use crate::state::baselines::Baseline;
use crate::widgets::param::ERROR_COLOR;
use crate::widgets::units::{Unit, format_sig};
use airbag_core::run::results::{CanopySummary, EventKind};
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
/// the source published beside our value, and where the README explains the difference. Each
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
fn landing_ui(
    ui: &mut Ui,
    design: &Design,
    l: &airbag_core::run::results::LandingSummary,
    trace: &airbag_core::run::results::Trace,
) {
    let k = &design.criteria;
    // The seats' DRI from the traced seat accelerations (empty without a trace).
    let dri = airbag_core::run::landing_watch::seat_dri(trace);
    let verdict = |ok: bool| Some(if ok { PASS } else { ERROR_COLOR });
    let ms = |t: f64| format!("{} ms", format_sig(t * 1e3, 4));
    ui.add_space(6.0);
    ui.strong("Landing (rigid body)");
    Grid::new("landing_grid").num_columns(2).striped(true).show(ui, |ui| {
        row(
            ui,
            "Max pitch",
            format!("{}° at {}", format_sig(l.max_pitch_deg, 3), ms(l.max_pitch_time_s)),
            k.max_pitch_deg.and_then(|m| verdict(l.max_pitch_deg <= m)),
            "The largest pitch from level, nose up or down, over the stroke and the settling time.",
        );
        row(
            ui,
            "Max roll",
            format!("{}° at {}", format_sig(l.max_roll_deg, 3), ms(l.max_roll_time_s)),
            k.max_roll_deg.and_then(|m| verdict(l.max_roll_deg <= m)),
            "The largest roll (bank) from level, either wing down.",
        );
        let strike = match &l.strike {
            Some(st) => format!("{} at {}", st.point, ms(st.time_s)),
            None => "none".into(),
        };
        row(
            ui,
            "Airframe strike",
            strike,
            if k.allow_strike { None } else { verdict(l.strike.is_none()) },
            "The first airframe point (propeller tip, tail, wing tip …) to touch the ground, and when.",
        );
        let tip = if l.tipped_over {
            format!("TIPPED OVER (margin {})", Unit::M.format(l.tip_margin_m))
        } else {
            format!("no (margin {})", Unit::M.format(l.tip_margin_m))
        };
        row(
            ui,
            "Tip-over",
            tip,
            if k.allow_tip_over { None } else { verdict(!l.tipped_over) },
            "Tipped over: the CG passed outside the support polygon of the bags and airframe points and the body kept going. The margin is the smallest distance of the CG's ground projection inside that polygon (negative: it went outside).",
        );
        row(
            ui,
            "Slide",
            format!(
                "{} (end speed {})",
                Unit::M.format(l.slide_m),
                Unit::MPS.format(l.end_ground_speed_mps)
            ),
            None,
            "How far the CG travelled over the ground from touch-down to the end of the landing, and its speed then.",
        );
        row(
            ui,
            "Seat peak",
            format!("{} g", format_sig(l.seat_peak_g, 4)),
            k.max_seat_g.and_then(|m| verdict(l.seat_peak_g <= m)),
            "The largest peak acceleration over the crew seats, along the seat's spine axis (the CG's peak when there is no seat).",
        );
        for (i, seat) in l.seats.iter().enumerate() {
            let dri_text = dri
                .get(i)
                .filter(|d| d.is_finite())
                .map_or(String::new(), |d| format!(", DRI {}", format_sig(*d, 3)));
            row(
                ui,
                &format!("Seat {}", seat.name),
                format!(
                    "{} g at {}{dri_text}",
                    format_sig(seat.peak_g, 4),
                    ms(seat.peak_time_s)
                ),
                k.max_seat_g.and_then(|m| verdict(seat.peak_g <= m)),
                "This seat's peak acceleration along its spine axis, and its Dynamic Response Index (the spinal model of the crew-tolerance view, on the traced seat acceleration).",
            );
        }
        if let Some(c) = &l.canopy {
            canopy_rows(ui, design, c);
        }
        row(
            ui,
            "Landing end",
            ms(l.landing_end_time_s),
            None,
            "End of the landing: the stroke's end plus the settling time, or the tip-over.",
        );
    });
}

/// The canopy's rows of a rigid-body run with a canopy pull: its peak pull (and as a share of
/// the weight), the work it did on the body and when it was released.
fn canopy_rows(ui: &mut Ui, design: &Design, c: &CanopySummary) {
    let ms = |t: f64| format!("{} ms", format_sig(t * 1e3, 4));
    let weight = design.payload.mass_kg * design.environment.gravity_mps2;
    let share = c.peak_force_n / weight;
    let share = if share.is_finite() {
        format!(" ({} × the weight)", format_sig(share, 3))
    } else {
        String::new()
    };
    row(
        ui,
        "Canopy peak pull",
        format!(
            "{}{share} at {}",
            Unit::N.format(c.peak_force_n),
            ms(c.peak_force_time_s)
        ),
        None,
        "The largest horizontal pull of the rescue canopy at the risers after touch-down, and when (the Canopy pull plot shows it over time).",
    );
    row(
        ui,
        "Canopy work",
        format!("{} J", format_sig(c.work_j, 4)),
        None,
        "Work the canopy's pull did on the body over the landing: positive when it dragged the body along, negative when it held back a body sliding faster than the wind.",
    );
    row(
        ui,
        "Canopy release",
        c.released_time_s
            .map_or_else(|| "not released".to_owned(), |t| format!("at {}", ms(t))),
        None,
        "When the riser release cut the canopy away; not released: none set, or set after the end of the landing.",
    );
}

/// A hinged lid's widest angle and when, for people: `23.4° at 12.30 ms`; `None` for the
/// other vents.
fn lid_angle_text(v: &airbag_core::run::results::VentSummary) -> Option<String> {
    let angle = v.max_lid_angle_deg?;
    Some(match v.max_lid_angle_time_s {
        Some(t) => format!("{}° at {} ms", format_sig(angle, 3), format_sig(t * 1e3, 4)),
        None => format!("{}°", format_sig(angle, 3)),
    })
}

/// `(bag/vent, widest angle)` of every hinged lid in the bags' summaries, in bag and vent order.
fn lid_angles(bags: &[airbag_core::run::results::BagSummary]) -> Vec<(String, String)> {
    bags.iter()
        .flat_map(|b| {
            b.vents.iter().filter_map(move |v| {
                lid_angle_text(v).map(|text| (format!("{}/{}", b.name, v.name), text))
            })
        })
        .collect()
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
        row(ui, "Peak deceleration", format!("{} g at {} ms", format_sig(s.peak_g, 4), format_sig(s.peak_g_time_s * 1e3, 4)), None, "n_max: the largest upward acceleration of the payload, in g. What the occupants feel.");
        let bag = s.bags.get(s.peak_pressure_bag).map_or("", |b| b.name.as_str());
        row(ui, "Peak pressure", format!("{} ({bag})", Unit::KPA.format(s.peak_pressure_pa)), None, "The largest gauge pressure in any bag, and which bag.");
        row(ui, "Work W", Unit::KJ.format(s.work_j), None, "W: the work the airbags did on the payload over the stroke.");
        row(ui, "W / ideal absorber", format!("{} (ideal {})", format_sig(s.work_ratio, 3), Unit::KJ.format(s.ideal_work_j)), None, "W relative to an ideal absorber holding exactly the g limit over the same stroke: W_ideal = m·g·n_limit·(h0 − h_end) (section 2.4, W_TMAX).");
        row(ui, "Efficiency", format_sig(s.efficiency, 3), None, "W / (m·g·n_max·stroke): how square the deceleration pulse is against its own peak.");
        row(ui, "End height s_end", Unit::M.format(s.end_height_m), None, "Payload height when the stroke ended.");
        row(ui, "End velocity v_end", Unit::MPS.format(s.end_velocity_mps), None, "Payload velocity when the stroke ended (negative is still falling).");
        row(ui, "End reason", s.end_reason.describe().to_owned(), None, "The workbench's definition of the end of the stroke (the paper gives none, NOTES.md note 7): the payload stops (v = 0), reaches the bottom-out height, or the time limit is reached.");
        row(ui, "End time", format!("{} ms", format_sig(s.end_time_s * 1e3, 4)), None, "When the stroke ended.");
        row(ui, &format!("Time above {} g", format_sig(s.g_threshold, 3)), format!("{} ms", format_sig(s.time_above_threshold_s * 1e3, 4)), None, "Time the deceleration spent above the g threshold during the stroke.");
        if let Some(r) = s.rebound_speed_mps {
            row(ui, "Rebound speed", Unit::MPS.format(r), None, "The largest upward speed after the stop.");
        }
        if s.lid_reopenings > 0 {
            row(ui, "Lid reopenings", format!("{} (oscillation)", s.lid_reopenings), Some(ERROR_COLOR), "A lid shut and reopened while the bag still stroked (section 1.12).");
        }
        for (name, text) in lid_angles(&s.bags) {
            row(ui, &format!("Max lid angle {name}"), text, None, "A hinged lid's widest opening angle over the run, and when (its limit θ_max is a stop).");
        }
    });
    if let Some(l) = &s.landing {
        landing_ui(ui, design, l, &run.trace);
    }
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
                    for b in &s.bags {
                        row(
                            ui,
                            &format!("{} peak", b.name),
                            format!(
                                "{} at {} ms",
                                Unit::KPA.format(b.peak_pressure_pa),
                                format_sig(b.peak_pressure_time_s * 1e3, 4)
                            ),
                            None,
                            "The bag's peak gauge pressure.",
                        );
                        row(
                            ui,
                            &format!("{} vented", b.name),
                            format!(
                                "{} of {} kg",
                                format_sig(b.vented_mass_kg, 3),
                                format_sig(b.initial_gas_mass_kg, 3)
                            ),
                            None,
                            "Gas mass vented by the end of the run, of the mass at touch-down.",
                        );
                        for v in &b.vents {
                            let burst = v.burst_time_s.map_or("never opened".to_owned(), |t| {
                                format!("opened {} ms", format_sig(t * 1e3, 4))
                            });
                            let mut lid = if v.lid_closings > 0 {
                                format!(
                                    ", shut {}×, reopened {}×",
                                    v.lid_closings, v.lid_reopenings
                                )
                            } else {
                                String::new()
                            };
                            if let Some(text) = lid_angle_text(v) {
                                lid.push_str(&format!(", max angle {text}"));
                            }
                            row(
                                ui,
                                &format!("  {}/{}", b.name, v.name),
                                format!("{burst}{lid}"),
                                None,
                                "When the vent burst open, how often a lid shut and reopened, and a hinged lid's widest angle.",
                            );
                        }
                    }
                });
            let e = &s.energy;
            ui.label(
                RichText::new(format!(
                    "Energy: W {:.0} J · payload ΔKE+ΔPE {:.0} J · gas-side work {:.0} J",
                    e.work_j, e.payload_energy_lost_j, e.gas_work_j
                ))
                .small()
                .weak(),
            );
        });
    egui::CollapsingHeader::new(format!("Events ({})", run.events.len()))
        .default_open(false)
        .show(ui, |ui| {
            for e in &run.events {
                let who = match (e.bag, e.vent) {
                    (Some(b), Some(v)) => design
                        .bags
                        .get(b)
                        .and_then(|bag| {
                            bag.vents
                                .get(v)
                                .map(|vent| format!("{}/{}", bag.name, vent.name()))
                        })
                        .unwrap_or_default(),
                    _ => String::new(),
                };
                let what = match &e.kind {
                    EventKind::VentOpened => format!("{who} opened"),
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
        let bags = [BagSummary {
            name: "main".into(),
            vents: vec![fixed, flap],
            ..BagSummary::default()
        }];
        assert_eq!(
            lid_angles(&bags),
            [("main/flap".to_owned(), "23.4° at 12.30 ms".to_owned())]
        );
    }
}
