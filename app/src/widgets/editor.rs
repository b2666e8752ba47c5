//! The design editor (left panel): every design parameter with a slider, an exact field, its
//! unit, a tooltip saying what it does, and its validation message in place.

use crate::widgets::discharge_row::discharge_row;
use crate::widgets::landing_editor::{LandingEditor, sync_mounts};
use crate::widgets::link_editor;
use crate::widgets::param::Param;
use crate::widgets::param::{ERROR_COLOR, entry_row, message_row};
use crate::widgets::units::Unit;
use airbag_core::document::catalog::{self, Entry, Scope};
use airbag_core::physics::atmosphere::Ambient;
use airbag_core::physics::chamber::{ChamberRef, InnerBag};
use airbag_core::physics::fabric::Fabric;
use airbag_core::physics::hinged_lid::LidAreaLaw;
use airbag_core::{Bag, Design, DischargeModel, Gas, Impact, Problems, Shape, Vent};
use egui::{CollapsingHeader, Grid, RichText, Ui};

/// A change to the design's structure, applied after the editor has drawn its rows.
enum Structure {
    AddBag,
    RemoveBag(usize),
    DuplicateBag(usize),
    MoveBag(usize, isize),
    AddVent(Owner, VentKind),
    RemoveVent(Owner, usize),
    DuplicateVent(Owner, usize),
    /// Replaces a variable vent by the hinged lid it describes ([`flap_like`]).
    ConvertToHinged(Owner, usize),
    /// Gives bag `i` an inner bag that fits inside it ([`default_inner`]).
    AddInner(usize),
    /// Removes bag `i`'s inner bag and the links to it.
    RemoveInner(usize),
}

/// Whose vents a vent edit is about: bag `.0`'s own (`.1` false) or its inner bag's.
type Owner = (usize, bool);

/// The vents of `owner` in `bags`, if it exists.
fn vents_of(bags: &mut [Bag], (i, inner): Owner) -> Option<&mut Vec<Vent>> {
    let bag = bags.get_mut(i)?;
    if inner {
        bag.inner.as_mut().map(|n| &mut n.vents)
    } else {
        Some(&mut bag.vents)
    }
}

/// The kind of vent an "add" button makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum VentKind {
    Fixed,
    Variable,
    Hinged,
}

/// Editor state that is not part of the design: the "set all vents" choice and the landing
/// section's (the top view's drag, the pending CG shift).
#[derive(Clone, Debug)]
pub struct Editor {
    all_vents_model: DischargeModel,
    landing: LandingEditor,
}

impl Default for Editor {
    fn default() -> Self {
        Self {
            all_vents_model: DischargeModel::Constant(0.8),
            landing: LandingEditor::default(),
        }
    }
}

/// Tooltips of the editor's non-numeric fields (the numeric ones are in the parameter table,
/// [`catalog`]).
mod tip {
    pub const NAME: &str =
        "A short name for the design, shown in plots' baselines and saved in the file.";
    pub const PAST_STOP: &str = "Run on past the first stop to measure the rebound (largest upward speed). Needed for the rebound criterion.";
    pub const AREA_LAW: &str = "How the flap's angle becomes an open area. Curtain: the gap between flap and seat (the free edge's strip and the two side triangles), capped at the orifice. Proportional: in proportion to the angle, full at the full-open angle (the law a variable vent implies).";
    pub const FULL_OPEN: &str = "Proportional law: the angle at which the orifice is fully open. Converting a variable vent sets it to the flap's opening limit.";
    pub const HINGED: &str = "A hinged lid with inertia: a flap on a torsion spring whose angle is part of the simulation. It lags, overshoots and can flutter. Defaults from this bag's first variable vent if it has one (its quasi-static twin), else a plausible square flap.";
    pub const CONVERT: &str = "Replace this variable vent by the hinged lid it describes: the same orifice, cracking at p_A-min, the spring that holds it full open at p_A-max (proportional area law), a square flap of 2 kg/m², damping 0.2 of critical (one undo step).";
    pub const INNER: &str = "An anti-bottoming bag inside this bag, standing on the ground: sealed or with its own vents to the atmosphere. The payload reaches it late in the stroke; its higher pressure then stops the payload before the bag bottoms out. Its volume is taken out of the bag's (docs/model.md, 'Chambers and links').";
    pub const FABRIC: &str = "A fabric that stretches with pressure: the bag gains C·(p − p_atm) of volume, C = V₀·r·(5/2 − 2ν)/(E·t), as a thin closed cylinder (Roark). Off: inextensible, as in the paper. Switched on at E·t = 1e6 N/m (an assumption), ν = 0.3 and the shape's radius.";
    pub const FABRIC_FIGURES: &str = "Derived (read only): the membrane radius used, the bag's bulk stiffness K = E·t/(r·(5/2 − 2ν)) and the share of its volume it gains per kPa of gauge pressure (1 kPa / K).";
    pub const DERIVED: &str = "Derived from the flap (read only): its undamped natural frequency √(k/I)/2π; the variable vent it becomes as its mass vanishes (p_A-min = crack pressure, p_A-max = the pressure that holds it at full open; exact for the proportional law); and the angle at which the orifice is fully uncovered.";
}

/// Areal density of the default flap (kg/m²): a stiffened fabric or thin composite panel
/// (1 mm of aluminium is 2.7 kg/m²). An assumption for a starting point, not a measured lid.
const FLAP_AREAL_DENSITY: f64 = 2.0;
/// Damping ratio of the default flap (the core's default for a hinged lid, an assumption).
const FLAP_DAMPING: f64 = 0.2;
/// Full-open angle (and limit) of a flap converted from a variable vent (degrees).
const FLAP_FULL_OPEN_DEG: f64 = 30.0;

/// The hinged lid a variable vent describes ([`Vent::hinged_like`]): a square flap over the
/// same orifice of [`FLAP_AREAL_DENSITY`], damped at [`FLAP_DAMPING`], full open at
/// [`FLAP_FULL_OPEN_DEG`]. `None` unless `vent` is variable.
fn flap_like(vent: &Vent) -> Option<Vent> {
    let area = vent.max_area().max(0.0);
    let length = area.sqrt().max(0.01);
    let mass = (FLAP_AREAL_DENSITY * area).max(0.001);
    vent.hinged_like(length, mass, FLAP_DAMPING, FLAP_FULL_OPEN_DEG)
}

/// A new hinged lid for a bag with `vents`, named `name`: the twin of its first variable vent
/// if it has one, else of the default variable vent the "➕ Variable vent" button adds.
fn new_flap(vents: &[Vent], name: String) -> Vent {
    let template = vents
        .iter()
        .find(|v| matches!(v, Vent::Variable { .. }))
        .cloned()
        .unwrap_or_else(default_variable);
    let mut flap = flap_like(&template)
        .or_else(|| flap_like(&default_variable()))
        .unwrap_or_else(default_variable);
    *flap.name_mut() = name;
    flap
}

/// The variable vent the "➕ Variable vent" button adds (named "lid").
fn default_variable() -> Vent {
    Vent::variable("lid", 0.1, 12_000.0, 8_000.0, 10_200.0)
}

/// A figure for people, or "—" when it is not a finite number (a flap being edited may have
/// no mass or no spring yet).
fn figure(x: f64, show: impl Fn(f64) -> String) -> String {
    if x.is_finite() {
        show(x)
    } else {
        "—".to_owned()
    }
}

/// The read-only figures of a hinged lid: natural frequency, the equivalent variable vent's
/// `p_A-min` / `p_A-max`, and the full-open angle. `None` for the other vents.
fn flap_figures(vent: &Vent) -> Option<String> {
    let flap = vent.flap()?;
    let (p_min, p_max) = flap.equivalent_pressures();
    Some(format!(
        "f_n {} · equivalent p_A-min {}, p_A-max {} · full open at {}",
        figure(flap.natural_frequency_hz(), |f| format!(
            "{} Hz",
            crate::widgets::units::format_sig(f, 3)
        )),
        figure(p_min, |p| Unit::KPA.format(p)),
        figure(p_max, |p| Unit::KPA.format(p)),
        figure(flap.full_open_angle().to_degrees(), |a| format!("{a:.1}°")),
    ))
}

/// The row of global table entry `e`, when `design` has its field.
fn global(ui: &mut Ui, e: &Entry, design: &mut Design, problems: Option<&Problems>) {
    if let Some(slot) = e.design_slot(design) {
        entry_row(ui, e, e.field, &e.info().name, slot, problems);
    }
}

/// The rows of the bag entries under `prefix` (`shape.`, `gas.`) that bag `i` has.
fn bag_rows(ui: &mut Ui, prefix: &str, i: usize, bag: &mut Bag, problems: Option<&Problems>) {
    // An inner bag's rows carry its own name.
    let name = match &bag.inner {
        Some(n) if prefix.starts_with("inner.") => n.name.clone(),
        _ => bag.name.clone(),
    };
    for e in catalog::of_scope(Scope::Bag, prefix) {
        if let Some(slot) = e.bag_slot(bag) {
            let path = e.path_in(&format!("bags[{i}]"));
            entry_row(
                ui,
                e,
                path,
                format!("{name}: {}", e.info().name),
                slot,
                problems,
            );
        }
    }
}

impl Editor {
    /// Shows the editor for `design`, with `problems` next to their fields.
    pub fn ui(&mut self, ui: &mut Ui, design: &mut Design, problems: Option<&Problems>) {
        let Self {
            all_vents_model,
            landing,
        } = self;
        if let Some(problems) = problems {
            problems_summary(ui, problems);
        }
        let mut structure = Vec::new();
        let bag_names: Vec<String> = design.bags.iter().map(|b| b.name.clone()).collect();

        CollapsingHeader::new("Design")
            .default_open(false)
            .show(ui, |ui| {
                Grid::new("design_grid").num_columns(2).show(ui, |ui| {
                    ui.label("Name").on_hover_text(tip::NAME);
                    ui.text_edit_singleline(&mut design.name)
                        .accessible_name("Design name")
                        .on_hover_text(tip::NAME);
                    ui.end_row();
                });
                ui.label("Description");
                ui.add(
                    egui::TextEdit::multiline(&mut design.description)
                        .desired_rows(4)
                        .desired_width(f32::INFINITY),
                )
                .accessible_name("Design description");
            });

        CollapsingHeader::new("Aircraft and impact")
            .default_open(true)
            .show(ui, |ui| impact_ui(ui, design, problems));

        CollapsingHeader::new(format!("Airbags ({})", design.bags.len()))
            .id_salt("airbags")
            .default_open(true)
            .show(ui, |ui| {
                let n = design.bags.len();
                for (i, bag) in design.bags.iter_mut().enumerate() {
                    ui.push_id(("bag", i), |ui| {
                        bag_ui(ui, i, n, bag, problems, &mut structure);
                    });
                }
                if ui
                    .button("➕ Add airbag")
                    .on_hover_text("Add another bag under the payload; bags' forces add.")
                    .clicked()
                {
                    structure.push(Structure::AddBag);
                }
                if let Some(p) = problems.and_then(|p| p.at("bags")) {
                    ui.colored_label(ERROR_COLOR, format!("⚠ {}", p.message));
                }
            });

        let links =
            CollapsingHeader::new(format!("Links between chambers ({})", design.links.len()))
                .id_salt("links_section")
                .default_open(!design.links.is_empty())
                .show(ui, |ui| link_editor::ui(ui, design, problems))
                .body_returned
                .flatten();

        CollapsingHeader::new("Landing attitude and wind")
            .id_salt("landing_section")
            .default_open(design.landing.is_some())
            .show(ui, |ui| landing.ui(ui, design, problems));

        CollapsingHeader::new("Environment")
            .default_open(false)
            .show(ui, |ui| environment_ui(ui, design, problems));

        CollapsingHeader::new("Discharge coefficient")
            .default_open(false)
            .show(ui, |ui| discharge_ui(ui, design, all_vents_model));

        CollapsingHeader::new("Solver and end of stroke")
            .default_open(false)
            .show(ui, |ui| solver_ui(ui, design, problems));

        CollapsingHeader::new("Criteria")
            .default_open(true)
            .show(ui, |ui| criteria_ui(ui, design, problems));

        // A bag renamed in place keeps its links.
        if design.bags.len() == bag_names.len() {
            for (old, bag) in bag_names.iter().zip(&design.bags) {
                if *old != bag.name {
                    link_editor::rename_bag(&mut design.links, old, &bag.name);
                }
            }
        }
        for s in structure {
            apply(design, s);
        }
        if let Some(edit) = links {
            link_editor::apply(design, edit);
        }
        // The landing section names bags: keep its mounts in step with them.
        if design.landing.is_some() && design.bags.iter().map(|b| &b.name).ne(bag_names.iter()) {
            sync_mounts(design, &bag_names);
        }
    }
}

fn problems_summary(ui: &mut Ui, problems: &Problems) {
    egui::Frame::group(ui.style())
        .stroke(egui::Stroke::new(1.0, ERROR_COLOR))
        .show(ui, |ui| {
            ui.colored_label(
                ERROR_COLOR,
                format!(
                    "⚠ {} problem(s): the plots show the last valid run until they are fixed.",
                    problems.0.len()
                ),
            );
            for p in &problems.0 {
                ui.label(RichText::new(format!("{}: {}", p.path, p.message)).small());
            }
        });
}

fn grid(ui: &mut Ui, id: impl egui::AsIdSalt, add: impl FnOnce(&mut Ui)) {
    Grid::new(id)
        .num_columns(3)
        .spacing([8.0, 4.0])
        .striped(false)
        .show(ui, |ui| add(ui));
}

fn impact_ui(ui: &mut Ui, design: &mut Design, problems: Option<&Problems>) {
    grid(ui, "impact", |ui| {
        ui.label("Payload");
        ui.text_edit_singleline(&mut design.payload.name)
            .accessible_name("Payload name")
            .on_hover_text("What the payload is, e.g. the aircraft type.");
        ui.label("");
        ui.end_row();
        global(ui, &catalog::PAYLOAD_MASS, design, problems);

        ui.label("Impact given as");
        let g = design.environment.gravity_mps2;
        let is_speed = matches!(design.impact, Impact::Velocity { .. });
        ui.horizontal(|ui| {
            if ui
                .selectable_label(is_speed, "Speed")
                .on_hover_text("Give the impact speed v1 directly.")
                .clicked()
                && !is_speed
            {
                let v = design.impact.speed(g);
                design.impact = Impact::Velocity { speed_mps: v };
            }
            if ui
                .selectable_label(!is_speed, "Drop height")
                .on_hover_text("Give a free-fall height; v1 = √(2·g·H).")
                .clicked()
                && is_speed
            {
                let v = design.impact.speed(g);
                let h = if g > 0.0 { v * v / (2.0 * g) } else { 1.0 };
                design.impact = Impact::DropHeight { height_m: h };
            }
        });
        ui.label("");
        ui.end_row();
        global(ui, &catalog::IMPACT_SPEED, design, problems);
        global(ui, &catalog::DROP_HEIGHT, design, problems);
    });
    let v = design.impact_speed();
    let e = 0.5 * design.payload.mass_kg * v * v;
    ui.label(
        RichText::new(format!(
            "v1 = {v:.2} m/s · impact energy ½·m·v1² = {:.1} kJ · initial height h0 = {:.3} m",
            e / 1e3,
            design.initial_height()
        ))
        .weak()
        .small(),
    );
}

fn bag_ui(
    ui: &mut Ui,
    i: usize,
    n: usize,
    bag: &mut Bag,
    problems: Option<&Problems>,
    structure: &mut Vec<Structure>,
) {
    let p = format!("bags[{i}]");
    let invalid =
        problems.is_some_and(|pr| pr.0.iter().any(|x| x.path.starts_with(&format!("{p}."))));
    let title = format!(
        "{}{} — {}, {:.2} m³",
        if invalid { "⚠ " } else { "" },
        bag.name,
        bag.shape.kind_name(),
        bag.shape.initial_volume()
    );
    CollapsingHeader::new(RichText::new(title).strong())
        .id_salt(("bag_header", i))
        .default_open(true)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.label("Name");
                ui.add(egui::TextEdit::singleline(&mut bag.name).desired_width(120.0))
                    .accessible_name(format!("Bag {} name", i + 1))
                    .on_hover_text(
                        "The bag's name, unique within the design (used in plots and results).",
                    );
                if ui.small_button("⬆").on_hover_text("Move up").clicked() && i > 0 {
                    structure.push(Structure::MoveBag(i, -1));
                }
                if ui.small_button("⬇").on_hover_text("Move down").clicked() && i + 1 < n {
                    structure.push(Structure::MoveBag(i, 1));
                }
                if ui
                    .small_button("🗐")
                    .on_hover_text("Duplicate this bag")
                    .clicked()
                {
                    structure.push(Structure::DuplicateBag(i));
                }
                if ui
                    .add_enabled(n > 1, egui::Button::new("🗑").small())
                    .on_hover_text("Remove this bag")
                    .on_disabled_hover_text("A design needs at least one bag.")
                    .clicked()
                {
                    structure.push(Structure::RemoveBag(i));
                }
            });
            if let Some(pr) = problems.and_then(|pr| pr.at(&format!("{p}.name"))) {
                ui.colored_label(ERROR_COLOR, format!("⚠ {}", pr.message));
            }
            shape_ui(ui, i, bag, false, problems);
            CollapsingHeader::new("Gas")
                .id_salt(("gas", i))
                .default_open(false)
                .show(ui, |ui| {
                    grid(ui, "gas", |ui| bag_rows(ui, "gas.", i, bag, problems))
                });
            CollapsingHeader::new(if bag.fabric.is_some() {
                "Fabric (compliant)"
            } else {
                "Fabric"
            })
            .id_salt(("fabric", i))
            .default_open(false)
            .show(ui, |ui| fabric_ui(ui, i, bag, problems));
            let bag_name = bag.name.clone();
            let nv = bag.vents.len();
            for (j, vent) in bag.vents.iter_mut().enumerate() {
                ui.push_id(("vent", j), |ui| {
                    vent_ui(
                        ui,
                        &p,
                        &bag_name,
                        (i, false),
                        j,
                        nv,
                        vent,
                        problems,
                        structure,
                    );
                });
            }
            add_vent_buttons(ui, (i, false), structure);
            inner_ui(ui, i, bag, problems, structure);
        });
}

/// The "add a vent" buttons of `owner`.
fn add_vent_buttons(ui: &mut Ui, owner: Owner, structure: &mut Vec<Structure>) {
    let i = owner;
    ui.horizontal(|ui| {
                if ui
                    .button("➕ Fixed vent")
                    .on_hover_text("A vent of fixed area that bursts open at a gauge pressure and stays open.")
                    .clicked()
                {
                    structure.push(Structure::AddVent(i, VentKind::Fixed));
                }
                if ui
                    .button("➕ Variable vent")
                    .on_hover_text("A spring-loaded lid: held shut by a membrane until p_A-open, then open in proportion to pressure between p_A-min and p_A-max.")
                    .clicked()
                {
                    structure.push(Structure::AddVent(i, VentKind::Variable));
                }
                if ui
                    .button("➕ Hinged lid")
                    .on_hover_text(tip::HINGED)
                    .clicked()
                {
                    structure.push(Structure::AddVent(i, VentKind::Hinged));
                }
            });
}

/// Bag `i`'s inner (anti-bottoming) bag: a button to add one, or its name, shape, gas and
/// vents with a button to remove it.
fn inner_ui(
    ui: &mut Ui,
    i: usize,
    bag: &mut Bag,
    problems: Option<&Problems>,
    structure: &mut Vec<Structure>,
) {
    let p = format!("bags[{i}].inner");
    let invalid = problems.is_some_and(|pr| pr.0.iter().any(|x| x.path.starts_with(&p)));
    let title = match &bag.inner {
        None => "Inner bag".to_owned(),
        Some(n) => format!(
            "{}Inner bag {} — {}, {:.3} m³",
            if invalid { "⚠ " } else { "" },
            n.name,
            n.shape.kind_name(),
            n.shape.initial_volume()
        ),
    };
    CollapsingHeader::new(title)
        .id_salt(("inner", i))
        .default_open(bag.inner.is_some())
        .show(ui, |ui| {
            let outer = bag.name.clone();
            let Some(inner) = bag.inner.as_mut() else {
                if ui
                    .button("➕ Inner bag")
                    .on_hover_text(tip::INNER)
                    .clicked()
                {
                    structure.push(Structure::AddInner(i));
                }
                return;
            };
            ui.horizontal(|ui| {
                ui.label("Name");
                ui.add(egui::TextEdit::singleline(&mut inner.name).desired_width(120.0))
                    .accessible_name(format!("{outer} inner bag name"))
                    .on_hover_text("The inner bag's name, unique among the bags and inner bags (used in plots and results).");
                if ui
                    .small_button("🗑")
                    .accessible_name(format!("Remove {outer}'s inner bag"))
                    .on_hover_text("Remove the inner bag (and the links to it)")
                    .clicked()
                {
                    structure.push(Structure::RemoveInner(i));
                }
            });
            for path in [p.clone(), format!("{p}.name")] {
                if let Some(pr) = problems.and_then(|pr| pr.at(&path)) {
                    ui.colored_label(ERROR_COLOR, format!("⚠ {}", pr.message));
                }
            }
            shape_ui(ui, i, bag, true, problems);
            grid(ui, "inner_gas", |ui| bag_rows(ui, "inner.gas.", i, bag, problems));
            let Some(inner) = bag.inner.as_mut() else {
                return;
            };
            let name = inner.name.clone();
            let nv = inner.vents.len();
            for (j, vent) in inner.vents.iter_mut().enumerate() {
                ui.push_id(("inner_vent", j), |ui| {
                    vent_ui(ui, &p, &name, (i, true), j, nv, vent, problems, structure);
                });
            }
            add_vent_buttons(ui, (i, true), structure);
        });
}

/// Share of the bag's cross-section (its least volume per height over the inner bag's
/// height) a new inner bag takes, and of its height.
const INNER_SHARE: f64 = 0.4;

/// The inner bag the "➕ Inner bag" button gives bag `i`: a sealed vertical cylinder
/// [`INNER_SHARE`] of the bag's height and of its least cross-section below that (so it fits
/// at every height), its gas the bag's at 5 kPa more gauge pressure, named after the bag.
fn default_inner(design: &Design, i: usize) -> InnerBag {
    let bag = &design.bags[i];
    let h = INNER_SHARE * bag.shape.initial_height().max(0.01);
    let least = (1..=32)
        .map(|k| h * k as f64 / 32.0)
        .map(|y| bag.shape.volume(y) / y)
        .filter(|a| a.is_finite())
        .fold(f64::INFINITY, f64::min);
    let area = if least.is_finite() && least > 0.0 {
        INNER_SHARE * least
    } else {
        0.01
    };
    let taken: Vec<&str> = design
        .bags
        .iter()
        .flat_map(|b| {
            std::iter::once(b.name.as_str()).chain(b.inner.as_ref().map(|n| n.name.as_str()))
        })
        .collect();
    InnerBag {
        name: unique_name(&format!("{} inner", bag.name), &taken),
        shape: Shape::VerticalCylinder {
            diameter_m: (4.0 * area / std::f64::consts::PI).sqrt(),
            height_m: h,
        },
        gas: Gas {
            initial_gauge_pressure_pa: bag.gas.initial_gauge_pressure_pa.max(0.0) + 5_000.0,
            ..bag.gas.clone()
        },
        vents: Vec::new(),
    }
}

/// Membrane stiffness of the fabric the "Compliant fabric" box switches on (N/m): a stiff
/// coated fabric, an assumption (docs/validation.md, "Fabric stretch": 1e6 N/m raises the rig's peak by
/// 1 %, 1e4 N/m by a third).
const FABRIC_STIFFNESS: f64 = 1e6;

/// The fabric the "Compliant fabric" box switches on: [`FABRIC_STIFFNESS`], ν = 0.3, the
/// shape's own radius.
fn default_fabric() -> Fabric {
    Fabric {
        membrane_stiffness_n_per_m: FABRIC_STIFFNESS,
        poisson: 0.3,
        radius_m: None,
    }
}

/// A bag's fabric: inextensible (the paper's) or compliant, with its rows and derived figures.
fn fabric_ui(ui: &mut Ui, i: usize, bag: &mut Bag, problems: Option<&Problems>) {
    let mut on = bag.fabric.is_some();
    if ui
        .checkbox(&mut on, "Compliant fabric")
        .accessible_name(format!("{}: compliant fabric", bag.name))
        .on_hover_text(tip::FABRIC)
        .changed()
    {
        bag.fabric = on.then(default_fabric);
    }
    grid(ui, "fabric", |ui| bag_rows(ui, "fabric.", i, bag, problems));
    if let Some(text) = fabric_figures(bag) {
        ui.label(RichText::new(text).weak().small())
            .on_hover_text(tip::FABRIC_FIGURES);
    }
}

/// The read-only figures of a compliant bag: its membrane radius, bulk stiffness `K` and the
/// volume it gains per kPa, as a share of its inflated volume. `None` when inextensible.
fn fabric_figures(bag: &Bag) -> Option<String> {
    let fabric = bag.fabric.as_ref()?;
    let Some(r) = bag.membrane_radius() else {
        return Some("no membrane radius: give one (a table bag has no shape radius)".into());
    };
    let k = fabric.bulk_stiffness(r);
    let per_kpa = 1e3 / k;
    Some(format!(
        "r {} · K {} · +{} % volume per kPa",
        figure(r, |r| Unit::M.format(r)),
        figure(k, |k| Unit::KPA.format(k)),
        figure(100.0 * per_kpa, |x| crate::widgets::units::format_sig(x, 3)),
    ))
}

/// A shape of `kind` that keeps what it can of `old` (its height and length); converting to a
/// table samples the old shape's volume law.
fn convert_shape(old: &Shape, kind: usize) -> Shape {
    let h0 = old.initial_height().max(0.01);
    let length = match old {
        Shape::Box { length_m, .. }
        | Shape::HorizontalCylinder { length_m, .. }
        | Shape::Semicylinder { length_m, .. } => *length_m,
        _ => 2.0,
    };
    match kind {
        0 => Shape::Box {
            length_m: length,
            width_m: (old.dvdh(0.0) / length).max(0.1),
            height_m: h0,
        },
        1 => Shape::VerticalCylinder {
            diameter_m: (4.0 * old.initial_volume() / (std::f64::consts::PI * h0))
                .sqrt()
                .max(0.1),
            height_m: h0,
        },
        2 => Shape::HorizontalCylinder {
            diameter_m: h0,
            length_m: length,
        },
        3 => Shape::Semicylinder {
            radius_m: h0,
            length_m: length,
        },
        4 => Shape::Pillow {
            diameter_m: (2.5 * h0).max(old.footprint(0.0).sqrt()),
            height_m: h0,
        },
        _ => {
            let heights: Vec<f64> = (0..=6).map(|k| h0 * k as f64 / 6.0).collect();
            let volumes = heights.iter().map(|&h| old.volume(h)).collect();
            Shape::Table {
                heights_m: heights,
                volumes_m3: volumes,
                fabric_area_m2: old.fabric_area(),
            }
        }
    }
}

/// The shape rows of bag `i`, or of its inner bag when `inner` (which it must have).
fn shape_ui(ui: &mut Ui, i: usize, bag: &mut Bag, inner: bool, problems: Option<&Problems>) {
    let (sp, prefix) = if inner {
        (format!("bags[{i}].inner.shape"), "inner.shape.")
    } else {
        (format!("bags[{i}].shape"), "shape.")
    };
    let Some(shape) = (match (inner, bag.inner.as_mut()) {
        (false, _) => Some(&mut bag.shape),
        (true, n) => n.map(|n| &mut n.shape),
    }) else {
        return;
    };
    ui.horizontal(|ui| {
        ui.label("Shape");
        let current = shape.kind_name();
        egui::ComboBox::from_id_salt(("shape_kind", inner))
            .selected_text(current)
            .show_ui(ui, |ui| {
                for (k, (name, _)) in Shape::kinds().iter().enumerate() {
                    if ui.selectable_label(current == *name, *name).clicked() && current != *name {
                        *shape = convert_shape(shape, k);
                    }
                }
            })
            .response
            .on_hover_text("The bag's shape family. Each keeps its fabric section's perimeter as it is squashed (docs/model.md, 'Shape laws'); switching keeps the height.");
    });
    grid(ui, ("shape", inner), |ui| {
        bag_rows(ui, prefix, i, bag, problems);
        let (name, shape) = match (inner, bag.inner.as_mut()) {
            (true, Some(n)) => (&n.name, &mut n.shape),
            _ => (&bag.name, &mut bag.shape),
        };
        if let Shape::Table {
            heights_m,
            volumes_m3,
            ..
        } = shape
        {
            table_ui(ui, &sp, name, heights_m, volumes_m3, problems);
        }
    });
    if let Some(p) = problems.and_then(|pr| pr.at(&sp)) {
        ui.colored_label(ERROR_COLOR, format!("⚠ {}", p.message));
    }
    let shape = match (inner, &bag.inner) {
        (true, Some(n)) => &n.shape,
        _ => &bag.shape,
    };
    let h0 = shape.initial_height();
    if h0.is_finite() && h0 > 0.0 {
        let footprint_differs = matches!(
            shape,
            Shape::Semicylinder { .. } | Shape::Pillow { .. } | Shape::Table { .. }
        );
        let mut text = format!(
            "h0 {:.3} m · V0 {:.3} m³ · fabric {:.2} m² · dV/dh at h0/2 {:.3} m²",
            h0,
            shape.initial_volume(),
            shape.fabric_area(),
            shape.dvdh(h0 / 2.0)
        );
        if footprint_differs {
            text.push_str(&format!(
                "\nfootprint at h0/2 {:.3} m² (reported only: the payload is driven by (p − p_atm)·dV/dh; at h0 dV/dh = {:.3} m², footprint {:.3} m²)",
                shape.footprint(h0 / 2.0),
                shape.dvdh(h0),
                shape.footprint(h0)
            ));
        }
        ui.label(RichText::new(text).weak().small());
    }
}

fn table_ui(
    ui: &mut Ui,
    sp: &str,
    bag: &str,
    heights: &mut Vec<f64>,
    volumes: &mut Vec<f64>,
    problems: Option<&Problems>,
) {
    ui.label("Points (h, V)")
        .on_hover_text("The bag's volume V at heights h, interpolated by a monotone cubic. The last point is the inflated state.");
    ui.horizontal(|ui| {
        if ui.small_button("➕ point").clicked() {
            let h = heights.last().copied().unwrap_or(0.0) + 0.1;
            let v = volumes.last().copied().unwrap_or(0.0) + 0.1;
            heights.push(h);
            volumes.push(v);
        }
        if ui
            .add_enabled(heights.len() > 2, egui::Button::new("➖ point").small())
            .clicked()
        {
            heights.pop();
            volumes.pop();
        }
    });
    ui.label("");
    ui.end_row();
    // Rows are shown as they are; mismatched lengths are a validation problem, not fixed here.
    let n = heights.len().max(volumes.len());
    for k in 0..n {
        ui.label(format!("  point {}", k + 1));
        match heights.get_mut(k) {
            Some(h) => {
                ui.add(
                    egui::DragValue::new(h)
                        .speed(0.005)
                        .suffix(" m")
                        .max_decimals(4),
                )
                .accessible_name(format!("{bag}: table height {}", k + 1));
            }
            None => {
                ui.label("—");
            }
        }
        match volumes.get_mut(k) {
            Some(v) => {
                ui.add(
                    egui::DragValue::new(v)
                        .speed(0.005)
                        .suffix(" m³")
                        .max_decimals(4),
                )
                .accessible_name(format!("{bag}: table volume {}", k + 1));
            }
            None => {
                ui.label("—");
            }
        }
        ui.end_row();
        for path in [
            format!("{sp}.heights_m[{k}]"),
            format!("{sp}.volumes_m3[{k}]"),
        ] {
            if let Some(p) = problems.and_then(|pr| pr.at(&path)) {
                message_row(ui, &p.message);
            }
        }
    }
    for path in [format!("{sp}.heights_m"), format!("{sp}.volumes_m3")] {
        if let Some(p) = problems.and_then(|pr| pr.at(&path)) {
            message_row(ui, &p.message);
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn vent_ui(
    ui: &mut Ui,
    p: &str,
    bag: &str,
    i: Owner,
    j: usize,
    _n: usize,
    vent: &mut Vent,
    problems: Option<&Problems>,
    structure: &mut Vec<Structure>,
) {
    let vp = format!("{p}.vents[{j}]");
    let kind = match vent {
        Vent::Fixed { .. } => "Fixed vent",
        Vent::Variable { .. } => "Variable vent (lid)",
        Vent::Hinged { .. } => "Hinged lid (dynamic)",
    };
    egui::Frame::group(ui.style()).show(ui, |ui| {
        ui.horizontal(|ui| {
            ui.label(RichText::new(kind).strong());
            ui.add(egui::TextEdit::singleline(vent.name_mut()).desired_width(90.0))
                .accessible_name(format!("{bag} vent {} name", j + 1))
                .on_hover_text("The vent's name, unique within its bag.");
            if ui
                .small_button("🗐")
                .on_hover_text("Duplicate this vent")
                .clicked()
            {
                structure.push(Structure::DuplicateVent(i, j));
            }
            if ui
                .small_button("🗑")
                .on_hover_text("Remove this vent")
                .clicked()
            {
                structure.push(Structure::RemoveVent(i, j));
            }
        });
        if let Some(pr) = problems.and_then(|pr| pr.at(&format!("{vp}.name"))) {
            ui.colored_label(ERROR_COLOR, format!("⚠ {}", pr.message));
        }
        let vname = vent.name().to_owned();
        let name = |label: &str| format!("{bag}/{vname}: {label}");
        grid(ui, "vent", |ui| {
            for e in catalog::of_scope(Scope::Vent, "") {
                if e.field == catalog::DISCHARGE.field {
                    continue;
                }
                if let Some(slot) = e.vent_slot(vent) {
                    entry_row(ui, e, e.path_in(&vp), name(&e.info().name), slot, problems);
                }
            }
            if let Vent::Hinged {
                area_law,
                max_angle_deg,
                ..
            } = vent
            {
                area_law_rows(ui, &vp, &name, area_law, *max_angle_deg, problems);
            }
            let discharge = match vent {
                Vent::Fixed { discharge, .. }
                | Vent::Variable { discharge, .. }
                | Vent::Hinged { discharge, .. } => discharge,
            };
            discharge_row(
                ui,
                &name("c_D"),
                &format!("{vp}.discharge"),
                discharge,
                problems,
            );
        });
        if matches!(vent, Vent::Variable { .. })
            && ui
                .small_button("Convert to hinged lid")
                .on_hover_text(tip::CONVERT)
                .clicked()
        {
            structure.push(Structure::ConvertToHinged(i, j));
        }
        if let Some(text) = flap_figures(vent) {
            let response = ui
                .label(RichText::new(&text).weak().small())
                .on_hover_text(tip::DERIVED);
            ui.ctx().accesskit_node_builder(response.id, |node| {
                node.set_label(name("flap figures"));
                node.set_value(text);
            });
        }
    });
}

/// A hinged lid's area law combo and, for the proportional law, its full-open angle row.
fn area_law_rows(
    ui: &mut Ui,
    vp: &str,
    name: &dyn Fn(&str) -> String,
    law: &mut LidAreaLaw,
    max_angle_deg: f64,
    problems: Option<&Problems>,
) {
    let proportional = matches!(law, LidAreaLaw::Proportional { .. });
    ui.label("Area law").on_hover_text(tip::AREA_LAW);
    egui::ComboBox::from_id_salt(("area_law", vp))
        .selected_text(if proportional {
            "Proportional"
        } else {
            "Curtain"
        })
        .width(150.0)
        .show_ui(ui, |ui| {
            if ui.selectable_label(!proportional, "Curtain").clicked() && proportional {
                *law = LidAreaLaw::Curtain;
            }
            if ui.selectable_label(proportional, "Proportional").clicked() && !proportional {
                *law = LidAreaLaw::Proportional {
                    full_open_deg: if max_angle_deg.is_finite() && max_angle_deg > 0.0 {
                        max_angle_deg.min(180.0)
                    } else {
                        FLAP_FULL_OPEN_DEG
                    },
                };
            }
        })
        .response
        .accessible_name(name("Area law"))
        .on_hover_text(tip::AREA_LAW);
    ui.label("");
    ui.end_row();
    if let LidAreaLaw::Proportional { full_open_deg } = law {
        Param::new(
            "Full open θ_full",
            format!("{vp}.area_law.full_open_deg"),
            1.0..=180.0,
        )
        .name(name("Full-open angle"))
        .unit("°")
        .tooltip(tip::FULL_OPEN)
        .decimals(1)
        .show(ui, full_open_deg, problems);
    }
}

fn environment_ui(ui: &mut Ui, design: &mut Design, problems: Option<&Problems>) {
    let env = &mut design.environment;
    let isa = matches!(env.ambient, Ambient::Isa { .. });
    ui.horizontal(|ui| {
        ui.label("Ambient");
        if ui
            .selectable_label(isa, "ISA altitude")
            .on_hover_text("The International Standard Atmosphere at an altitude.")
            .clicked()
            && !isa
        {
            env.ambient = Ambient::Isa { altitude_m: 0.0 };
        }
        if ui
            .selectable_label(!isa, "Explicit p, T")
            .on_hover_text("Give the ambient pressure and temperature.")
            .clicked()
            && isa
        {
            let (p, t) = env.ambient.conditions();
            env.ambient = Ambient::Explicit {
                pressure_pa: p,
                temperature_k: t,
            };
        }
    });
    grid(ui, "env", |ui| {
        for e in catalog::of_scope(Scope::Global, "environment.") {
            global(ui, e, design, problems);
        }
    });
    let (p, t) = design.environment.ambient.conditions();
    ui.label(
        RichText::new(format!(
            "p_atm {:.0} Pa · T {:.2} K · ρ_air {:.4} kg/m³",
            p,
            t,
            p / (287.05 * t)
        ))
        .weak()
        .small(),
    );
}

fn discharge_ui(ui: &mut Ui, design: &mut Design, model: &mut DischargeModel) {
    ui.label(RichText::new(
        "How much of the ideal isentropic orifice flow a vent passes. Fabric vents are thin plates (Perry 1949); the paper's Eq. (10) is a CFD fit for a 20 mm plywood wall, valid for p_kr/p_u 0.91–0.98 only; Browning (1963) gives c_D = 0.9 − 0.3·p_atm/p. Each vent has its own model (in the Airbags group).",
    ).small());
    grid(ui, "all_cd", |ui| {
        discharge_row(ui, "All vents c_D", "discharge_all", model, None);
    });
    let count: usize = design.bags.iter().map(|b| b.vents.len()).sum();
    if ui
        .add_enabled(
            count > 0,
            egui::Button::new(format!("Apply to all {count} vents")),
        )
        .on_hover_text("Set every vent of every bag to this discharge model (one undo step).")
        .clicked()
    {
        for bag in &mut design.bags {
            for vent in &mut bag.vents {
                match vent {
                    Vent::Fixed { discharge, .. }
                    | Vent::Variable { discharge, .. }
                    | Vent::Hinged { discharge, .. } => {
                        *discharge = model.clone();
                    }
                }
            }
        }
    }
}

fn solver_ui(ui: &mut Ui, design: &mut Design, problems: Option<&Problems>) {
    grid(ui, "solver", |ui| {
        for e in [
            &catalog::RTOL,
            &catalog::MAX_STEPS,
            &catalog::MAX_TIME,
            &catalog::BOTTOM_OUT,
        ] {
            global(ui, e, design, problems);
        }
        ui.label("Run past stop").on_hover_text(tip::PAST_STOP);
        ui.checkbox(&mut design.solver.run_past_stop, "measure rebound")
            .accessible_name("Run past stop")
            .on_hover_text(tip::PAST_STOP);
        ui.label("");
        ui.end_row();
        global(ui, &catalog::OUTPUT_INTERVAL, design, problems);
    });
}

/// The criteria rows, from the table (the landing limits only for a rigid-body design).
fn criteria_ui(ui: &mut Ui, design: &mut Design, problems: Option<&Problems>) {
    grid(ui, "criteria", |ui| {
        for e in catalog::of_scope(Scope::Global, "criteria.") {
            global(ui, e, design, problems);
        }
    });
}

/// A name not yet used by `taken`, from `base`: `base`, `base 2`, `base 3`, …
fn unique_name(base: &str, taken: &[&str]) -> String {
    if !taken.contains(&base) {
        return base.to_owned();
    }
    (2..)
        .map(|k| format!("{base} {k}"))
        .find(|n| !taken.contains(&n.as_str()))
        .unwrap_or_else(|| base.to_owned())
}

fn apply(design: &mut Design, s: Structure) {
    let bags = &mut design.bags;
    match s {
        Structure::AddBag => {
            let taken: Vec<&str> = bags.iter().map(|b| b.name.as_str()).collect();
            let mut bag = bags.last().cloned().unwrap_or_default();
            bag.name = unique_name("bag", &taken);
            bags.push(bag);
        }
        Structure::RemoveBag(i) if i < bags.len() && bags.len() > 1 => {
            let gone = bags.remove(i).name;
            design.links.retain(|l| l.a.bag != gone && l.b.bag != gone);
        }
        Structure::DuplicateBag(i) if i < bags.len() => {
            let taken: Vec<&str> = bags.iter().map(|b| b.name.as_str()).collect();
            let mut bag = bags[i].clone();
            bag.name = unique_name(&format!("{} copy", bag.name), &taken);
            bags.insert(i + 1, bag);
        }
        Structure::MoveBag(i, d) => {
            let j = i as isize + d;
            if i < bags.len() && j >= 0 && (j as usize) < bags.len() {
                bags.swap(i, j as usize);
            }
        }
        Structure::AddVent(owner, kind) => {
            let Some(vents) = vents_of(bags, owner) else {
                return;
            };
            let taken: Vec<&str> = vents.iter().map(|v| v.name()).collect();
            let vent = match kind {
                VentKind::Variable => {
                    let mut lid = default_variable();
                    *lid.name_mut() = unique_name("lid", &taken);
                    lid
                }
                VentKind::Fixed => Vent::fixed(&unique_name("fixed", &taken), 0.1, 1_000.0),
                VentKind::Hinged => {
                    let name = unique_name("flap", &taken);
                    new_flap(vents, name)
                }
            };
            vents.push(vent);
        }
        Structure::ConvertToHinged(owner, j) => {
            if let Some(vent) = vents_of(bags, owner).and_then(|v| v.get_mut(j))
                && let Some(flap) = flap_like(vent)
            {
                *vent = flap;
            }
        }
        Structure::RemoveVent(owner, j) => {
            if let Some(vents) = vents_of(bags, owner).filter(|v| j < v.len()) {
                vents.remove(j);
            }
        }
        Structure::DuplicateVent(owner, j) => {
            let Some(vents) = vents_of(bags, owner).filter(|v| j < v.len()) else {
                return;
            };
            let taken: Vec<&str> = vents.iter().map(|v| v.name()).collect();
            let mut vent = vents[j].clone();
            *vent.name_mut() = unique_name(&format!("{} copy", vent.name()), &taken);
            vents.insert(j + 1, vent);
        }
        Structure::AddInner(i) if i < bags.len() && bags[i].inner.is_none() => {
            let inner = default_inner(design, i);
            design.bags[i].inner = Some(inner);
        }
        Structure::RemoveInner(i) if i < bags.len() => {
            let name = bags[i].name.clone();
            bags[i].inner = None;
            design
                .links
                .retain(|l| ![&l.a, &l.b].contains(&&ChamberRef::inner(&name)));
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structure_edits_keep_names_unique() {
        let mut d = airbag_core::document::presets::default_design();
        apply(&mut d, Structure::DuplicateBag(0));
        apply(&mut d, Structure::AddBag);
        apply(&mut d, Structure::AddVent((0, false), VentKind::Variable));
        apply(&mut d, Structure::DuplicateVent((0, false), 0));
        assert_eq!(d.bags.len(), 5);
        assert_eq!(d.bags[1].name, "main copy");
        d.validate().unwrap();
        apply(&mut d, Structure::RemoveBag(99));
        apply(&mut d, Structure::RemoveVent((0, false), 99));
        assert_eq!(d.bags.len(), 5);
    }

    #[test]
    fn a_new_hinged_lid_is_the_twin_of_the_bags_variable_vent_or_a_plausible_flap() {
        let mut d = airbag_core::document::presets::default_design();
        apply(&mut d, Structure::AddVent((0, false), VentKind::Hinged));
        let lid = d.bags[0]
            .vents
            .iter()
            .find(|v| matches!(v, Vent::Variable { .. }))
            .cloned()
            .unwrap();
        let flap = d.bags[0].vents.last().unwrap().clone();
        assert_eq!(flap.name(), "flap");
        assert_eq!(flap.max_area(), lid.max_area());
        // Quasi-statically it is the variable vent: the same p_A-min and p_A-max.
        let (p_min, p_max) = flap.flap().unwrap().equivalent_pressures();
        assert!((p_min - lid.lid_close_pressure().unwrap()).abs() < 1e-6);
        assert!((p_max - lid.lid_open_pressure().unwrap()).abs() < 1e-6);
        d.validate().unwrap();
        // A bag with only a fixed vent gets a flap like the default variable vent's.
        d.bags[1].vents.retain(|v| matches!(v, Vent::Fixed { .. }));
        apply(&mut d, Structure::AddVent((1, false), VentKind::Hinged));
        apply(&mut d, Structure::AddVent((1, false), VentKind::Hinged));
        let names: Vec<&str> = d.bags[1].vents.iter().map(Vent::name).collect();
        assert_eq!(names[1..], ["flap", "flap 2"]);
        assert_eq!(d.bags[1].vents[1].max_area(), default_variable().max_area());
        d.validate().unwrap();
        assert!(flap_figures(&d.bags[1].vents[1]).unwrap().contains(" Hz"));
        assert!(flap_figures(&d.bags[1].vents[0]).is_none());
    }

    #[test]
    fn converting_keeps_the_name_and_only_applies_to_a_variable_vent() {
        let mut d = airbag_core::document::presets::default_design();
        let j = d.bags[0]
            .vents
            .iter()
            .position(|v| matches!(v, Vent::Variable { .. }))
            .unwrap();
        let name = d.bags[0].vents[j].name().to_owned();
        apply(&mut d, Structure::ConvertToHinged((0, false), j));
        assert!(matches!(d.bags[0].vents[j], Vent::Hinged { .. }));
        assert_eq!(d.bags[0].vents[j].name(), name);
        d.validate().unwrap();
        // Twice, or on a fixed vent, or out of range: nothing changes.
        let before = d.clone();
        apply(&mut d, Structure::ConvertToHinged((0, false), j));
        apply(&mut d, Structure::ConvertToHinged((0, false), 0));
        apply(&mut d, Structure::ConvertToHinged((0, false), 99));
        apply(&mut d, Structure::ConvertToHinged((99, false), 0));
        assert_eq!(d, before);
    }

    #[test]
    fn a_flap_without_mass_or_spring_shows_dashes_not_infinities() {
        let lid = default_variable();
        let mut flap = flap_like(&lid).unwrap();
        if let Vent::Hinged {
            mass_kg,
            stiffness_nm_per_rad,
            ..
        } = &mut flap
        {
            *mass_kg = 0.0;
            *stiffness_nm_per_rad = 0.0;
        }
        let text = flap_figures(&flap).unwrap();
        assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
        assert!(text.starts_with("f_n —"), "{text}");
    }

    #[test]
    fn the_default_fabric_is_valid_and_its_figures_follow_the_shape() {
        let mut d = airbag_core::document::presets::default_design();
        assert!(fabric_figures(&d.bags[0]).is_none());
        d.bags[0].fabric = Some(default_fabric());
        d.validate().unwrap();
        // A 1.1 m semicylinder: K = 1e6/(1.1·1.9) = 478.5 kPa, 0.209 % of volume per kPa.
        let text = fabric_figures(&d.bags[0]).unwrap();
        assert_eq!(text, "r 1.100 m · K 478.5 kPa · +0.209 % volume per kPa");
        d.bags[0].shape = convert_shape(&d.bags[0].shape, 5);
        assert!(
            fabric_figures(&d.bags[0])
                .unwrap()
                .starts_with("no membrane radius")
        );
    }

    #[test]
    fn every_shape_kind_converts_to_a_valid_shape() {
        let mut d = airbag_core::document::presets::default_design();
        for k in 0..6 {
            let old = d.bags[0].shape.clone();
            d.bags[0].shape = convert_shape(&old, k);
            d.validate().unwrap_or_else(|e| panic!("kind {k}: {e}"));
        }
    }
}
