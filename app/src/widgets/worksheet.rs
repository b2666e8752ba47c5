//! A core [`Worksheet`] as a table: items grouped, each with its value and unit, limit,
//! formula and inputs, the paper's figure, and the source and note on hover. Items over a
//! limit are red.

use crate::widgets::param::ERROR_COLOR;
use crate::widgets::units::format_sig;
use airbag_core::sizing::worksheet::{Item, LimitKind, Worksheet};
use egui::{CollapsingHeader, Grid, RichText, Ui};

/// Shows every item of `sheet`, one collapsible section per group, then its notes. `id_salt`
/// keeps the grids of two sheets on one screen apart.
pub fn show(ui: &mut Ui, sheet: &Worksheet, id_salt: &str) {
    let mut groups: Vec<&str> = Vec::new();
    for item in &sheet.items {
        if !groups.contains(&item.group.as_str()) {
            groups.push(&item.group);
        }
    }
    for group in groups {
        let title = if group.is_empty() { "Items" } else { group };
        CollapsingHeader::new(title)
            .id_salt((id_salt, group))
            .default_open(true)
            .show(ui, |ui| {
                Grid::new((id_salt, group, "grid"))
                    .num_columns(5)
                    .striped(true)
                    .show(ui, |ui| {
                        ui.strong("Item");
                        ui.strong("Value");
                        ui.strong("Limit");
                        ui.strong("Formula and inputs");
                        ui.strong("Paper");
                        ui.end_row();
                        for item in sheet.items.iter().filter(|i| i.group == group) {
                            item_row(ui, item);
                        }
                    });
            });
    }
    for note in &sheet.notes {
        ui.label(RichText::new(note).small().weak());
    }
}

/// The text of a value with its unit.
pub fn value_text(value: f64, unit: &str) -> String {
    if unit.is_empty() || unit == "-" {
        format_sig(value, 4)
    } else {
        format!("{} {unit}", format_sig(value, 4))
    }
}

/// One item: five cells. The value label is named by the item's name for screen readers (and
/// tests), its text is the node's accessible value.
fn item_row(ui: &mut Ui, item: &Item) {
    let mut hover = format!("Source: {}", item.source);
    if !item.note.is_empty() {
        hover.push_str("\n\n");
        hover.push_str(&item.note);
    }
    let name = if item.over_limit {
        RichText::new(format!("⚠ {}", item.name)).color(ERROR_COLOR)
    } else {
        RichText::new(&item.name)
    };
    let name_response = ui.label(name).on_hover_text(&hover);
    let value = value_text(item.value, &item.unit);
    let text = if item.over_limit {
        RichText::new(&value).color(ERROR_COLOR).strong()
    } else {
        RichText::new(&value).strong()
    };
    let value_response = ui
        .label(text)
        .on_hover_text(&hover)
        .labelled_by(name_response.id);
    ui.ctx()
        .accesskit_node_builder(value_response.id, |node| node.set_value(value));
    match &item.limit {
        Some(limit) => {
            let op = match limit.kind {
                LimitKind::AtMost => "≤",
                LimitKind::AtLeast => "≥",
            };
            let text = format!("{op} {}", value_text(limit.value, &item.unit));
            let text = if item.over_limit {
                RichText::new(text).color(ERROR_COLOR)
            } else {
                RichText::new(text)
            };
            ui.label(text).on_hover_text(&limit.source);
        }
        None => {
            ui.label("");
        }
    }
    let inputs = item
        .inputs
        .iter()
        .map(|i| format!("{} = {}", i.symbol, value_text(i.value, &i.unit)))
        .collect::<Vec<_>>()
        .join(", ");
    let inputs_hover = item
        .inputs
        .iter()
        .map(|i| format!("{}: {}", i.symbol, i.name))
        .collect::<Vec<_>>()
        .join("\n");
    ui.vertical(|ui| {
        ui.label(RichText::new(&item.formula).monospace());
        if !inputs.is_empty() {
            ui.label(RichText::new(inputs).small().weak())
                .on_hover_text(inputs_hover);
        }
    });
    match (item.paper_value, item.deviation_from_paper()) {
        (Some(p), Some(dev)) => {
            ui.label(format!(
                "{} ({:+.1} %)",
                value_text(p, &item.unit),
                dev * 100.0
            ));
        }
        (Some(p), None) => {
            ui.label(value_text(p, &item.unit));
        }
        _ => {
            ui.label("");
        }
    }
    ui.end_row();
}
