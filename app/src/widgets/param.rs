//! One editable design parameter: a label, a slider, an exact number field with its unit, a
//! tooltip, and the validation message for its field path.

use airbag_core::Problems;
use airbag_core::document::catalog::{Entry, Scale, Slot};
use egui::{Color32, DragValue, Response, RichText, Slider, SliderClamping, Ui};
use std::ops::RangeInclusive;

/// Colour of validation messages and invalid fields.
pub const ERROR_COLOR: Color32 = Color32::from_rgb(0xff, 0x6b, 0x5e);

/// The description of one parameter row in the editor grid.
#[must_use = "call .show()"]
pub struct Param<'a> {
    label: &'a str,
    name: String,
    unit: &'a str,
    range: RangeInclusive<f64>,
    tooltip: &'a str,
    path: String,
    logarithmic: bool,
    decimals: Option<usize>,
    integer: bool,
}

impl<'a> Param<'a> {
    /// A parameter shown as `label`, validated at field `path`, with the slider over `range`.
    /// The accessible name of its slider and number field is `label` unless [`Self::name`]
    /// gives a longer unique one.
    pub fn new(label: &'a str, path: impl Into<String>, range: RangeInclusive<f64>) -> Self {
        Self {
            label,
            name: label.to_owned(),
            unit: "",
            range,
            tooltip: "",
            path: path.into(),
            logarithmic: false,
            decimals: None,
            integer: false,
        }
    }

    /// The row of parameter-table entry `e` at field `path`, with accessible name `name`:
    /// its label, range, unit, tooltip, slider scale and decimals.
    pub fn entry(e: &Entry, path: impl Into<String>, name: impl Into<String>) -> Self {
        let i = e.info();
        let p = Self::new(&i.label, path, i.min..=i.max)
            .name(name)
            .unit(&i.unit)
            .tooltip(&i.tooltip);
        let p = match i.scale {
            Scale::Linear => p,
            Scale::Logarithmic => p.log(),
            Scale::LogarithmicInteger => p.log().integer(),
        };
        match i.decimals {
            Some(d) => p.decimals(d),
            None => p,
        }
    }

    /// Shows the row for `slot`: a number, an optional number (switched on at `on`) or a
    /// count (edited as a whole number).
    pub fn show_slot(
        self,
        ui: &mut Ui,
        slot: Slot<'_>,
        on: f64,
        problems: Option<&Problems>,
    ) -> Response {
        match slot {
            Slot::Value(v) => self.show(ui, v, problems),
            Slot::Optional(v) => self.show_optional(ui, v, on, problems),
            Slot::Count(n) => {
                let mut x = *n as f64;
                let r = self.show(ui, &mut x, problems);
                if r.changed() {
                    Slot::Count(n).set(x);
                }
                r
            }
        }
    }

    /// A unique accessible name, e.g. `main/burst: Area`.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The unit shown after the number.
    pub fn unit(mut self, unit: &'a str) -> Self {
        self.unit = unit;
        self
    }

    /// What the parameter is and how it moves the result.
    pub fn tooltip(mut self, tooltip: &'a str) -> Self {
        self.tooltip = tooltip;
        self
    }

    /// A logarithmic slider, for values spanning decades.
    pub fn log(mut self) -> Self {
        self.logarithmic = true;
        self
    }

    /// Decimals shown in the number field.
    pub fn decimals(mut self, decimals: usize) -> Self {
        self.decimals = Some(decimals);
        self
    }

    /// Whole numbers only.
    pub fn integer(mut self) -> Self {
        self.integer = true;
        self.decimals = Some(0);
        self
    }

    /// Shows the row (three grid cells and `end_row`, plus a message row if invalid).
    /// Returns the union of the slider's and the field's responses.
    pub fn show(self, ui: &mut Ui, value: &mut f64, problems: Option<&Problems>) -> Response {
        let hover = self.hover_text();
        let label = self.label_text(problems);
        ui.label(label).on_hover_text(&hover);
        self.value_cells(ui, value, problems, &hover)
    }

    /// Shows an optional parameter: a checkbox in the label cell switches it on (to `default`)
    /// or off.
    pub fn show_optional(
        self,
        ui: &mut Ui,
        value: &mut Option<f64>,
        default: f64,
        problems: Option<&Problems>,
    ) -> Response {
        let hover = self.hover_text();
        let label = self.label_text(problems);
        let mut on = value.is_some();
        let check = ui
            .checkbox(&mut on, label)
            .accessible_name(format!("{} enabled", self.name))
            .on_hover_text(&hover);
        if check.changed() {
            *value = on.then_some(value.unwrap_or(default));
        }
        match value {
            Some(v) => check.union(self.value_cells(ui, v, problems, &hover)),
            None => {
                ui.label(RichText::new("off").weak()).on_hover_text(&hover);
                ui.label("");
                ui.end_row();
                check
            }
        }
    }

    fn label_text(&self, problems: Option<&Problems>) -> RichText {
        if problems.and_then(|p| p.at(&self.path)).is_some() {
            RichText::new(self.label).color(ERROR_COLOR)
        } else {
            RichText::new(self.label)
        }
    }

    /// The tooltip: the explanation, the slider range and the field path.
    fn hover_text(&self) -> String {
        format!(
            "{}\n\nSlider {} – {} {}; type any value in the field.\nField: {}",
            self.tooltip,
            self.range.start(),
            self.range.end(),
            self.unit,
            self.path
        )
    }

    fn value_cells(
        self,
        ui: &mut Ui,
        value: &mut f64,
        problems: Option<&Problems>,
        hover: &str,
    ) -> Response {
        let Self {
            name,
            unit,
            range,
            path,
            logarithmic,
            decimals,
            integer,
            ..
        } = self;
        let mut slider = Slider::new(value, range.clone())
            .show_value(false)
            .clamping(SliderClamping::Never)
            .logarithmic(logarithmic)
            .smart_aim(true);
        if integer {
            slider = slider.integer();
        }
        let slider_response = ui
            .add(slider)
            .accessible_name(name.clone())
            .on_hover_text(hover);

        let mut drag = DragValue::new(value)
            .speed(drag_speed(&range, logarithmic))
            .update_while_editing(false);
        if !unit.is_empty() {
            drag = drag.suffix(format!(" {unit}"));
        }
        drag = match decimals {
            Some(d) => drag
                .max_decimals(d)
                .min_decimals(if integer { 0 } else { d.min(2) }),
            None => drag.max_decimals(6),
        };
        let field_response = ui.add(drag).accessible_name(name).on_hover_text(hover);
        ui.end_row();
        if let Some(problem) = problems.and_then(|p| p.at(&path)) {
            message_row(ui, &problem.message);
        }
        slider_response.union(field_response)
    }
}

/// The row of table entry `e` for `slot` at field `path`, named `name` (see [`Param::entry`]).
pub fn entry_row(
    ui: &mut Ui,
    e: &Entry,
    path: impl Into<String>,
    name: impl Into<String>,
    slot: Slot<'_>,
    problems: Option<&Problems>,
) -> Response {
    let on = e.info().on.unwrap_or(e.info().min);
    Param::entry(e, path, name).show_slot(ui, slot, on, problems)
}

/// A grid row with an empty first cell and a validation message.
pub fn message_row(ui: &mut Ui, message: &str) {
    ui.label("");
    ui.add(
        egui::Label::new(
            RichText::new(format!("⚠ {message}"))
                .color(ERROR_COLOR)
                .small(),
        )
        .wrap(),
    );
    ui.end_row();
}

/// Drag speed of the number field: a few hundred pixels across the slider range.
fn drag_speed(range: &RangeInclusive<f64>, logarithmic: bool) -> f64 {
    let span = (range.end() - range.start()).abs();
    if logarithmic {
        (range.start().abs().max(span * 1e-4)) * 0.5
    } else {
        span / 500.0
    }
}
