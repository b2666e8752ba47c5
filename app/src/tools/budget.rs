//! The weight-budget and rescue-envelope view: the budget inputs (sliders and exact fields),
//! a stacked bar of the masses, the fill time of every bag against the requirement, the totals
//! and MTOW fractions, the budget worksheet, and the envelope plot of impact speed against
//! activation height with its summary numbers. Everything follows the edited design; the
//! reports are recomputed only when the design changed.

use crate::state::{Command, Tool};
use crate::tools::window::{ToolInput, ToolWindow};
use crate::widgets::param::{ERROR_COLOR, Param};
use crate::widgets::units::format_sig;
use crate::widgets::worksheet;
use airbag_core::sizing::envelope::Limiter;
use airbag_core::sizing::worksheet::{LimitKind, Worksheet};
use airbag_core::{BudgetReport, Design, EnvelopeReport, Problems, rescue_envelope, weight_budget};
use egui::{CollapsingHeader, Color32, Grid, RichText, Ui};
use egui_plot::{Bar, BarChart, Corner, HLine, Legend, Line, Plot, PlotPoints, VLine};

/// Colour of a passed check.
const PASS: Color32 = Color32::from_rgb(0x5c, 0xd6, 0x7a);

/// What the budget view asks the host application to do.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum BudgetCommand {
    /// Nothing.
    None,
    /// Replace the design by this one, the budget or rescue inputs edited, as one undoable
    /// edit (the host reruns the simulation as for any edit).
    Edit(Box<Design>),
}

/// The reports of one design.
struct Reports {
    design: Design,
    budget: Result<BudgetReport, Problems>,
    envelope: Result<EnvelopeReport, Problems>,
}

/// The budget and envelope view, with the reports of the design last shown.
#[derive(Default)]
pub struct BudgetView {
    cache: Option<Reports>,
    computations: u64,
}

impl BudgetView {
    /// A view with nothing computed yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// How many times the reports were computed (each design change once).
    pub fn computations(&self) -> u64 {
        self.computations
    }

    /// Recomputes the reports when `design` is not the one they were made of.
    fn refresh(&mut self, design: &Design) {
        let Self {
            cache,
            computations,
        } = self;
        if cache.as_ref().is_some_and(|r| r.design == *design) {
            return;
        }
        *computations += 1;
        *cache = Some(Reports {
            design: design.clone(),
            budget: weight_budget(design),
            envelope: rescue_envelope(design),
        });
    }

    /// Shows the view for `design` (the run is not needed: the budget and the envelope depend
    /// on the design only).
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        design: &Design,
        _run: Option<&airbag_core::Run>,
    ) -> BudgetCommand {
        self.refresh(design);
        let Self { cache, .. } = self;
        let Some(reports) = cache.as_ref() else {
            return BudgetCommand::None;
        };
        let mut edited = design.clone();
        CollapsingHeader::new("Budget and rescue inputs")
            .id_salt("budget_inputs")
            .default_open(true)
            .show(ui, |ui| {
                inputs_ui(
                    ui,
                    &mut edited,
                    reports.budget.as_ref().err(),
                    reports.envelope.as_ref().err(),
                );
            });
        match &reports.budget {
            Ok(b) => budget_ui(ui, b),
            Err(p) => problems_ui(ui, "The weight budget cannot be computed", p),
        }
        ui.separator();
        match &reports.envelope {
            Ok(e) => envelope_ui(ui, e),
            Err(p) => problems_ui(ui, "The rescue envelope cannot be computed", p),
        }
        if edited != *design {
            BudgetCommand::Edit(Box::new(edited))
        } else {
            BudgetCommand::None
        }
    }
}

/// The problems that stop a report, as text.
fn problems_ui(ui: &mut Ui, what: &str, problems: &Problems) {
    ui.colored_label(ERROR_COLOR, format!("⚠ {what}:"));
    for p in &problems.0 {
        ui.colored_label(ERROR_COLOR, format!("  {}: {}", p.path, p.message));
    }
}

/// The budget and rescue inputs, edited in place.
fn inputs_ui(ui: &mut Ui, d: &mut Design, budget: Option<&Problems>, rescue: Option<&Problems>) {
    let payload_mass = d.payload.mass_kg;
    Grid::new("budget_inputs_grid")
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            let b = &mut d.budget;
            ui.strong("Fabric");
            ui.end_row();
            Param::new("Areal density", "budget.fabric.areal_density_kg_m2", 0.01..=0.5)
                .name("Budget: fabric areal density")
                .unit("kg/m²")
                .decimals(4)
                .tooltip("ρ_A: fabric mass per area. MAKARO/L: 71.9 g/m² (2.7 kg on 37.55 m², section 1.13).")
                .show(ui, &mut b.fabric.areal_density_kg_m2, budget);
            Param::new("Thickness", "budget.fabric.thickness_m", 0.0001..=0.005)
                .name("Budget: fabric thickness")
                .unit("m")
                .decimals(5)
                .tooltip("t_f: fabric thickness, for the packed volume (0.82 mm, section 1.13).")
                .show(ui, &mut b.fabric.thickness_m, budget);
            Param::new("Seam allowance", "budget.seam_mass_allowance", 0.0..=0.5)
                .name("Budget: seam mass allowance")
                .decimals(3)
                .tooltip("Extra fabric mass for seams and reinforcements, as a fraction of the bare fabric mass.")
                .show(ui, &mut b.seam_mass_allowance, budget);
            Param::new("Fold allowance", "budget.fold_volume_allowance", 0.0..=1.0)
                .name("Budget: fold volume allowance")
                .decimals(3)
                .tooltip("Extra packed volume for folds and sewing, as a fraction of the fabric volume (0.10, section 1.13).")
                .show(ui, &mut b.fold_volume_allowance, budget);

            ui.strong("Inflation");
            ui.end_row();
            for (i, fan) in b.inflation.fans.iter_mut().enumerate() {
                let p = format!("budget.inflation.fans[{i}]");
                let n = &fan.name;
                Param::new("Fan power", format!("{p}.power_w"), 100.0..=30_000.0)
                    .name(format!("Budget: {n} power"))
                    .unit("W")
                    .log()
                    .tooltip("P: electric power of one EDF (9631 W, section 1.14).")
                    .show(ui, &mut fan.power_w, budget);
                Param::new("Fan thrust", format!("{p}.thrust_n"), 1.0..=500.0)
                    .name(format!("Budget: {n} thrust"))
                    .unit("N")
                    .log()
                    .tooltip("T: static thrust of one EDF (108 N, section 1.14). Flow speed v = 2P/T.")
                    .show(ui, &mut fan.thrust_n, budget);
                Param::new("Fan mass", format!("{p}.mass_kg"), 0.05..=5.0)
                    .name(format!("Budget: {n} mass"))
                    .unit("kg")
                    .decimals(3)
                    .tooltip("m_EDF: mass of one fan (0.7 kg, section 1.14).")
                    .show(ui, &mut fan.mass_kg, budget);
                Param::new("Fan diameter", format!("{p}.inner_diameter_m"), 0.02..=0.5)
                    .name(format!("Budget: {n} diameter"))
                    .unit("m")
                    .decimals(3)
                    .tooltip("D: inner duct diameter (0.120 m, section 1.14).")
                    .show(ui, &mut fan.inner_diameter_m, budget);
            }
            let mut per_bag = f64::from(b.inflation.default_fans_per_bag);
            Param::new("Fans per bag", "budget.inflation.default_fans_per_bag", 1.0..=10.0)
                .name("Budget: fans per bag")
                .integer()
                .tooltip("k: fans filling each bag not listed in budget.inflation.bags.")
                .show(ui, &mut per_bag, budget);
            b.inflation.default_fans_per_bag = per_bag.round().clamp(0.0, 1000.0) as u32;
            for (i, bag) in b.inflation.bags.iter_mut().enumerate() {
                let mut count = f64::from(bag.count);
                let label = format!("Fans ({})", bag.bag);
                Param::new(&label, format!("budget.inflation.bags[{i}].count"), 1.0..=10.0)
                    .name(format!("Budget: fans in {}", bag.bag))
                    .integer()
                    .tooltip("k: fans filling this bag.")
                    .show(ui, &mut count, budget);
                bag.count = count.round().clamp(0.0, 1000.0) as u32;
            }
            Param::new("Required fill time", "budget.inflation.required_time_s", 0.1..=20.0)
                .name("Budget: required fill time")
                .unit("s")
                .decimals(2)
                .tooltip("t_req: every bag must be full within this time (3 s, section 1.10).")
                .show(ui, &mut b.inflation.required_time_s, budget);

            ui.strong("Power");
            ui.end_row();
            Param::new("Voltage", "budget.power.voltage_v", 1.0..=200.0)
                .name("Budget: pack voltage")
                .unit("V")
                .tooltip("U: pack voltage of one EDF unit (72–78 V, section 1.14).")
                .show(ui, &mut b.power.voltage_v, budget);
            Param::new("Current", "budget.power.current_a", 1.0..=500.0)
                .name("Budget: current")
                .unit("A")
                .tooltip("I: current drawn by one EDF (150 A, section 1.14).")
                .show(ui, &mut b.power.current_a, budget);
            Param::new("Run time", "budget.power.run_time_s", 1.0..=600.0)
                .name("Budget: run time")
                .unit("s")
                .tooltip("t_run: run time the pack must supply (60 s, section 1.14).")
                .show(ui, &mut b.power.run_time_s, budget);
            Param::new("Cell voltage", "budget.power.cell_voltage_v", 1.0..=5.0)
                .name("Budget: cell voltage")
                .unit("V")
                .decimals(2)
                .tooltip("U_cell: voltage of one cell (4.2 V fully charged Li-po).")
                .show(ui, &mut b.power.cell_voltage_v, budget);
            Param::new("Cell mass", "budget.power.cell_mass_kg", 0.005..=1.0)
                .name("Budget: cell mass")
                .unit("kg")
                .decimals(3)
                .tooltip("m_cell: mass of one cell (0.060 kg, section 1.14).")
                .show(ui, &mut b.power.cell_mass_kg, budget);
            Param::new("Controller mass", "budget.power.controller_mass_kg", 0.01..=2.0)
                .name("Budget: controller mass")
                .unit("kg")
                .decimals(3)
                .tooltip("m_ESC: mass of one speed controller (0.15 kg, section 1.14).")
                .show(ui, &mut b.power.controller_mass_kg, budget);

            ui.strong("Totals");
            ui.end_row();
            Param::new("Covers", "budget.covers_mass_kg", 0.0..=50.0)
                .name("Budget: covers mass")
                .unit("kg")
                .tooltip("m_c: covers and installation equipment (≤ 5 kg, section 3).")
                .show(ui, &mut b.covers_mass_kg, budget);
            Param::new("Parachute system", "budget.parachute_system_mass_kg", 0.0..=100.0)
                .name("Budget: parachute system mass")
                .unit("kg")
                .tooltip("m_PRS: the parachute rescue system alone (12 kg, section 3).")
                .show(ui, &mut b.parachute_system_mass_kg, budget);
            Param::new("MTOW", "budget.mtow_kg", 50.0..=5000.0)
                .name("Budget: MTOW")
                .unit("kg")
                .log()
                .tooltip("m_TOW: maximum take-off mass; off: the payload mass.")
                .show_optional(ui, &mut b.mtow_kg, payload_mass, budget);
            Param::new("Max MTOW fraction", "budget.max_mtow_fraction", 0.0..=0.5)
                .name("Budget: max MTOW fraction")
                .decimals(3)
                .tooltip("Largest acceptable rescue-system share of m_TOW with the airbag (10 %, Knacke 1992).")
                .show_optional(ui, &mut b.max_mtow_fraction, 0.10, budget);

            let r = &mut d.rescue;
            ui.strong("Rescue parachute");
            ui.end_row();
            Param::new("Canopy area", "rescue.canopy.nominal_area_m2", 10.0..=1000.0)
                .name("Rescue: canopy area")
                .unit("m²")
                .log()
                .tooltip("S0: nominal canopy area (245 m² assumed).")
                .show(ui, &mut r.canopy.nominal_area_m2, rescue);
            Param::new("Canopy C_D", "rescue.canopy.drag_coefficient", 0.1..=2.0)
                .name("Rescue: canopy drag coefficient")
                .decimals(3)
                .tooltip("C_D0 on the nominal area (0.8, Knacke Table 5-1).")
                .show(ui, &mut r.canopy.drag_coefficient, rescue);
            Param::new("Fill constant", "rescue.canopy.fill_constant", 1.0..=20.0)
                .name("Rescue: fill constant")
                .decimals(2)
                .tooltip("n of t_f = n·D0/v (8, Knacke Table 5-6).")
                .show(ui, &mut r.canopy.fill_constant, rescue);
            Param::new("Airspeed", "rescue.activation.airspeed_mps", 0.0..=80.0)
                .name("Rescue: activation airspeed")
                .unit("m/s")
                .tooltip("V0: airspeed when the handle is pulled (18.06 m/s = 65 km/h).")
                .show(ui, &mut r.activation.airspeed_mps, rescue);
            Param::new("Extraction time", "rescue.activation.extraction_time_s", 0.0..=5.0)
                .name("Rescue: extraction time")
                .unit("s")
                .decimals(2)
                .tooltip("t_ls: time from the handle to line stretch (1.15 s).")
                .show(ui, &mut r.activation.extraction_time_s, rescue);
            Param::new("Aircraft drag area", "rescue.aircraft_drag_area_m2", 0.0..=5.0)
                .name("Rescue: aircraft drag area")
                .unit("m²")
                .decimals(3)
                .tooltip("(C_D·S)_ac of the airframe (0.5 m² assumed).")
                .show(ui, &mut r.aircraft_drag_area_m2, rescue);
        });
}

/// A name / value row whose value label is named by the name label (for screen readers and
/// tests: the value is the node's accessible value).
fn row(ui: &mut Ui, name: &str, value: String, color: Option<Color32>, tooltip: &str) {
    let name_response = ui.label(name).on_hover_text(tooltip);
    let text = match color {
        Some(c) => RichText::new(&value).color(c).strong(),
        None => RichText::new(&value).strong(),
    };
    let response = ui
        .label(text)
        .on_hover_text(tooltip)
        .labelled_by(name_response.id);
    ui.ctx()
        .accesskit_node_builder(response.id, |node| node.set_value(value));
    ui.end_row();
}

/// Every item of `sheet` over its limit, in red, so none hides in a collapsed worksheet.
fn over_limit_ui(ui: &mut Ui, sheet: &Worksheet) {
    for item in sheet.items.iter().filter(|i| i.over_limit) {
        let limit = item.limit.as_ref().map_or(String::new(), |l| {
            let op = match l.kind {
                LimitKind::AtMost => "≤",
                LimitKind::AtLeast => "≥",
            };
            format!(
                " (limit {op} {}: {})",
                worksheet::value_text(l.value, &item.unit),
                l.source
            )
        });
        ui.colored_label(
            ERROR_COLOR,
            format!(
                "⚠ Over limit: {} = {}{limit}",
                item.name,
                worksheet::value_text(item.value, &item.unit)
            ),
        )
        .on_hover_text(&item.formula);
    }
}

/// `kg` with three significant digits.
fn kg(x: f64) -> String {
    format!("{} kg", format_sig(x, 3))
}

/// The masses, fill times, totals and worksheet of the budget.
fn budget_ui(ui: &mut Ui, b: &BudgetReport) {
    ui.strong("Masses");
    mass_chart(ui, b);
    ui.strong("Fill time per bag");
    Grid::new("budget_fill_grid")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            for f in &b.bags {
                let color = if f.in_time { PASS } else { ERROR_COLOR };
                let mark = if f.in_time { "✔" } else { "✖" };
                row(
                    ui,
                    &format!("Fill time {}", f.bag),
                    format!(
                        "{mark} {} s ≤ {} s ({} × {}, {} m³)",
                        format_sig(f.fill_time_s, 3),
                        format_sig(b.required_time_s, 3),
                        f.fans,
                        f.fan,
                        format_sig(f.volume_m3, 3)
                    ),
                    Some(color),
                    "Eq. 9: t = V·ρ/(k·ṁ), against the required fill time (section 1.10).",
                );
            }
        });
    ui.strong("Totals");
    let over = b
        .sheet
        .get("mtow_fraction_after")
        .is_some_and(|i| i.over_limit);
    Grid::new("budget_totals_grid")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            row(
                ui,
                "Fabric",
                format!(
                    "{} ({} m²)",
                    kg(b.fabric_mass_kg),
                    format_sig(b.fabric_area_m2, 4)
                ),
                None,
                "m_f = ρ_A·A_f·(1 + seam allowance)",
            );
            row(
                ui,
                "Inflation system",
                kg(b.inflation_mass_kg),
                None,
                "fans, batteries and speed controllers",
            );
            row(
                ui,
                "Covers",
                kg(b.covers_mass_kg),
                None,
                "covers and installation equipment",
            );
            row(
                ui,
                "Airbag system mass",
                kg(b.total_mass_kg),
                None,
                "m_sys = m_f + m_i + m_c (section 3)",
            );
            row(ui, "MTOW", kg(b.mtow_kg), None, "maximum take-off mass");
            row(
                ui,
                "MTOW fraction before",
                format!("{:.2} %", 100.0 * b.mtow_fraction_before),
                None,
                "parachute rescue system alone / MTOW",
            );
            row(
                ui,
                "MTOW fraction after",
                match fraction_limit(b) {
                    Some(l) if over => format!(
                        "{:.2} % ✖ over {:.1} %",
                        100.0 * b.mtow_fraction_after,
                        100.0 * l
                    ),
                    Some(l) => format!(
                        "{:.2} % ✔ ≤ {:.1} %",
                        100.0 * b.mtow_fraction_after,
                        100.0 * l
                    ),
                    None => format!("{:.2} %", 100.0 * b.mtow_fraction_after),
                },
                Some(if over { ERROR_COLOR } else { PASS }),
                "(parachute + airbag system) / MTOW, against budget.max_mtow_fraction",
            );
            row(
                ui,
                "Packed volume",
                format!("{} m³", format_sig(b.packed_volume_m3, 3)),
                None,
                "fabric volume plus the fold allowance",
            );
        });
    over_limit_ui(ui, &b.sheet);
    CollapsingHeader::new(format!("Budget worksheet ({} items)", b.sheet.items.len()))
        .id_salt("budget_sheet")
        .default_open(false)
        .show(ui, |ui| worksheet::show(ui, &b.sheet, "budget_sheet"));
}

/// The MTOW-fraction limit of the budget, if it sets one.
fn fraction_limit(b: &BudgetReport) -> Option<f64> {
    b.sheet
        .get("mtow_fraction_after")
        .and_then(|i| i.limit.as_ref())
        .map(|l| l.value)
}

/// The stacked bar of the rescue-system masses: the parachute alone, and with the airbag.
fn mass_chart(ui: &mut Ui, b: &BudgetReport) {
    let parts: [(&str, f64, f64, Color32); 6] = [
        (
            "parachute system",
            b.parachute_system_mass_kg,
            b.parachute_system_mass_kg,
            Color32::from_rgb(0x8a, 0x8a, 0x8a),
        ),
        (
            "fabric",
            0.0,
            b.fabric_mass_kg,
            Color32::from_rgb(0x4e, 0x9a, 0xf0),
        ),
        (
            "fans",
            0.0,
            b.fans_mass_kg,
            Color32::from_rgb(0xf0, 0xa0, 0x3c),
        ),
        (
            "batteries",
            0.0,
            b.batteries_mass_kg,
            Color32::from_rgb(0xe0, 0x5a, 0x5a),
        ),
        (
            "controllers",
            0.0,
            b.controllers_mass_kg,
            Color32::from_rgb(0xb0, 0x6c, 0xe0),
        ),
        (
            "covers",
            0.0,
            b.covers_mass_kg,
            Color32::from_rgb(0x5c, 0xd6, 0x7a),
        ),
    ];
    let mut charts: Vec<BarChart> = Vec::new();
    for (name, alone, with, color) in parts {
        let bars = vec![
            Bar::new(0.0, alone).name(format!("{name}: {}", kg(alone))),
            Bar::new(1.0, with).name(format!("{name}: {}", kg(with))),
        ];
        let chart = BarChart::new(name, bars).color(color).width(0.6);
        let refs: Vec<&BarChart> = charts.iter().collect();
        let chart = chart.stack_on(&refs);
        charts.push(chart);
    }
    let limit = fraction_limit(b).map(|f| f * b.mtow_kg);
    // The bars stand at x = 0 and 1 (±0.3); the x range runs on to 2.6 so that the legend, in
    // the top right corner, sits beside the bars instead of on them.
    Plot::new("budget_mass_chart")
        .height(200.0)
        .legend(Legend::default().position(Corner::RightTop))
        .allow_drag(false)
        .allow_scroll(false)
        .include_x(-0.5)
        .include_x(2.6)
        .include_y(0.0)
        .y_axis_label("mass (kg)")
        .x_axis_formatter(|mark, _| match mark.value {
            v if v.abs() < 1e-9 => "parachute alone".into(),
            v if (v - 1.0).abs() < 1e-9 => "with the airbag".into(),
            _ => String::new(),
        })
        .show(ui, |plot| {
            for chart in charts {
                plot.bar_chart(chart);
            }
            if let Some(m) = limit {
                plot.hline(HLine::new("MTOW limit", m).color(ERROR_COLOR));
            }
        });
}

/// What sets the minimum height with the airbag, for people.
fn limiter_text(l: Limiter) -> &'static str {
    match l {
        Limiter::ImpactSpeed => "the impact speed reaches the airbag's survivable speed",
        Limiter::AirbagInflation => "the aircraft would hit before the airbag is full",
        Limiter::ParachuteAlone => "the parachute alone makes the impact survivable first",
        Limiter::Nothing => "every height is survivable",
    }
}

/// A height or "not reached".
fn height(h: Option<f64>) -> String {
    h.map_or("not reached".into(), |h| format!("{} m", format_sig(h, 4)))
}

/// The envelope plot and its summary.
fn envelope_ui(ui: &mut Ui, e: &EnvelopeReport) {
    ui.strong("Rescue envelope");
    let all: Vec<[f64; 2]> = e
        .curve
        .iter()
        .map(|p| [p.height_m, p.vertical_speed_mps])
        .collect();
    let with: Vec<[f64; 2]> = e
        .curve
        .iter()
        .filter(|p| e.airbag_ready_time_s.is_none_or(|t| p.time_s >= t))
        .map(|p| [p.height_m, p.vertical_speed_mps])
        .collect();
    Plot::new("envelope_plot")
        .height(260.0)
        .legend(Legend::default())
        .include_y(0.0)
        .x_axis_label("activation height (m)")
        .y_axis_label("vertical impact speed (m/s)")
        .show(ui, |plot| {
            plot.line(Line::new("without the airbag", PlotPoints::new(all)).width(2.0));
            plot.line(
                Line::new("with the airbag (full at impact)", PlotPoints::new(with))
                    .width(2.0)
                    .color(PASS),
            );
            plot.hline(
                HLine::new(
                    "survivable without the airbag",
                    e.survivable_speed_without_airbag_mps,
                )
                .color(Color32::from_rgb(0xf0, 0xa0, 0x3c)),
            );
            plot.hline(
                HLine::new(
                    "survivable with the airbag",
                    e.survivable_speed_with_airbag_mps,
                )
                .color(PASS),
            );
            if let Some(h) = e.min_activation_height_without_airbag_m {
                plot.vline(
                    VLine::new("minimum height without the airbag", h)
                        .color(Color32::from_rgb(0xf0, 0xa0, 0x3c)),
                );
            }
            if let Some(h) = e.min_activation_height_with_airbag_m {
                plot.vline(VLine::new("minimum height with the airbag", h).color(PASS));
            }
        });
    Grid::new("envelope_grid")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            row(ui, "Minimum height without the airbag", height(e.min_activation_height_without_airbag_m), None, "Lowest activation height at which the parachute alone brings the vertical impact speed within the survivable speed without the airbag (paper: 110 m, Figure 1b).");
            row(ui, "Minimum height with the airbag", height(e.min_activation_height_with_airbag_m), None, limiter_text(e.with_airbag_limited_by));
            if let (Some(r), Some(f)) = (e.reduction_m, e.reduction_fraction) {
                row(ui, "Height reduction", format!("{} m ({:.1} %)", format_sig(r, 4), 100.0 * f), None, "H_without − H_with (the paper's claim: at least 10 %).");
            }
            row(ui, "Limited by", limiter_text(e.with_airbag_limited_by).to_owned(), None, "What sets the minimum height with the airbag.");
            row(ui, "Descent speed", format!("{} m/s", format_sig(e.descent_speed_mps, 4)), None, "Steady descent speed under the full canopy v_d.");
            row(ui, "Survivable speeds", format!("{} m/s without, {} m/s with the airbag", format_sig(e.survivable_speed_without_airbag_mps, 3), format_sig(e.survivable_speed_with_airbag_mps, 3)), None, "Vertical impact speeds taken as survivable.");
            if let Some(t) = e.airbag_ready_time_s {
                row(ui, "Airbag ready", format!("{} s after activation ({} m lost)", format_sig(t, 3), e.height_lost_until_airbag_ready_m.map_or("?".into(), |h| format_sig(h, 3))), None, "When every bag is full, counted from activation.");
            }
            row(ui, "Canopy fill time", format!("{} s at {} m/s", format_sig(e.fill_time_s, 3), format_sig(e.line_stretch_speed_mps, 3)), None, "t_f = n·D0/v at line stretch (Eq. 1).");
            row(ui, "Peak opening load", format!("{} g at {} s", format_sig(e.peak_opening_load_g, 3), format_sig(e.peak_opening_load_time_s, 3)), None, "Largest aerodynamic load during the deployment.");
        });
    for w in &e.warnings {
        ui.colored_label(Color32::from_rgb(0xff, 0xc0, 0x40), format!("⚠ {w}"));
    }
    over_limit_ui(ui, &e.sheet);
    CollapsingHeader::new(format!(
        "Envelope worksheet ({} items)",
        e.sheet.items.len()
    ))
    .id_salt("envelope_sheet")
    .default_open(false)
    .show(ui, |ui| worksheet::show(ui, &e.sheet, "envelope_sheet"));
}

impl ToolWindow for BudgetView {
    type Command = BudgetCommand;
    const TOOL: Tool = Tool::Budget;

    fn name(&self) -> &'static str {
        "Weight budget and rescue envelope"
    }

    fn ui(&mut self, ui: &mut Ui, input: &ToolInput<'_>) -> BudgetCommand {
        BudgetView::ui(self, ui, input.design, None)
    }

    fn commands(command: BudgetCommand) -> Vec<Command> {
        match command {
            BudgetCommand::Edit(d) => vec![Command::EditDesign(d)],
            BudgetCommand::None => Vec::new(),
        }
    }
}
