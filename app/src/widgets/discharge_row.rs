//! The discharge-coefficient row the vents and the links share: a combo of the models and,
//! for a constant, its slider.

use crate::widgets::param::entry_row;
use airbag_core::document::catalog::{self, Slot};
use airbag_core::{DischargeModel, Problems};
use egui::Ui;

/// The combo's tooltip.
const CD_TIP: &str = "Discharge coefficient model of this orifice: how much of the ideal orifice flow gets through. Higher c_D passes more gas: lower peak pressure.";

/// The discharge model combo and, for a constant, its value.
pub fn discharge_row(
    ui: &mut Ui,
    name: &str,
    path: &str,
    model: &mut DischargeModel,
    problems: Option<&Problems>,
) {
    ui.label("c_D model").on_hover_text(CD_TIP);
    let index = model.index();
    egui::ComboBox::from_id_salt(("cd", name))
        .selected_text(DischargeModel::NAMES[index])
        .width(150.0)
        .show_ui(ui, |ui| {
            for (k, label) in DischargeModel::NAMES.iter().enumerate() {
                if ui.selectable_label(k == index, *label).clicked() && k != index {
                    *model = discharge_of(k, model);
                }
            }
        })
        .response
        .on_hover_text(CD_TIP);
    ui.label("");
    ui.end_row();
    if let DischargeModel::Constant(cd) = model {
        entry_row(
            ui,
            &catalog::DISCHARGE,
            path,
            name,
            Slot::Value(cd),
            problems,
        );
    }
}

/// The model with index `k` in [`DischargeModel::NAMES`], keeping a constant's value.
fn discharge_of(k: usize, old: &DischargeModel) -> DischargeModel {
    match k {
        0 => DischargeModel::Constant(match old {
            DischargeModel::Constant(c) => *c,
            _ => 0.8,
        }),
        1 => DischargeModel::Browning,
        2 => DischargeModel::PerryThinPlate,
        _ => DischargeModel::PaperEq10,
    }
}
