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

/// Pressure colour: blue at ambient to red at `p_max` (also the landing views').
pub(crate) fn pressure_color(p: f64, p_max: f64) -> Color32 {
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
        let flaps = bag_flaps(design, run, i, t);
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
            draw_flap(&painter, &f, visuals.text_color());
        }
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

/// Colour of a hinged lid's flap in the side view.
const FLAP_COLOR: Color32 = Color32::from_rgb(0xff, 0x9f, 0x40);

/// A hinged lid of a bag at the cursor: its length (m) and opening angle (degrees).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FlapAt {
    length_m: f64,
    angle_deg: f64,
}

/// The hinged lids of bag `i` at time `t`, their angles interpolated from the trace (shut
/// where the trace has no angle, e.g. before the run).
pub(crate) fn bag_flaps(design: &Design, run: &Run, i: usize, t: f64) -> Vec<FlapAt> {
    let Some(bag) = design.bags.get(i) else {
        return Vec::new();
    };
    let ts = &run.trace.time_s;
    let traced = run.trace.bags.get(i);
    bag.vents
        .iter()
        .enumerate()
        .filter_map(|(j, vent)| {
            let flap = vent.flap()?;
            let angle_deg = traced
                .and_then(|b| b.vents.get(j))
                .and_then(|v| sample::at(ts, &v.lid_angle_deg, t))
                .filter(|a| a.is_finite())
                .unwrap_or(0.0);
            Some(FlapAt {
                length_m: flap.length,
                angle_deg,
            })
        })
        .collect()
}

/// A flap as drawn: its hinge, its free edge and its angle (degrees).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct DrawnFlap {
    hinge: Pos2,
    tip: Pos2,
    angle_deg: f64,
}

/// Where a bag's flaps go on its drawn wall: the bag's top and the ground (screen y) and the
/// drawing's scale (points per metre).
pub(crate) struct FlapWall {
    /// Screen y of the bag's bottom.
    pub ground_y: f32,
    /// Screen y of the bag's top.
    pub top_y: f32,
    /// Points per metre.
    pub scale: f32,
}

impl FlapWall {
    /// Shortest and longest flap drawn (points): a real flap may be a few centimetres on a
    /// bag of metres, or longer than a squashed bag is high.
    const LENGTH_PX: (f32, f32) = (8.0, 36.0);

    /// The flaps on the bag outlined by `pts`: alternately on its right and left walls,
    /// centred at mid-height and stacked upwards, each hinged at its top edge and swung
    /// outwards by its angle (0° lies along the wall, 90° sticks straight out).
    pub(crate) fn place(&self, pts: &[Pos2], flaps: &[FlapAt]) -> Vec<DrawnFlap> {
        let mut out = Vec::new();
        let mid = 0.5 * (self.ground_y + self.top_y);
        for (k, f) in flaps.iter().enumerate() {
            let (lo, hi) = Self::LENGTH_PX;
            let len = (f.length_m as f32 * self.scale).clamp(lo, hi);
            let right = k % 2 == 0;
            let level = (k / 2) as f32;
            let hinge_y = (mid - 0.5 * len - level * (len + 4.0)).min(self.ground_y - len);
            // The wall where the orifice's middle is (the widest point at the bag's top or
            // bottom when the bag is flatter than the flap).
            let y = (hinge_y + 0.5 * len).clamp(self.top_y, self.ground_y);
            let Some(x) = wall_x(pts, y, right) else {
                continue;
            };
            let hinge = pos2(x, hinge_y);
            let side = if right { 1.0 } else { -1.0 };
            out.push(DrawnFlap {
                hinge,
                tip: flap_tip(hinge, len, f.angle_deg, side),
                angle_deg: f.angle_deg,
            });
        }
        out
    }
}

/// The free edge of a flap of `len` points hinged at `hinge`, hanging down along its wall
/// when shut and swung outwards (`side` +1 to the right, −1 to the left) by `angle_deg`.
fn flap_tip(hinge: Pos2, len: f32, angle_deg: f64, side: f32) -> Pos2 {
    let a = angle_deg.to_radians() as f32;
    pos2(hinge.x + side * len * a.sin(), hinge.y + len * a.cos())
}

/// The outermost x of the closed outline `pts` at height `y`: its right wall if `right`,
/// else its left; `None` if the outline does not reach `y`.
fn wall_x(pts: &[Pos2], y: f32, right: bool) -> Option<f32> {
    let n = pts.len();
    let xs = (0..n).filter_map(|k| {
        let (a, b) = (pts[k], pts[(k + 1) % n]);
        let (y0, y1) = (a.y.min(b.y), a.y.max(b.y));
        if y < y0 || y > y1 {
            return None;
        }
        if (b.y - a.y).abs() < 1e-6 {
            return Some(if right { a.x.max(b.x) } else { a.x.min(b.x) });
        }
        Some(a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y))
    });
    if right {
        xs.reduce(f32::max)
    } else {
        xs.reduce(f32::min)
    }
}

/// Paints one flap: its plate, its hinge and its angle.
pub(crate) fn draw_flap(painter: &egui::Painter, f: &DrawnFlap, text: Color32) {
    painter.line_segment([f.hinge, f.tip], Stroke::new(3.0, FLAP_COLOR));
    painter.circle_filled(f.hinge, 2.5, text);
    let right = f.tip.x >= f.hinge.x;
    painter.text(
        f.tip + vec2(if right { 3.0 } else { -3.0 }, 0.0),
        if right {
            Align2::LEFT_CENTER
        } else {
            Align2::RIGHT_CENTER
        },
        format!("{:.0}°", f.angle_deg),
        FontId::proportional(10.0),
        text,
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

    #[test]
    fn a_flap_hangs_along_its_wall_when_shut_and_swings_out() {
        let hinge = pos2(100.0, 50.0);
        let shut = flap_tip(hinge, 20.0, 0.0, 1.0);
        assert!((shut.x - 100.0).abs() < 1e-4 && (shut.y - 70.0).abs() < 1e-4);
        let out = flap_tip(hinge, 20.0, 90.0, 1.0);
        assert!((out.x - 120.0).abs() < 1e-4 && (out.y - 50.0).abs() < 1e-4);
        let left = flap_tip(hinge, 20.0, 90.0, -1.0);
        assert!((left.x - 80.0).abs() < 1e-4);
    }

    #[test]
    fn flaps_sit_on_the_walls_of_the_drawn_bag() {
        // A 2 m box, 1 m high, at 100 pt/m on a ground at y = 300 around x = 200.
        let s = section(
            &Shape::Box {
                length_m: 2.0,
                width_m: 1.0,
                height_m: 1.0,
            },
            1.0,
        );
        let pts = outline(&s, 1.0, 200.0, 300.0, 100.0);
        assert_eq!(wall_x(&pts, 250.0, true), Some(300.0));
        assert_eq!(wall_x(&pts, 250.0, false), Some(100.0));
        assert_eq!(wall_x(&pts, 100.0, true), None, "above the bag");
        let wall = FlapWall {
            ground_y: 300.0,
            top_y: 200.0,
            scale: 100.0,
        };
        let flap = |angle_deg| FlapAt {
            length_m: 0.2,
            angle_deg,
        };
        let drawn = wall.place(&pts, &[flap(0.0), flap(45.0)]);
        assert_eq!(drawn.len(), 2);
        // The first on the right wall, 20 pt long, centred at mid-height; the second on the
        // left, swung out to the left.
        assert_eq!(drawn[0].hinge, pos2(300.0, 240.0));
        assert!((drawn[0].tip.y - 260.0).abs() < 1e-4);
        assert_eq!(drawn[1].hinge.x, 100.0);
        assert!(drawn[1].tip.x < 100.0);
        // The stroke's end: a bag flatter than the flap still shows it, above the ground.
        let flat = outline(&s, 0.02, 200.0, 300.0, 100.0);
        let low = FlapWall {
            ground_y: 300.0,
            top_y: 298.0,
            scale: 100.0,
        };
        let drawn = low.place(&flat, &[flap(10.0)]);
        assert_eq!(drawn.len(), 1);
        assert!(drawn[0].hinge.y <= 300.0 - 20.0 + 1e-4);
    }
}
