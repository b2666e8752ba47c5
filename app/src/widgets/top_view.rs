//! The top view of a rigid-body design: the airframe's outline (from its airframe points, or a
//! generic one), each bag's footprint at its mount, the seats, the airframe points, the CG and
//! the drift at touch-down. Drag a bag to move its mount.
//!
//! Body frame (ISO 8855): `x` forward is up on the screen, `y` to the left is left.

use airbag_core::Design;
use airbag_core::document::landing_section::{Landing, bag_length, bag_width};
use egui::{Align2, Color32, FontId, Pos2, Rect, Sense, Shape as Paint, Stroke, Ui, pos2, vec2};

/// Colour of the bags' footprints.
const BAG: Color32 = Color32::from_rgb(0x4e, 0xa8, 0xff);
/// Colour of a bag being dragged.
const BAG_ACTIVE: Color32 = Color32::from_rgb(0xff, 0xd8, 0x4a);
/// Colour of the airframe points.
const POINT: Color32 = Color32::from_rgb(0xff, 0x9f, 0x40);
/// Colour of the seats.
const SEAT: Color32 = Color32::from_rgb(0x5c, 0xd6, 0x7a);
/// Colour of the drift arrow.
const DRIFT: Color32 = Color32::from_rgb(0xe0, 0x6c, 0xe0);

/// Mount positions are rounded to this when dragged (m).
const SNAP_M: f64 = 0.01;

/// The top view's state between frames: the bag being dragged and where it was grabbed.
#[derive(Clone, Debug, Default)]
pub struct TopView {
    /// Mount index and the offset from the pointer to the mount's centre (m, body frame).
    drag: Option<(usize, [f64; 2])>,
}

/// A mount moved by dragging: its index in `landing.mounts` and its new `x_m`, `y_m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoveMount {
    /// Index in `landing.mounts`.
    pub index: usize,
    /// New forward position (m).
    pub x_m: f64,
    /// New leftward position (m).
    pub y_m: f64,
}

/// The extent of the airframe drawn: nose and tail `x`, half span (m).
struct Outline {
    nose: f64,
    tail: f64,
    half_span: f64,
    wing_x: f64,
}

fn outline(l: &Landing) -> Outline {
    let xs = l.points.iter().chain(&l.seats).map(|p| p.x_m);
    let nose = xs.clone().fold(f64::NEG_INFINITY, f64::max);
    let tail = xs.fold(f64::INFINITY, f64::min);
    let (nose, tail) = if nose.is_finite() && tail.is_finite() && nose - tail > 1.0 {
        (nose, tail)
    } else {
        (2.5, -4.0)
    };
    // The wing tips: the points farthest out sideways.
    let tip = l
        .points
        .iter()
        .max_by(|a, b| a.y_m.abs().total_cmp(&b.y_m.abs()));
    let (half_span, wing_x) = match tip {
        Some(p) if p.y_m.abs() > 1.0 => (p.y_m.abs(), p.x_m),
        _ => (4.5, 0.0),
    };
    Outline {
        nose,
        tail,
        half_span,
        wing_x,
    }
}

/// The four corners of a bag's footprint (m, body frame).
fn footprint(x: f64, y: f64, length: f64, width: f64, axis_deg: f64) -> [[f64; 2]; 4] {
    let (s, c) = axis_deg.to_radians().sin_cos();
    let (a, b) = (length / 2.0, width / 2.0);
    [(a, b), (-a, b), (-a, -b), (a, -b)].map(|(u, v)| [x + u * c - v * s, y + u * s + v * c])
}

impl TopView {
    /// Draws the top view of `design` (which must have a landing section; otherwise
    /// nothing). Returns the mount moved by a drag this frame, if any.
    pub fn ui(&mut self, ui: &mut Ui, design: &Design) -> Option<MoveMount> {
        let Self { drag } = self;
        let l = design.landing.as_ref()?;
        let o = outline(l);
        // The extent to fit: the outline, every footprint and point.
        let mut lo = [o.tail, -o.half_span];
        let mut hi = [o.nose, o.half_span];
        let mut grow = |p: [f64; 2]| {
            for k in 0..2 {
                if p[k].is_finite() {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        };
        let bags: Vec<(usize, usize, [[f64; 2]; 4])> = l
            .mounts
            .iter()
            .enumerate()
            .filter_map(|(k, m)| {
                let i = design.bags.iter().position(|b| b.name == m.bag)?;
                let s = &design.bags[i].shape;
                Some((
                    k,
                    i,
                    footprint(m.x_m, m.y_m, bag_length(s), bag_width(s), m.axis_deg),
                ))
            })
            .collect();
        for (_, _, f) in &bags {
            f.iter().for_each(|&p| grow(p));
        }
        for p in l.points.iter().chain(&l.seats) {
            grow([p.x_m, p.y_m]);
        }
        let margin = 0.5;
        let (span_x, span_y) = (hi[0] - lo[0] + 2.0 * margin, hi[1] - lo[1] + 2.0 * margin);
        let width = ui.available_width().max(160.0);
        let scale = (f64::from(width) / span_y)
            .min(320.0 / span_x)
            .clamp(1.0, 400.0) as f32;
        let height = span_x as f32 * scale;
        let (rect, _) = ui.allocate_exact_size(vec2(width, height), Sense::hover());
        // Screen position of body (x, y); the extent's centre at the rect's centre.
        let (cx, cy) = (0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]));
        let to_screen = move |x: f64, y: f64| {
            pos2(
                rect.center().x - (y - cy) as f32 * scale,
                rect.center().y - (x - cx) as f32 * scale,
            )
        };
        let to_body = move |p: Pos2| {
            [
                cx + f64::from(rect.center().y - p.y) / f64::from(scale),
                cy + f64::from(rect.center().x - p.x) / f64::from(scale),
            ]
        };
        let painter = ui.painter_at(rect);
        let visuals = ui.visuals().clone();
        painter.rect_filled(rect, 4.0, visuals.extreme_bg_color);
        let line = Stroke::new(1.5, visuals.weak_text_color());
        // Fuselage: a slender body from nose to tail.
        let len = o.nose - o.tail;
        let half_w = (0.07 * len).clamp(0.3, 0.8);
        let body: Vec<Pos2> = (0..=24)
            .map(|k| {
                let s = f64::from(k) / 24.0;
                let x = o.nose - s * len;
                // Round nose, tapering tail.
                let w = half_w
                    * (1.0 - (2.0 * s - 0.6).abs().powi(2) / 1.96)
                        .max(0.05)
                        .sqrt();
                (x, w)
            })
            .map(|(x, w)| to_screen(x, w))
            .collect();
        let mut ring = body.clone();
        ring.extend(
            body.iter()
                .rev()
                .map(|p| pos2(2.0 * to_screen(0.0, 0.0).x - p.x, p.y)),
        );
        painter.add(Paint::closed_line(ring, line));
        // Wing: a straight planform through the wing tips; tailplane at the tail.
        let chord = (0.12 * len).clamp(0.8, 1.6);
        let wing = Rect::from_two_pos(
            to_screen(o.wing_x + 0.6 * chord, o.half_span),
            to_screen(o.wing_x - 0.4 * chord, -o.half_span),
        );
        painter.rect_stroke(wing, 2.0, line, egui::StrokeKind::Middle);
        let tail_span = 0.3 * o.half_span;
        let tailplane = Rect::from_two_pos(
            to_screen(o.tail + 0.6 * chord, tail_span),
            to_screen(o.tail + 0.1 * chord, -tail_span),
        );
        painter.rect_stroke(tailplane, 2.0, line, egui::StrokeKind::Middle);
        // Bags: their footprints, draggable.
        let mut moved = None;
        let pointer = ui.ctx().pointer_interact_pos();
        for (k, i, corners) in &bags {
            let m = &l.mounts[*k];
            let pts: Vec<Pos2> = corners.iter().map(|p| to_screen(p[0], p[1])).collect();
            let hit = Rect::from_points(&pts);
            let id = egui::Id::unique(("top_view_bag", *k));
            let response = ui.interact(hit, id, Sense::drag());
            let name = &design.bags[*i].name;
            let value = format!("x {:.2} m, y {:.2} m", m.x_m, m.y_m);
            ui.ctx().accesskit_node_builder(response.id, |node| {
                node.set_role(egui::accesskit::Role::Button);
                node.set_label(format!("Top view: bag {name}"));
                node.set_value(value.clone());
            });
            let response = response.on_hover_text(format!(
                "{name}: {value}, axis {:.0}°. Drag to move the bag under the airframe (one undo step per drag).",
                m.axis_deg
            ));
            if response.drag_started()
                && let Some(p) = pointer
            {
                let b = to_body(p);
                *drag = Some((*k, [m.x_m - b[0], m.y_m - b[1]]));
            }
            let active = drag.is_some_and(|(d, _)| d == *k) && response.dragged();
            if active && let (Some(p), Some((_, off))) = (pointer, *drag) {
                let b = to_body(p);
                let snap = |v: f64| (v / SNAP_M).round() * SNAP_M;
                let (x, y) = (snap(b[0] + off[0]), snap(b[1] + off[1]));
                if x != m.x_m || y != m.y_m {
                    moved = Some(MoveMount {
                        index: *k,
                        x_m: x,
                        y_m: y,
                    });
                }
            }
            if response.drag_stopped() {
                *drag = None;
            }
            let color = if active || response.hovered() {
                BAG_ACTIVE
            } else {
                BAG
            };
            painter.add(Paint::convex_polygon(
                pts,
                color.gamma_multiply(0.35),
                Stroke::new(1.5, color),
            ));
            painter.text(
                to_screen(m.x_m, m.y_m),
                Align2::CENTER_CENTER,
                name,
                FontId::proportional(11.0),
                visuals.text_color(),
            );
        }
        // Seats (dots) and airframe points (crosses).
        for s in &l.seats {
            let p = to_screen(s.x_m, s.y_m);
            painter.circle_filled(p, 4.0, SEAT);
            painter.text(
                p + vec2(6.0, 0.0),
                Align2::LEFT_CENTER,
                &s.name,
                FontId::proportional(10.0),
                SEAT,
            );
        }
        for q in &l.points {
            let p = to_screen(q.x_m, q.y_m);
            let st = Stroke::new(2.0, POINT);
            painter.line_segment([p + vec2(-4.0, -4.0), p + vec2(4.0, 4.0)], st);
            painter.line_segment([p + vec2(-4.0, 4.0), p + vec2(4.0, -4.0)], st);
            painter.text(
                p + vec2(6.0, -6.0),
                Align2::LEFT_BOTTOM,
                &q.name,
                FontId::proportional(10.0),
                POINT,
            );
        }
        // The CG: a quartered circle.
        let cg = to_screen(0.0, 0.0);
        painter.circle(cg, 6.0, Color32::WHITE, Stroke::new(1.0, Color32::BLACK));
        painter.add(Paint::convex_polygon(
            vec![cg, cg + vec2(6.0, 0.0), cg + vec2(0.0, -6.0)],
            Color32::BLACK,
            Stroke::NONE,
        ));
        painter.add(Paint::convex_polygon(
            vec![cg, cg + vec2(-6.0, 0.0), cg + vec2(0.0, 6.0)],
            Color32::BLACK,
            Stroke::NONE,
        ));
        painter.text(
            cg + vec2(8.0, 8.0),
            Align2::LEFT_TOP,
            "CG",
            FontId::proportional(10.0),
            visuals.text_color(),
        );
        // Drift over the ground at touch-down.
        let t = &l.touchdown;
        if t.drift_speed_mps > 0.0 {
            let (s, c) = t.drift_direction_deg.to_radians().sin_cos();
            let len = (t.drift_speed_mps / 12.0).min(1.0)
                * 0.3
                * f64::from(rect.width().min(rect.height()));
            let dir = vec2(-(s * len) as f32, -(c * len) as f32);
            painter.arrow(cg, dir, Stroke::new(2.5, DRIFT));
            painter.text(
                cg + dir + vec2(4.0, 0.0),
                Align2::LEFT_CENTER,
                format!("drift {:.1} m/s", t.drift_speed_mps),
                FontId::proportional(11.0),
                DRIFT,
            );
        }
        painter.text(
            rect.left_top() + vec2(6.0, 4.0),
            Align2::LEFT_TOP,
            "nose up, left wing left",
            FontId::proportional(10.0),
            visuals.weak_text_color(),
        );
        moved
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_footprint_turns_with_its_axis() {
        let f = footprint(1.0, 0.0, 2.0, 1.0, 0.0);
        assert_eq!(f[0], [2.0, 0.5]);
        let g = footprint(0.0, 0.0, 2.0, 1.0, 90.0);
        // Along y after a quarter turn: the length spans y.
        let ys: Vec<f64> = g.iter().map(|p| p[1]).collect();
        assert!((ys.iter().copied().fold(f64::MIN, f64::max) - 1.0).abs() < 1e-12);
    }
}
