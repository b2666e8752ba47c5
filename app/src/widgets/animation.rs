//! The side view: the payload on its bags, to scale, compressing as the time cursor plays or
//! is scrubbed. The bags, and the inner bags inside them, are coloured by gauge pressure; a
//! link between chambers is a diamond on a line joining them, filled once open. A rigid-body run is drawn by
//! [`crate::widgets::landing_view`] instead (side and front views with the attitude).

use crate::state::Command;
use crate::widgets::bag_paint::{self, FlapWall, max_width, pressure_color};
use crate::widgets::units::{Unit, format_sig};
use crate::widgets::{landing_view, sample};
use airbag_core::{Design, Run};
use egui::{
    Align2, Color32, FontId, Pos2, Rect, Sense, Shape as Paint, Stroke, Ui, Vec2, pos2, vec2,
};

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
            landing_view::draw(ui, design, run, cursor);
        } else {
            draw(ui, design, run, cursor);
        }
        commands
    }
}

/// Where the side view's parts go: a band at the top for the scale bar and the cursor's
/// read-out, the stroke's picture below it (the payload block at its highest still under the
/// band), the bags' labels under the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SideLayout {
    /// The painting's height (points).
    height: f32,
    /// Points per metre.
    scale: f32,
    /// Height of the top band (points).
    band: f32,
}

/// Space under the ground for the bags' labels, and around the picture (points).
const LABEL_H: f32 = 30.0;
const MARGIN: f32 = 12.0;

impl SideLayout {
    /// The layout of a painting `width` wide whose bags and gaps span `span_m` across and
    /// whose payload block (`block_m` high) rises at most to `top_m` above the ground, with a
    /// read-out `readout_h` high in the top band.
    fn new(width: f32, span_m: f64, top_m: f64, block_m: f64, readout_h: f32) -> Self {
        let scale =
            ((f64::from(width - 2.0 * MARGIN) / span_m).min(200.0 / (top_m + block_m))) as f32;
        let band = readout_h.max(16.0) + 8.0;
        let height = ((top_m + block_m) as f32 * scale + band + LABEL_H + MARGIN).max(120.0);
        Self {
            height,
            scale,
            band,
        }
    }

    /// Screen y of the ground in a painting at `rect`.
    fn ground_y(&self, rect: Rect) -> f32 {
        rect.bottom() - LABEL_H
    }

    /// The payload block (`used_w` points wide, `block_m` high) resting at `h` (m).
    fn block(&self, rect: Rect, used_w: f32, h: f64, block_m: f64) -> Rect {
        let y_bottom = self.ground_y(rect) - h as f32 * self.scale;
        Rect::from_min_max(
            pos2(
                rect.center().x - used_w / 2.0 - 4.0,
                y_bottom - block_m as f32 * self.scale,
            ),
            pos2(rect.center().x + used_w / 2.0 + 4.0, y_bottom),
        )
    }

    /// The top band, where the scale bar and the read-out go.
    fn band(&self, rect: Rect) -> Rect {
        Rect::from_min_max(rect.min, pos2(rect.right(), rect.top() + self.band))
    }
}

/// The cursor's read-out: time and height, then speed and acceleration.
fn readout(t: f64, h: f64, v: f64, n: f64) -> String {
    format!(
        "t {} ms  h {}\nv {}  n {}",
        format_sig(t * 1e3, 4),
        Unit::M.format(h),
        Unit::MPS.format(v),
        Unit::G.format(n)
    )
}

fn draw(ui: &mut Ui, design: &Design, run: &Run, t: f64) {
    let tr = &run.trace;
    let ts = &tr.time_s;
    let h = sample::at(ts, &tr.height_m, t).unwrap_or_else(|| design.initial_height());
    let v = sample::at(ts, &tr.velocity_mps, t).unwrap_or(0.0);
    let n = sample::at(ts, &tr.accel_g, t).unwrap_or(0.0);
    let h0 = design.initial_height().max(1e-6);
    // A rebound may lift the payload above the inflated bags.
    let top = tr.height_m.iter().copied().fold(h0, f64::max);
    let gap = 0.15 * h0;
    let widths: Vec<f64> = design.bags.iter().map(|b| max_width(&b.shape)).collect();
    let total_w = widths.iter().sum::<f64>() + gap * (widths.len().saturating_sub(1)) as f64;
    let block_h = 0.35 * h0;
    let visuals = ui.visuals().clone();
    let text = visuals.text_color();
    let readout = ui
        .painter()
        .layout_no_wrap(readout(t, h, v, n), FontId::monospace(11.0), text);
    let width = ui.available_width().max(100.0);
    let layout = SideLayout::new(width, total_w + 2.0 * gap, top, block_h, readout.size().y);
    let scale = layout.scale;
    let (response, painter) = ui.allocate_painter(vec2(width, layout.height), Sense::hover());
    let rect = response.rect;
    painter.rect_filled(rect, 4.0, visuals.extreme_bg_color);
    let ground_y = layout.ground_y(rect);
    let stroke = Stroke::new(1.0, text);
    // Ground with hatching.
    painter.line_segment(
        [
            pos2(rect.left() + 4.0, ground_y),
            pos2(rect.right() - 4.0, ground_y),
        ],
        Stroke::new(2.0, text),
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
    // Where each chamber's links attach (the run's chamber order).
    let mut anchors = vec![None; design.chamber_count()];
    let mut inner_k = design.bags.len();
    for (i, bag) in design.bags.iter().enumerate() {
        let bh0 = bag.shape.initial_height();
        let bh = h.min(bh0).max(0.0);
        let w = widths[i] as f32 * scale;
        let cx = left + w / 2.0;
        let p = tr
            .bags
            .get(i)
            .and_then(|b| sample::at(ts, &b.gauge_pressure_pa, t))
            .unwrap_or(0.0);
        // The bag's cross-section, seen along its axis.
        let pts: Vec<Pos2> = bag_paint::outline_seen(&bag.shape, bh, 0.0)
            .into_iter()
            .map(|[x, y]| pos2(cx + x as f32 * scale, ground_y - y as f32 * scale))
            .collect();
        let flaps = bag_paint::bag_flaps(design, run, i, t);
        let wall = FlapWall {
            ground_y,
            top_y: ground_y - bh as f32 * scale,
            scale,
        };
        let drawn = wall.place(&pts, &flaps);
        painter.add(Paint::convex_polygon(
            pts,
            pressure_color(p, p_max).gamma_multiply(0.85),
            stroke,
        ));
        for f in drawn {
            bag_paint::draw_flap(&painter, &f, text);
        }
        let bag_mid = pos2(cx, ground_y - 0.5 * bh as f32 * scale);
        anchors[i] = Some(bag_mid);
        if let Some(inner) = &bag.inner {
            // The inner bag stands on the ground inside its bag, coloured by its own pressure.
            let ih = bag_paint::inner_height(inner, h);
            let ip = bag_paint::chamber_pressure(run, inner_k, t);
            let pts: Vec<Pos2> = bag_paint::outline_seen(&inner.shape, ih, 0.0)
                .into_iter()
                .map(|[x, y]| pos2(cx + x as f32 * scale, ground_y - y as f32 * scale))
                .collect();
            painter.add(Paint::convex_polygon(
                pts,
                pressure_color(ip, p_max),
                Stroke::new(1.5, text),
            ));
            let top = ground_y - ih as f32 * scale;
            let centre = pos2(cx, 0.5 * (ground_y + top));
            painter.text(
                centre,
                Align2::CENTER_CENTER,
                format!("{} {}", inner.name, Unit::KPA.format(ip)),
                FontId::proportional(10.0),
                text,
            );
            // The outer chamber's links attach above the inner bag.
            anchors[i] = Some(pos2(cx, 0.5 * (top + ground_y - bh as f32 * scale)));
            if let Some(a) = anchors.get_mut(inner_k) {
                *a = Some(centre);
            }
            inner_k += 1;
        }
        painter.text(
            pos2(cx, ground_y + 10.0),
            Align2::CENTER_TOP,
            format!("{} {}", bag.name, Unit::KPA.format(p)),
            FontId::proportional(11.0),
            text,
        );
        left += w + gap as f32 * scale;
    }
    for (k, l) in design.links.iter().enumerate() {
        let at = |r| {
            design
                .chamber_index(r)
                .and_then(|c| anchors.get(c).copied().flatten())
        };
        if let (Some(a), Some(b)) = (at(&l.a), at(&l.b)) {
            bag_paint::draw_link(&painter, a, b, bag_paint::link_open(design, run, k, t));
        }
    }
    // Payload block resting on the tallest bag.
    let block = layout.block(rect, used_w, h, block_h);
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
    // The top band: the scale bar on the left, the read-out on the right.
    let band = layout.band(rect);
    let bar_m = nice_length(h0 / 2.0);
    let bar = bar_m as f32 * scale;
    let (bx, by) = (rect.left() + 10.0, band.center().y);
    painter.line_segment([pos2(bx, by), pos2(bx + bar, by)], Stroke::new(2.0, text));
    painter.text(
        pos2(bx + bar + 4.0, by),
        Align2::LEFT_CENTER,
        format!("{bar_m} m"),
        FontId::proportional(11.0),
        text,
    );
    let at = pos2(
        rect.right() - 8.0 - readout.size().x,
        band.center().y - readout.size().y / 2.0,
    );
    painter.galley(at, readout, text);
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
    fn the_read_out_stays_clear_of_the_payload_block() {
        // The default design: three semicylinders under a 600 kg payload, in a 340-point
        // panel, with a two-line read-out 28 points high.
        let d = airbag_core::document::presets::default_design();
        let run = airbag_core::simulate(&d).unwrap();
        let h0 = d.initial_height();
        let top = run.trace.height_m.iter().copied().fold(h0, f64::max);
        let gap = 0.15 * h0;
        let widths: f64 = d.bags.iter().map(|b| max_width(&b.shape)).sum();
        let span = widths + gap * (d.bags.len() + 1) as f64;
        let layout = SideLayout::new(340.0, span, top, 0.35 * h0, 28.0);
        let rect = Rect::from_min_size(pos2(0.0, 0.0), vec2(340.0, layout.height));
        let band = layout.band(rect);
        assert!(band.height() >= 28.0);
        let used_w = (widths + gap * (d.bags.len() - 1) as f64) as f32 * layout.scale;
        for &h in &run.trace.height_m {
            let block = layout.block(rect, used_w, h, 0.35 * h0);
            assert!(
                block.top() >= band.bottom(),
                "the block at h = {h} m reaches the read-out"
            );
            assert!(block.bottom() <= layout.ground_y(rect) + 1e-3);
        }
        assert_eq!(readout(0.0, 1.1, -12.0, -1.0).lines().count(), 2);
    }

    #[test]
    fn scale_bars_are_round_lengths() {
        assert_eq!(nice_length(0.55), 0.5);
        assert_eq!(nice_length(0.3), 0.2);
        assert_eq!(nice_length(1.5), 1.0);
        assert_eq!(nice_length(f64::NAN), 1.0);
    }
}
