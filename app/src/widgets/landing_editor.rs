//! The editor's "Landing attitude and wind" section: the rigid-body landing model on or off,
//! the top view of the bags under the airframe, the touch-down state, inertia, ground and
//! model rows from the parameter table, each bag's mount, the seats and airframe points, the
//! rescue canopy still pulling after touch-down, and moving the CG.

use crate::widgets::param::{ERROR_COLOR, entry_row};
use crate::widgets::top_view::{MoveMount, TopView};
use crate::widgets::units::format_sig;
use airbag_core::document::catalog::{self, Scope};
use airbag_core::document::landing_section::{BodyPoint, CanopyPull, Landing, Mount, bag_width};
use airbag_core::{Design, Problems};
use egui::{CollapsingHeader, Grid, RichText, Ui};

/// Tooltips of the section's non-numeric controls.
mod tip {
    pub const RIGID: &str = "Rigid-body landing: the aircraft as a rigid body with pitch, roll and yaw, each bag at its own place under it, touching down with drift and attitude, friction on the ground. Off: the paper's vertical model, a payload falling straight down. Switching on starts from a generic layout (bags side by side under the CG, inertia of a 6 × 9 × 1.5 m box): edit it to your aircraft.";
    pub const MOVE_CG: &str = "Move the centre of gravity by this much in the body frame (x forward, y left, z up): every mount, seat and airframe point is shifted by the opposite, since they are measured from the CG. The moments of inertia stay as entered (they are about the CG: adjust them if the mass moved).";
    pub const SEATS: &str = "Crew seats (body frame, from the CG): the acceleration along each seat's spine (body z) axis is reported with its peak and DRI, and checked against the seat g limit.";
    pub const POINTS: &str = "Airframe points that must stay off the ground (propeller tip, tail, wing tips), body frame from the CG. Touching the ground is a strike; afterwards the point bears on the ground as a stiff contact.";
    pub const ALLOW_STRIKE: &str =
        "Let an airframe point touch the ground without failing the design (it is still reported).";
    pub const ALLOW_TIP: &str =
        "Let the body tip over without failing the design (it is still reported).";
    pub const CANOPY: &str = "The rescue canopy still inflated after touch-down: it drags the aircraft by its risers with the quasi-steady drag of the ground wind relative to the riser attachment, ½·ρ·C_D·S·φ·|w − v|·(w − v), horizontal only, until it collapses (φ = exp(−t/τ)) or a riser release cuts it away. Off: the canopy is gone at the first touch, as in the vertical model. Switched on at the rescue section's default canopy (C_D·S 196 m²), the drift's wind, risers 0.6 m above the CG, τ = 3 s, no release (assumptions: edit them to your rescue system).";
    pub const CANOPY_FIGURES: &str = "Derived (read only): the pull of the fully inflated canopy on a body at rest in the ground wind, ½·ρ·C_D·S·w² (ρ from the design's ambient, w the ground wind: the drift speed unless given), in N and as a share of the aircraft's weight m·g. The run's pull is smaller as the body moves with the wind and the canopy collapses.";
}

/// A change to the lists, applied after the rows are drawn.
enum ListEdit {
    AddSeat,
    RemoveSeat(usize),
    AddPoint,
    RemovePoint(usize),
    MoveCg([f64; 3]),
    /// Adds the canopy pull (at [`CanopyPull::default`]) or removes it.
    Canopy(bool),
}

/// The section's state that is not part of the design: the top view's drag and the pending
/// CG shift.
#[derive(Clone, Debug, Default)]
pub struct LandingEditor {
    top: TopView,
    cg_shift: [f64; 3],
}

/// Shifts every mount, seat and airframe point of `l` by `−d`: the CG (the body frame's
/// origin) moves by `d`.
pub fn move_cg(l: &mut Landing, d: [f64; 3]) {
    for m in &mut l.mounts {
        m.x_m -= d[0];
        m.y_m -= d[1];
        m.z_m -= d[2];
    }
    for p in l.seats.iter_mut().chain(&mut l.points) {
        p.x_m -= d[0];
        p.y_m -= d[1];
        p.z_m -= d[2];
    }
}

/// Keeps the landing section's mounts in step with the bags after an edit: a renamed bag's
/// mount follows its name, a removed bag's mount goes, a new bag gets a mount beside the
/// others. `before` are the bag names before the edit.
pub fn sync_mounts(design: &mut Design, before: &[String]) {
    let after: Vec<String> = design.bags.iter().map(|b| b.name.clone()).collect();
    let widths: Vec<f64> = design.bags.iter().map(|b| bag_width(&b.shape)).collect();
    let Some(l) = &mut design.landing else {
        return;
    };
    if before.len() == after.len() {
        for (old, new) in before.iter().zip(&after) {
            if old != new
                && !after.contains(old)
                && let Some(m) = l.mounts.iter_mut().find(|m| &m.bag == old)
            {
                m.bag.clone_from(new);
            }
        }
    }
    l.mounts.retain(|m| after.contains(&m.bag));
    for (name, w) in after.iter().zip(&widths) {
        if l.mount(name).is_none() {
            let left = l
                .mounts
                .iter()
                .map(|m| m.y_m)
                .fold(f64::NEG_INFINITY, f64::max);
            let y = if left.is_finite() { left + w } else { 0.0 };
            l.mounts.push(Mount {
                bag: name.clone(),
                y_m: y,
                ..Mount::default()
            });
        }
    }
}

/// Rows of the global entries under `prefix` that `design` has.
fn rows(ui: &mut Ui, id: &str, prefix: &str, design: &mut Design, problems: Option<&Problems>) {
    Grid::new(id)
        .num_columns(3)
        .spacing([8.0, 4.0])
        .show(ui, |ui| {
            for e in catalog::of_scope(Scope::Global, prefix) {
                if let Some(slot) = e.design_slot(design) {
                    entry_row(ui, e, e.field, &e.info().name, slot, problems);
                }
            }
        });
}

/// A list of named body points with x, y, z fields and a remove button each.
fn point_list(
    ui: &mut Ui,
    list: &str,
    points: &mut [BodyPoint],
    problems: Option<&Problems>,
    remove: impl Fn(usize) -> ListEdit,
    edits: &mut Vec<ListEdit>,
) {
    Grid::new(("points", list))
        .num_columns(5)
        .spacing([6.0, 4.0])
        .show(ui, |ui| {
            for (i, p) in points.iter_mut().enumerate() {
                ui.add(egui::TextEdit::singleline(&mut p.name).desired_width(110.0))
                    .accessible_name(format!("{list} {} name", i + 1));
                for (axis, v) in [("x", &mut p.x_m), ("y", &mut p.y_m), ("z", &mut p.z_m)] {
                    ui.add(
                        egui::DragValue::new(v)
                            .speed(0.01)
                            .prefix(format!("{axis} "))
                            .suffix(" m")
                            .max_decimals(3),
                    )
                    .accessible_name(format!("{list} {}: {axis}", i + 1));
                }
                if ui.small_button("🗑").on_hover_text("Remove").clicked() {
                    edits.push(remove(i));
                }
                ui.end_row();
                let path = format!("landing.{}[{i}]", list.to_lowercase());
                if let Some(pr) = problems.and_then(|pr| {
                    pr.0.iter()
                        .find(|x| x.path.starts_with(&format!("{path}.")))
                }) {
                    ui.label("");
                    ui.colored_label(ERROR_COLOR, format!("⚠ {}: {}", pr.path, pr.message));
                    ui.end_row();
                }
            }
        });
}

impl LandingEditor {
    /// Shows the section for `design`, with `problems` next to their fields.
    pub fn ui(&mut self, ui: &mut Ui, design: &mut Design, problems: Option<&Problems>) {
        let Self { top, cg_shift } = self;
        let mut on = design.landing.is_some();
        if ui
            .checkbox(&mut on, "Rigid-body landing")
            .on_hover_text(tip::RIGID)
            .changed()
        {
            design.landing = on.then(|| Landing::for_design(design));
        }
        if design.landing.is_none() {
            ui.label(
                RichText::new("The vertical model: a payload falling straight down.")
                    .weak()
                    .small(),
            );
            return;
        }
        let invalid = problems.is_some_and(|p| p.0.iter().any(|x| x.path.starts_with("landing")));
        if invalid {
            ui.colored_label(
                ERROR_COLOR,
                "⚠ The landing section has problems (listed above).",
            );
        }
        ui.label(RichText::new("Top view (drag a bag to move it)").small());
        if let Some(MoveMount { index, x_m, y_m }) = top.ui(ui, design)
            && let Some(m) = design
                .landing
                .as_mut()
                .and_then(|l| l.mounts.get_mut(index))
        {
            m.x_m = x_m;
            m.y_m = y_m;
        }
        CollapsingHeader::new("Touch-down: drift and attitude")
            .default_open(true)
            .show(ui, |ui| {
                rows(
                    ui,
                    "landing_touchdown",
                    "landing.touchdown.",
                    design,
                    problems,
                );
            });
        CollapsingHeader::new("Bag mounts")
            .default_open(false)
            .show(ui, |ui| mounts_ui(ui, design, problems));
        let mut edits = Vec::new();
        CollapsingHeader::new("Body: inertia about the CG")
            .default_open(false)
            .show(ui, |ui| {
                rows(ui, "landing_body", "landing.body.", design, problems);
                if let Some(p) = problems.and_then(|p| p.at("landing.body")) {
                    ui.colored_label(ERROR_COLOR, format!("⚠ {}", p.message));
                }
                ui.horizontal(|ui| {
                    ui.label("Move CG").on_hover_text(tip::MOVE_CG);
                    for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
                        ui.add(
                            egui::DragValue::new(&mut cg_shift[k])
                                .speed(0.01)
                                .prefix(format!("Δ{axis} "))
                                .suffix(" m")
                                .max_decimals(3),
                        )
                        .accessible_name(format!("Move CG {axis}"))
                        .on_hover_text(tip::MOVE_CG);
                    }
                    if ui
                        .add_enabled(
                            cg_shift.iter().any(|v| *v != 0.0),
                            egui::Button::new("Apply"),
                        )
                        .on_hover_text(tip::MOVE_CG)
                        .clicked()
                    {
                        edits.push(ListEdit::MoveCg(*cg_shift));
                        *cg_shift = [0.0; 3];
                    }
                });
            });
        CollapsingHeader::new("Ground")
            .default_open(false)
            .show(ui, |ui| {
                rows(ui, "landing_ground", "landing.ground.", design, problems);
            });
        let Some(l) = design.landing.as_mut() else {
            return;
        };
        CollapsingHeader::new(format!("Seats ({})", l.seats.len()))
            .id_salt("landing_seats")
            .default_open(false)
            .show(ui, |ui| {
                ui.label(RichText::new(tip::SEATS).small().weak());
                point_list(
                    ui,
                    "Seat",
                    &mut l.seats,
                    problems,
                    ListEdit::RemoveSeat,
                    &mut edits,
                );
                if ui.button("➕ Seat").clicked() {
                    edits.push(ListEdit::AddSeat);
                }
            });
        CollapsingHeader::new(format!("Airframe points ({})", l.points.len()))
            .id_salt("landing_points")
            .default_open(false)
            .show(ui, |ui| {
                ui.label(RichText::new(tip::POINTS).small().weak());
                point_list(
                    ui,
                    "Point",
                    &mut l.points,
                    problems,
                    ListEdit::RemovePoint,
                    &mut edits,
                );
                if ui.button("➕ Airframe point").clicked() {
                    edits.push(ListEdit::AddPoint);
                }
            });
        let pulling = design.landing.as_ref().is_some_and(|l| l.canopy.is_some());
        CollapsingHeader::new(if pulling {
            "Canopy after touch-down (pulling)"
        } else {
            "Canopy after touch-down"
        })
        .id_salt("landing_canopy")
        .default_open(false)
        .show(ui, |ui| canopy_ui(ui, design, problems, &mut edits));
        CollapsingHeader::new("Model and verdicts")
            .default_open(false)
            .show(ui, |ui| {
                Grid::new("landing_model")
                    .num_columns(3)
                    .spacing([8.0, 4.0])
                    .show(ui, |ui| {
                        for e in [&catalog::STRIPS, &catalog::SETTLE_TIME] {
                            if let Some(slot) = e.design_slot(design) {
                                entry_row(ui, e, e.field, &e.info().name, slot, problems);
                            }
                        }
                    });
                let k = &mut design.criteria;
                ui.checkbox(&mut k.allow_strike, "Allow an airframe strike")
                    .on_hover_text(tip::ALLOW_STRIKE);
                ui.checkbox(&mut k.allow_tip_over, "Allow a tip-over")
                    .on_hover_text(tip::ALLOW_TIP);
            });
        if let Some(l) = design.landing.as_mut() {
            for e in edits {
                apply(l, e);
            }
        }
    }
}

/// The canopy pull after touch-down: a box that adds or removes it (applied after the rows,
/// through `edits`), its rows from the parameter table and its derived full pull.
fn canopy_ui(
    ui: &mut Ui,
    design: &mut Design,
    problems: Option<&Problems>,
    edits: &mut Vec<ListEdit>,
) {
    let mut on = design.landing.as_ref().is_some_and(|l| l.canopy.is_some());
    if ui
        .checkbox(&mut on, "Canopy pulls after touch-down")
        .on_hover_text(tip::CANOPY)
        .changed()
    {
        edits.push(ListEdit::Canopy(on));
    }
    if !on {
        ui.label(
            RichText::new("The canopy is gone at the first touch (collapsed or released).")
                .weak()
                .small(),
        );
        return;
    }
    rows(
        ui,
        "landing_canopy_rows",
        "landing.canopy.",
        design,
        problems,
    );
    if let Some(text) = canopy_figures(design) {
        let response = ui
            .label(RichText::new(&text).weak().small())
            .on_hover_text(tip::CANOPY_FIGURES);
        ui.ctx().accesskit_node_builder(response.id, |node| {
            node.set_label("Canopy figures");
            node.set_value(text);
        });
    }
}

/// The pull of the fully inflated canopy on a body at rest in the ground wind,
/// `½·ρ·C_D·S·w²` (N), and that as a share of the weight `m·g` (–). `None` without a canopy.
pub fn full_canopy_pull(design: &Design) -> Option<(f64, f64)> {
    let l = design.landing.as_ref()?;
    let c = l.canopy.as_ref()?;
    let pull = c.full_pull_n(&l.touchdown, design.environment.ambient.density_kg_m3());
    let weight = design.payload.mass_kg * design.environment.gravity_mps2;
    Some((pull, pull / weight))
}

/// The canopy's derived figures for people: its full pull in the ground wind and that as a
/// share of the weight. `None` without a canopy.
fn canopy_figures(design: &Design) -> Option<String> {
    let (pull, share) = full_canopy_pull(design)?;
    let l = design.landing.as_ref()?;
    let (w, dir) = l.canopy.as_ref()?.wind(&l.touchdown);
    let share = if share.is_finite() {
        format!("{} × the weight", format_sig(share, 3))
    } else {
        "—".to_owned()
    };
    Some(format!(
        "Ground wind {} m/s towards {}° · full pull at rest ½·ρ·C_D·S·w² {} N ({share})",
        format_sig(w, 3),
        format_sig(dir, 3),
        format_sig(pull, 4),
    ))
}

/// Each mount's rows (from the parameter table), by bag.
fn mounts_ui(ui: &mut Ui, design: &mut Design, problems: Option<&Problems>) {
    let Some(l) = design.landing.as_mut() else {
        return;
    };
    if let Some(p) = problems.and_then(|p| p.at("landing.mounts")) {
        ui.colored_label(ERROR_COLOR, format!("⚠ {}", p.message));
    }
    Grid::new("landing_mounts")
        .num_columns(3)
        .spacing([8.0, 4.0])
        .show(ui, |ui| {
            for (i, m) in l.mounts.iter_mut().enumerate() {
                let bag = m.bag.clone();
                ui.label(RichText::new(&bag).strong());
                ui.end_row();
                for e in catalog::of_scope(Scope::Mount, "") {
                    if let Some(slot) = e.mount_slot(m) {
                        let path = e.path_in(&format!("landing.mounts[{i}]"));
                        entry_row(
                            ui,
                            e,
                            path,
                            format!("{bag}: {}", e.info().name),
                            slot,
                            problems,
                        );
                    }
                }
            }
        });
}

fn apply(l: &mut Landing, e: ListEdit) {
    match e {
        ListEdit::AddSeat => l.seats.push(BodyPoint {
            name: format!("seat {}", l.seats.len() + 1),
            z_m: 0.2,
            ..BodyPoint::default()
        }),
        ListEdit::RemoveSeat(i) if i < l.seats.len() => {
            l.seats.remove(i);
        }
        ListEdit::AddPoint => l.points.push(BodyPoint {
            name: format!("point {}", l.points.len() + 1),
            x_m: 2.0,
            z_m: -0.3,
            ..BodyPoint::default()
        }),
        ListEdit::RemovePoint(i) if i < l.points.len() => {
            l.points.remove(i);
        }
        ListEdit::MoveCg(d) => move_cg(l, d),
        ListEdit::Canopy(on) => l.canopy = on.then(CanopyPull::default),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mounts_follow_renamed_added_and_removed_bags() {
        // The landing section is valid (the budget section names bags too, and is not ours).
        let landing_ok = |d: &Design| {
            if let Err(e) = d.validate() {
                assert!(!e.0.iter().any(|p| p.path.starts_with("landing")), "{e}");
            }
        };
        let mut d = airbag_core::document::presets::preset("tl-stream-drift.ron")
            .unwrap()
            .unwrap();
        let before: Vec<String> = d.bags.iter().map(|b| b.name.clone()).collect();
        d.bags[1].name = "port".into();
        sync_mounts(&mut d, &before);
        let l = d.landing.as_ref().unwrap();
        assert_eq!(l.mount("port").map(|m| m.y_m), Some(2.3));
        landing_ok(&d);
        let before: Vec<String> = d.bags.iter().map(|b| b.name.clone()).collect();
        d.bags.swap(0, 2);
        sync_mounts(&mut d, &before);
        landing_ok(&d);
        let mut extra = d.bags[0].clone();
        extra.name = "extra".into();
        d.bags.push(extra);
        sync_mounts(&mut d, &[]);
        landing_ok(&d);
        d.bags.remove(0);
        sync_mounts(&mut d, &[]);
        landing_ok(&d);
        assert_eq!(d.landing.as_ref().unwrap().mounts.len(), 3);
    }

    #[test]
    fn the_full_canopy_pull_is_the_drag_of_the_ground_wind() {
        let mut d = airbag_core::document::presets::preset("tl-stream-crosswind.ron")
            .unwrap()
            .unwrap();
        assert!(full_canopy_pull(&d).is_none());
        assert!(canopy_figures(&d).is_none());
        let l = d.landing.as_mut().unwrap();
        apply(l, ListEdit::Canopy(true));
        assert_eq!(l.canopy, Some(CanopyPull::default()));
        // The drift's 5 m/s: ½·ρ·196 m²·25 m²/s².
        let rho = d.environment.ambient.density_kg_m3();
        let (pull, share) = full_canopy_pull(&d).unwrap();
        assert!((pull - 0.5 * rho * 196.0 * 25.0).abs() < 1e-9, "{pull}");
        let weight = d.payload.mass_kg * d.environment.gravity_mps2;
        assert!((share - pull / weight).abs() < 1e-12);
        let text = canopy_figures(&d).unwrap();
        assert!(
            text.starts_with("Ground wind 5.00 m/s towards 90.0°"),
            "{text}"
        );
        // A given wind replaces the drift's.
        let c = d.landing.as_mut().unwrap().canopy.as_mut().unwrap();
        c.wind_speed_mps = Some(10.0);
        assert!((full_canopy_pull(&d).unwrap().0 - 4.0 * pull).abs() < 1e-6);
        apply(d.landing.as_mut().unwrap(), ListEdit::Canopy(false));
        assert!(full_canopy_pull(&d).is_none());
        d.validate().unwrap_or_else(|e| {
            assert!(!e.0.iter().any(|p| p.path.starts_with("landing")), "{e}");
        });
    }

    #[test]
    fn moving_the_cg_shifts_everything_the_other_way() {
        let mut d = airbag_core::document::presets::preset("tl-stream-drift.ron")
            .unwrap()
            .unwrap();
        let l = d.landing.as_mut().unwrap();
        let seat = l.seats[0].x_m;
        move_cg(l, [0.1, 0.0, -0.05]);
        assert!((l.seats[0].x_m - (seat - 0.1)).abs() < 1e-12);
        assert!((l.mounts[0].z_m - (-0.35)).abs() < 1e-12);
        move_cg(l, [-0.1, 0.0, 0.05]);
        assert!((l.seats[0].x_m - seat).abs() < 1e-12);
    }
}
