//! The side view: the payload on its bags, to scale, compressing as the time cursor plays or
//! is scrubbed. The bags are coloured by gauge pressure. A rigid-body run is drawn by
//! [`crate::widgets::landing_view`] instead (side and front views with the attitude).

use crate::state::Command;
use crate::widgets::sample;
use crate::widgets::units::{Unit, format_sig};
use airbag_core::{Design, Run, Shape};
use egui::{
    Align2, Color32, FontId, Pos2, Rect, Sense, Shape as Paint, Stroke, Ui, Vec2, pos2, vec2,
};
use std::f64::consts::PI;

/// Playback state of the animation.
#[derive(Clone, Debug)]
pub struct Animation {
    /// Playing.
    pub playing: bool,
    /// Simulated seconds per real second.
    pub speed: f64,
    /// Start again at the end.
    pub looping: bool,
}

impl Default for Animation {
    fn default() -> Self {
        Self {
            playing: false,
            speed: 0.05,
            looping: true,
        }
    }
}

/// Playback speeds offered.
const SPEEDS: [(f64, &str); 5] = [
    (0.01, "1/100×"),
    (0.05, "1/20×"),
    (0.2, "1/5×"),
    (1.0, "1×"),
    (0.002, "1/500×"),
];

impl Animation {
    /// Advances the cursor by the frame's time when playing; returns the new cursor, if moved.
    pub fn advance(&mut self, dt: f64, cursor: f64, t_end: f64) -> Option<f64> {
        if !self.playing || t_end <= 0.0 {
            return None;
        }
        let mut t = cursor + dt * self.speed;
        if t >= t_end {
            if self.looping {
                t = 0.0;
            } else {
                t = t_end;
                self.playing = false;
            }
        }
        Some(t)
    }

    /// Shows the controls and the side view of `run` at `cursor` (s).
    pub fn ui(&mut self, ui: &mut Ui, design: &Design, run: &Run, cursor: f64) -> Vec<Command> {
        let Self {
            playing,
            speed,
            looping,
        } = self;
        let mut commands = Vec::new();
        let t_end = run
            .summary
            .end_time_s
            .max(run.trace.time_s.last().copied().unwrap_or(0.0));
        ui.horizontal(|ui| {
            let label = if *playing { "⏸" } else { "▶" };
            if ui
                .button(label)
                .on_hover_text("Play or pause the animation (Space)")
                .clicked()
            {
                commands.push(Command::TogglePlay);
            }
            if ui.button("⏮").on_hover_text("Back to touch-down").clicked() {
                commands.push(Command::SetCursor(0.0));
            }
            let mut t_ms = cursor * 1e3;
            let slider = egui::Slider::new(&mut t_ms, 0.0..=(t_end * 1e3).max(1e-3))
                .suffix(" ms")
                .max_decimals(2)
                .clamping(egui::SliderClamping::Always);
            if ui
                .add(slider)
                .accessible_name("Time cursor")
                .on_hover_text("Scrub through the stroke; the plots' cursor follows.")
                .changed()
            {
                commands.push(Command::SetCursor(t_ms / 1e3));
            }
        });
        ui.horizontal(|ui| {
            ui.label("Speed");
            let current = SPEEDS
                .iter()
                .find(|(s, _)| (s - *speed).abs() < 1e-12)
                .map_or("custom", |(_, n)| n);
            egui::ComboBox::from_id_salt("anim_speed")
                .selected_text(current)
                .width(70.0)
                .show_ui(ui, |ui| {
                    for (s, name) in SPEEDS {
                        ui.selectable_value(speed, s, name);
                    }
                })
                .response
                .on_hover_text("Slow motion: the stroke lasts a few tenths of a second.");
            ui.checkbox(looping, "Loop");
        });
        if run.trace.landing.is_some() {
            crate::widgets::landing_view::draw(ui, design, run, cursor);
        } else {
            draw(ui, design, run, cursor);
        }
        commands
    }
}

/// The cross-section outline of a bag of initial height `h0` squashed to `h`, in metres:
/// width at the base, width of the top contact patch and the corner radius.
struct Section {
    base: f64,
    top: f64,
    radius: f64,
}

/// The section at height `h`, following each shape's constant-perimeter law.
fn section(shape: &Shape, h: f64) -> Section {
    let h0 = shape.initial_height();
    let h = h.clamp(0.0, h0);
    match shape {
        Shape::Box { length_m, .. } => Section {
            base: *length_m,
            top: *length_m,
            radius: 0.0,
        },
        Shape::VerticalCylinder { diameter_m, .. } => Section {
            base: *diameter_m,
            top: *diameter_m,
            radius: 0.0,
        },
        // Flat patches of width π(D − h)/2 top and bottom, half-circle ends of radius h/2.
        Shape::HorizontalCylinder { diameter_m, .. } => {
            let flat = PI * (diameter_m - h) / 2.0;
            Section {
                base: flat + h,
                top: flat + h,
                radius: h / 2.0,
            }
        }
        // Flat top f = (R − h)(1 + π/2), quarter circles of radius h, base f + 2h.
        Shape::Semicylinder { radius_m, .. } => {
            let f = (radius_m - h) * (1.0 + PI / 2.0);
            Section {
                base: f + 2.0 * h,
                top: f,
                radius: h,
            }
        }
        Shape::Pillow {
            diameter_m,
            height_m,
        } => {
            let a = diameter_m / 2.0 - height_m / 2.0 + PI * (height_m - h) / 4.0;
            Section {
                base: 2.0 * a + h,
                top: 2.0 * a + h,
                radius: h / 2.0,
            }
        }
        Shape::Table { .. } => {
            let w = (shape.initial_volume() / h0.max(1e-9)).sqrt();
            Section {
                base: w,
                top: w,
                radius: 0.0,
            }
        }
    }
}

/// The widest a bag gets over its stroke (m).
fn max_width(shape: &Shape) -> f64 {
    let h0 = shape.initial_height();
    (0..=10)
        .map(|k| section(shape, h0 * k as f64 / 10.0).base)
        .fold(0.0, f64::max)
}

/// Pressure colour: blue at ambient to red at `p_max`.
fn pressure_color(p: f64, p_max: f64) -> Color32 {
    let x = if p_max > 0.0 {
        (p / p_max).clamp(0.0, 1.0) as f32
    } else {
        0.0
    };
    let lerp = |a: f32, b: f32| (a + (b - a) * x) as u8;
    Color32::from_rgb(lerp(60.0, 235.0), lerp(110.0, 70.0), lerp(200.0, 50.0))
}

/// The outline of a section standing on `ground_y` at centre `cx`, in screen points.
fn outline(s: &Section, h: f64, cx: f32, ground_y: f32, scale: f32) -> Vec<Pos2> {
    let px = |x: f64| x as f32 * scale;
    let hh = px(h);
    let (b, t) = (px(s.base), px(s.top));
    let r = px(s.radius).min(hh);
    let mut pts = Vec::new();
    let arc = |pts: &mut Vec<Pos2>, c: Pos2, r: f32, a0: f32, a1: f32| {
        for k in 0..=12 {
            let a = a0 + (a1 - a0) * k as f32 / 12.0;
            pts.push(pos2(c.x + r * a.cos(), c.y - r * a.sin()));
        }
    };
    if r <= 0.0 {
        pts.extend([
            pos2(cx - b / 2.0, ground_y),
            pos2(cx + b / 2.0, ground_y),
            pos2(cx + t / 2.0, ground_y - hh),
            pos2(cx - t / 2.0, ground_y - hh),
        ]);
    } else if (s.base - s.top).abs() < 1e-9 {
        // Stadium: flat top and bottom, round ends of radius h/2.
        let half = (b / 2.0 - r).max(0.0);
        let mid = ground_y - hh / 2.0;
        arc(
            &mut pts,
            pos2(cx + half, mid),
            r,
            -std::f32::consts::FRAC_PI_2,
            std::f32::consts::FRAC_PI_2,
        );
        arc(
            &mut pts,
            pos2(cx - half, mid),
            r,
            std::f32::consts::FRAC_PI_2,
            3.0 * std::f32::consts::FRAC_PI_2,
        );
    } else {
        // Semicylinder: flat base, flat top, quarter circles of radius h at the sides.
        let half = t / 2.0;
        pts.push(pos2(cx - half - r, ground_y));
        pts.push(pos2(cx + half + r, ground_y));
        arc(
            &mut pts,
            pos2(cx + half, ground_y),
            r,
            0.0,
            std::f32::consts::FRAC_PI_2,
        );
        arc(
            &mut pts,
            pos2(cx - half, ground_y),
            r,
            std::f32::consts::FRAC_PI_2,
            std::f32::consts::PI,
        );
    }
    pts
}

fn draw(ui: &mut Ui, design: &Design, run: &Run, t: f64) {
    let tr = &run.trace;
    let ts = &tr.time_s;
    let h = sample::at(ts, &tr.height_m, t).unwrap_or_else(|| design.initial_height());
    let v = sample::at(ts, &tr.velocity_mps, t).unwrap_or(0.0);
    let n = sample::at(ts, &tr.accel_g, t).unwrap_or(0.0);
    let h0 = design.initial_height().max(1e-6);
    let gap = 0.15 * h0;
    let widths: Vec<f64> = design.bags.iter().map(|b| max_width(&b.shape)).collect();
    let total_w = widths.iter().sum::<f64>() + gap * (widths.len().saturating_sub(1)) as f64;
    let block_h = 0.35 * h0;
    let (margin, label_h, top_h) = (12.0, 30.0, 22.0);
    let width = ui.available_width().max(100.0);
    let scale = ((f64::from(width - 2.0 * margin) / (total_w + 2.0 * gap))
        .min(200.0 / (h0 + block_h))) as f32;
    let height = (h0 + block_h) as f32 * scale + top_h + label_h + margin;
    let (response, painter) = ui.allocate_painter(vec2(width, height.max(120.0)), Sense::hover());
    let rect = response.rect;
    let visuals = ui.visuals();
    painter.rect_filled(rect, 4.0, visuals.extreme_bg_color);
    let ground_y = rect.bottom() - label_h;
    let stroke = Stroke::new(1.0, visuals.text_color());
    // Ground with hatching.
    painter.line_segment(
        [
            pos2(rect.left() + 4.0, ground_y),
            pos2(rect.right() - 4.0, ground_y),
        ],
        Stroke::new(2.0, visuals.text_color()),
    );
    let mut x = rect.left() + 8.0;
    while x < rect.right() - 8.0 {
        painter.line_segment(
            [pos2(x, ground_y + 1.0), pos2(x - 6.0, ground_y + 8.0)],
            Stroke::new(1.0, visuals.weak_text_color()),
        );
        x += 10.0;
    }
    let used_w = total_w as f32 * scale;
    let mut left = rect.center().x - used_w / 2.0;
    let p_max = run.summary.peak_pressure_pa.max(1.0);
    for (i, bag) in design.bags.iter().enumerate() {
        let bh0 = bag.shape.initial_height();
        let bh = h.min(bh0).max(0.0);
        let s = section(&bag.shape, bh);
        let w = widths[i] as f32 * scale;
        let cx = left + w / 2.0;
        let p = tr
            .bags
            .get(i)
            .and_then(|b| sample::at(ts, &b.gauge_pressure_pa, t))
            .unwrap_or(0.0);
        let pts = outline(&s, bh, cx, ground_y, scale);
        painter.add(Paint::convex_polygon(
            pts,
            pressure_color(p, p_max).gamma_multiply(0.85),
            stroke,
        ));
        painter.text(
            pos2(cx, ground_y + 10.0),
            Align2::CENTER_TOP,
            format!("{} {}", bag.name, Unit::KPA.format(p)),
            FontId::proportional(11.0),
            visuals.text_color(),
        );
        left += w + gap as f32 * scale;
    }
    // Payload block resting on the tallest bag.
    let y_bottom = ground_y - h as f32 * scale;
    let block = Rect::from_min_max(
        pos2(
            rect.center().x - used_w / 2.0 - 4.0,
            y_bottom - block_h as f32 * scale,
        ),
        pos2(rect.center().x + used_w / 2.0 + 4.0, y_bottom),
    );
    painter.rect(
        block,
        3.0,
        Color32::from_gray(150),
        stroke,
        egui::StrokeKind::Inside,
    );
    painter.text(
        block.center(),
        Align2::CENTER_CENTER,
        format!("{} kg", format_sig(design.payload.mass_kg, 4)),
        FontId::proportional(12.0),
        Color32::BLACK,
    );
    // Velocity arrow beside the block.
    let ax = block.right() + 10.0;
    if ax < rect.right() - 4.0 && v.abs() > 1e-6 {
        let len = (v.abs() / design.impact_speed().max(1e-6)).min(1.0) as f32 * 50.0;
        let dir = if v < 0.0 { 1.0 } else { -1.0 };
        painter.arrow(
            pos2(ax, block.center().y),
            Vec2::new(0.0, dir * len),
            Stroke::new(2.0, Color32::from_rgb(0x4e, 0xa8, 0xff)),
        );
    }
    // Scale bar and readout.
    let bar_m = nice_length(h0 / 2.0);
    let bar = bar_m as f32 * scale;
    let bx = rect.left() + 10.0;
    let by = rect.top() + 12.0;
    painter.line_segment(
        [pos2(bx, by), pos2(bx + bar, by)],
        Stroke::new(2.0, visuals.text_color()),
    );
    painter.text(
        pos2(bx + bar + 4.0, by),
        Align2::LEFT_CENTER,
        format!("{bar_m} m"),
        FontId::proportional(11.0),
        visuals.text_color(),
    );
    painter.text(
        pos2(rect.right() - 8.0, rect.top() + 6.0),
        Align2::RIGHT_TOP,
        format!(
            "t {} ms\nh {}\nv {}\nn {}",
            format_sig(t * 1e3, 4),
            Unit::M.format(h),
            Unit::MPS.format(v),
            Unit::G.format(n)
        ),
        FontId::monospace(11.0),
        visuals.text_color(),
    );
}

/// A round length near `x` (1, 2 or 5 × 10^k).
fn nice_length(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    let k = if m < 2.0 {
        1.0
    } else if m < 5.0 {
        2.0
    } else {
        5.0
    };
    k * p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sections_keep_their_area_law() {
        // The drawn semicylinder section has the model's area R·h·(1 + π/2) − h².
        let s = Shape::Semicylinder {
            radius_m: 1.1,
            length_m: 2.0,
        };
        for h in [0.2, 0.5, 1.0] {
            let sec = section(&s, h);
            let area = sec.top * h + PI * h * h / 2.0;
            let model = 1.1 * h * (1.0 + PI / 2.0) - h * h;
            assert!((area - model).abs() < 1e-12);
        }
        assert_eq!(nice_length(0.55), 0.5);
        assert_eq!(nice_length(0.3), 0.2);
    }
}
