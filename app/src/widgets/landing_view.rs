//! The side and front views of a rigid-body landing at the time cursor: the airframe drawn at
//! its height, rotated by its pitch (side view) and roll (front view), each bag from its mount
//! down to the ground as the view sees its shape (a bag along the fuselage shows its
//! cross-section from ahead, its length from the side; `bag_paint`), squashed where the body
//! is low and coloured by its pressure, the seats,
//! and the airframe points — red once they have struck — and, for a design with a canopy pull,
//! the riser attachment with an arrow for the canopy's pull.
//!
//! The body's pose is the trace's pitch, roll and CG height; its yaw and ground travel are not
//! drawn (the ground's hatching scrolls with the travel). A bag's drawn height at each end is
//! the height of its mount above the ground there, at most its inflated height: what the strip
//! model computes along the bag.

use crate::widgets::units::{Unit, format_sig};
use crate::widgets::{bag_paint, sample};
use airbag_core::Run;
use airbag_core::document::landing_section::{Landing, Mount};
use airbag_core::run::results::EventKind;
use airbag_core::{Design, Shape};
use egui::{Align2, Color32, FontId, Pos2, Sense, Shape as Paint, Stroke, Ui, pos2, vec2};
use std::f64::consts::FRAC_PI_2;

/// Colour of an airframe point that has struck the ground.
const STRUCK: Color32 = Color32::from_rgb(0xff, 0x40, 0x40);
/// Colour of an airframe point still clear of the ground.
const CLEAR: Color32 = Color32::from_rgb(0xff, 0x9f, 0x40);
/// Colour of the seats.
const SEAT: Color32 = Color32::from_rgb(0x5c, 0xd6, 0x7a);
/// Colour of the riser attachment and the canopy's pull (the plots' release marker's).
const CANOPY: Color32 = Color32::from_rgb(0xc0, 0x8a, 0xff);
/// Length of the pull arrow at the run's peak pull (px).
const PULL_ARROW_PX: f64 = 40.0;

/// The body's pose at one time: CG height (m), pitch and roll (rad), ground travel (m).
#[derive(Clone, Copy, Debug)]
struct Pose {
    z: f64,
    pitch: f64,
    roll: f64,
    travel: [f64; 2],
}

impl Pose {
    /// A body point `(x, y, z)` relative to the point under the CG on the ground: roll about
    /// `x` (right wing down positive), then pitch about `y` (nose up positive).
    fn world(&self, p: [f64; 3]) -> [f64; 3] {
        let (sf, cf) = self.roll.sin_cos();
        let (st, ct) = self.pitch.sin_cos();
        let (x, y, z) = (p[0], p[1], p[2]);
        let (y1, z1) = (y * cf - z * sf, y * sf + z * cf);
        [x * ct - z1 * st, y1, self.z + x * st + z1 * ct]
    }
}

fn pose_at(run: &Run, t: f64) -> Option<Pose> {
    let l = run.trace.landing.as_ref()?;
    let ts = &run.trace.time_s;
    let at = |ys: &[f64]| sample::at(ts, ys, t);
    Some(Pose {
        z: at(&l.z_m)?,
        pitch: at(&l.pitch_deg)?.to_radians(),
        roll: at(&l.roll_deg)?.to_radians(),
        travel: [at(&l.x_m).unwrap_or(0.0), at(&l.y_m).unwrap_or(0.0)],
    })
}

/// The canopy's pull at `t`: its size (N) and its direction over the ground (a unit vector,
/// ground frame), from the trace's components; the wind's direction while it pulls nothing.
/// `None` without a canopy.
fn canopy_pull_at(design: &Design, run: &Run, t: f64) -> Option<(f64, [f64; 2])> {
    let l = design.landing.as_ref()?;
    let c = l.canopy.as_ref()?;
    let tr = run.trace.landing.as_ref()?;
    let ts = &run.trace.time_s;
    let force = sample::at(ts, &tr.canopy_force_n, t)?;
    let fx = sample::at(ts, &tr.canopy_force_x_n, t)?;
    let fy = sample::at(ts, &tr.canopy_force_y_n, t)?;
    let norm = fx.hypot(fy);
    let unit = if norm > 1e-9 * force.max(1.0) {
        [fx / norm, fy / norm]
    } else {
        let (s, co) = c.wind(&l.touchdown).1.to_radians().sin_cos();
        [co, s]
    };
    Some((force, unit))
}

/// Which view: the side (x–z, nose to the right) or the front (y–z, seen from ahead: the left
/// wing on the right).
#[derive(Clone, Copy, PartialEq)]
enum View {
    Side,
    Front,
}

impl View {
    /// The horizontal screen coordinate of a world point (m).
    fn across(self, w: [f64; 3]) -> f64 {
        match self {
            View::Side => w[0],
            View::Front => w[1],
        }
    }
}

/// The extent of the airframe across the view: its points, seats and mounts (m).
fn extent(l: &Landing, view: View) -> (f64, f64) {
    let vals: Vec<f64> = l
        .points
        .iter()
        .chain(&l.seats)
        .map(|p| if view == View::Side { p.x_m } else { p.y_m })
        .chain(
            l.mounts
                .iter()
                .map(|m| if view == View::Side { m.x_m } else { m.y_m }),
        )
        .collect();
    let lo = vals.iter().copied().fold(-1.5, f64::min);
    let hi = vals.iter().copied().fold(1.5, f64::max);
    (lo, hi)
}

/// The outline of the bag on mount `m` in `view` (world points, m): the shape as the view
/// sees it (its cross-section from ahead of a bag along the body's x, its length from the
/// side, in between at other angles) at the height of its mount above the ground, hanging
/// from the mount and squashed where the body is low. Each point of the outline hangs below
/// the mount's line at its place across the view, so a pitched or rolled body squashes one
/// end more than the other, as the strip model does.
fn bag_outline(shape: &Shape, m: &Mount, pose: &Pose, view: View) -> Vec<[f64; 3]> {
    let bh0 = shape.initial_height();
    // The body's axis across the view, and the bag's axis against the view's line of sight.
    let (across, angle) = match view {
        View::Side => ([1.0, 0.0, 0.0], m.axis_deg.to_radians() - FRAC_PI_2),
        View::Front => ([0.0, 1.0, 0.0], m.axis_deg.to_radians()),
    };
    let top = |x: f64| {
        pose.world([
            m.x_m + x * across[0],
            m.y_m + x * across[1],
            m.z_m + x * across[2],
        ])
    };
    // The bag's height under the middle of its mount, which its section is drawn at.
    let h = top(0.0)[2].clamp(0.0, bh0);
    bag_paint::outline_seen(shape, h, angle)
        .into_iter()
        .map(|[x, y]| {
            let w = top(x);
            // The bag under this point of the mount: from the mount down, at most bh0.
            let here = w[2].clamp(0.0, bh0);
            let up = if h > 0.0 { y / h } else { 1.0 };
            [w[0], w[1], w[2] - (1.0 - up) * here]
        })
        .collect()
}

/// Draws one view.
#[allow(clippy::too_many_lines)]
fn view_ui(ui: &mut Ui, design: &Design, run: &Run, t: f64, view: View) {
    let Some(l) = design.landing.as_ref() else {
        return;
    };
    let Some(pose) = pose_at(run, t) else {
        return;
    };
    let h0 = design.initial_height().max(0.1);
    let (lo, hi) = extent(l, view);
    let (lo, hi) = (lo - 0.5, hi + 0.5);
    let top = pose.z.max(h0 + 0.3) + 1.2;
    let width = ui.available_width().max(120.0);
    let scale = (f64::from(width) / (hi - lo)).min(150.0 / top) as f32;
    let height = top as f32 * scale + 18.0;
    let (response, painter) = ui.allocate_painter(vec2(width, height), Sense::hover());
    let rect = response.rect;
    let visuals = ui.visuals().clone();
    painter.rect_filled(rect, 4.0, visuals.extreme_bg_color);
    let ground_y = rect.bottom() - 14.0;
    // Screen x grows to the right: nose (side) or left wing (front, seen from ahead).
    let x0 = rect.center().x - (0.5 * (lo + hi)) as f32 * scale;
    let screen = |w: [f64; 3]| -> Pos2 {
        pos2(
            x0 + view.across(w) as f32 * scale,
            ground_y - w[2] as f32 * scale,
        )
    };
    // Ground, hatched, scrolling with the travel.
    painter.line_segment(
        [
            pos2(rect.left() + 2.0, ground_y),
            pos2(rect.right() - 2.0, ground_y),
        ],
        Stroke::new(2.0, visuals.text_color()),
    );
    let travel = match view {
        View::Side => pose.travel[0],
        View::Front => pose.travel[1],
    };
    let shift = ((travel as f32 * scale) % 10.0 + 10.0) % 10.0;
    let mut x = rect.left() + 8.0 - shift;
    while x < rect.right() - 6.0 {
        if x > rect.left() + 6.0 {
            painter.line_segment(
                [pos2(x, ground_y + 1.0), pos2(x - 6.0, ground_y + 8.0)],
                Stroke::new(1.0, visuals.weak_text_color()),
            );
        }
        x += 10.0;
    }
    let stroke = Stroke::new(1.0, visuals.text_color());
    // Bags, from their mounts down to the ground.
    let p_max = run.summary.peak_pressure_pa.max(1.0);
    let ts = &run.trace.time_s;
    for m in &l.mounts {
        let Some(i) = design.bags.iter().position(|b| b.name == m.bag) else {
            continue;
        };
        let shape: &Shape = &design.bags[i].shape;
        let pts: Vec<Pos2> = bag_outline(shape, m, &pose, view)
            .into_iter()
            .map(screen)
            .collect();
        let p = run
            .trace
            .bags
            .get(i)
            .and_then(|b| sample::at(ts, &b.gauge_pressure_pa, t))
            .unwrap_or(0.0);
        // Hinged lids on the bag's walls, at their angles.
        let (top_y, ground_y) = pts
            .iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), q| {
                (lo.min(q.y), hi.max(q.y))
            });
        let flaps = bag_paint::bag_flaps(design, run, i, t);
        let drawn = bag_paint::FlapWall {
            ground_y,
            top_y,
            scale,
        }
        .place(&pts, &flaps);
        painter.add(Paint::convex_polygon(
            pts,
            bag_paint::pressure_color(p, p_max).gamma_multiply(0.7),
            stroke,
        ));
        for f in drawn {
            bag_paint::draw_flap(&painter, &f, visuals.text_color());
        }
    }
    // The airframe: a fuselage (side) or the wing and fuselage section (front).
    let body_line = Stroke::new(2.0, Color32::from_gray(190));
    let belly = l
        .mounts
        .iter()
        .map(|m| m.z_m)
        .fold(-0.3, f64::min)
        .max(-1.0);
    let outline: Vec<[f64; 3]> = match view {
        View::Side => {
            let nose = l.points.iter().map(|p| p.x_m).fold(2.0, f64::max);
            let tail = l.points.iter().map(|p| p.x_m).fold(-3.5, f64::min);
            vec![
                [nose, 0.0, belly + 0.25],
                [nose - 0.6, 0.0, belly + 0.9],
                [0.9, 0.0, belly + 1.25],
                [-0.8, 0.0, belly + 1.2],
                [tail, 0.0, belly + 0.7],
                [tail, 0.0, belly + 0.45],
                [-0.8, 0.0, belly],
                [0.9, 0.0, belly],
            ]
        }
        View::Front => {
            let span = l.points.iter().map(|p| p.y_m.abs()).fold(3.0, f64::max);
            let wing_z = l
                .points
                .iter()
                .max_by(|a, b| a.y_m.abs().total_cmp(&b.y_m.abs()))
                .map_or(belly + 0.3, |p| p.z_m);
            vec![
                [0.0, -span, wing_z],
                [0.0, -0.55, belly + 0.45],
                [0.0, -0.55, belly + 1.0],
                [0.0, 0.0, belly + 1.25],
                [0.0, 0.55, belly + 1.0],
                [0.0, 0.55, belly + 0.45],
                [0.0, span, wing_z],
                [0.0, span, wing_z + 0.12],
                [0.0, 0.55, belly + 0.6],
                [0.0, 0.55, belly],
                [0.0, -0.55, belly],
                [0.0, -0.55, belly + 0.6],
                [0.0, -span, wing_z + 0.12],
            ]
        }
    };
    let ring: Vec<Pos2> = outline.into_iter().map(|p| screen(pose.world(p))).collect();
    painter.add(Paint::closed_line(ring, body_line));
    // Seats, airframe points (red once struck), the CG.
    for s in &l.seats {
        painter.circle_filled(screen(pose.world([s.x_m, s.y_m, s.z_m])), 3.5, SEAT);
    }
    for (k, q) in l.points.iter().enumerate() {
        let struck = run
            .events
            .iter()
            .any(|e| e.kind == EventKind::Strike(k) && e.t <= t);
        let color = if struck { STRUCK } else { CLEAR };
        let p = screen(pose.world([q.x_m, q.y_m, q.z_m]));
        let st = Stroke::new(2.0, color);
        painter.line_segment([p + vec2(-4.0, -4.0), p + vec2(4.0, 4.0)], st);
        painter.line_segment([p + vec2(-4.0, 4.0), p + vec2(4.0, -4.0)], st);
        if struck {
            painter.text(
                p + vec2(0.0, -6.0),
                Align2::CENTER_BOTTOM,
                &q.name,
                FontId::proportional(10.0),
                STRUCK,
            );
        }
    }
    // The riser attachment and the canopy's pull: a horizontal arrow, its part across this view,
    // PULL_ARROW_PX long at the run's peak pull; its size below the view's attitude and CG.
    let mut canopy_label = None;
    if let (Some(c), Some((force, unit))) = (l.canopy.as_ref(), canopy_pull_at(design, run, t)) {
        let riser = screen(pose.world([c.riser_x_m, c.riser_y_m, c.riser_z_m]));
        painter.circle(riser, 3.5, CANOPY, Stroke::new(1.0, Color32::BLACK));
        let peak = run
            .summary
            .landing
            .as_ref()
            .and_then(|s| s.canopy.as_ref())
            .map_or(force, |s| s.peak_force_n)
            .max(1.0);
        let across = match view {
            View::Side => unit[0],
            View::Front => unit[1],
        };
        let length = (PULL_ARROW_PX * force / peak * across) as f32;
        if length.abs() > 1.0 {
            painter.arrow(riser, vec2(length, 0.0), Stroke::new(2.0, CANOPY));
        }
        canopy_label = Some(format!("canopy {}", Unit::N.format(force)));
    }
    let cg = screen(pose.world([0.0, 0.0, 0.0]));
    painter.circle(cg, 4.0, Color32::WHITE, Stroke::new(1.0, Color32::BLACK));
    let (title, angle) = match view {
        View::Side => (
            "side (nose to the right)",
            format!("pitch {:+.1}°", pose.pitch.to_degrees()),
        ),
        View::Front => (
            "front, from ahead (left wing on the right)",
            format!("roll {:+.1}°", pose.roll.to_degrees()),
        ),
    };
    painter.text(
        rect.left_top() + vec2(6.0, 4.0),
        Align2::LEFT_TOP,
        title,
        FontId::proportional(10.0),
        visuals.weak_text_color(),
    );
    let figures = painter.text(
        rect.right_top() + vec2(-6.0, 4.0),
        Align2::RIGHT_TOP,
        format!("{angle}\nCG {}", Unit::M.format(pose.z)),
        FontId::monospace(11.0),
        visuals.text_color(),
    );
    if let Some(label) = canopy_label {
        painter.text(
            figures.right_bottom(),
            Align2::RIGHT_TOP,
            label,
            FontId::monospace(11.0),
            CANOPY,
        );
    }
}

/// The side and front views of `run` at `t` (s), one above the other, with a line of the
/// bags' strokes. Nothing for a vertical run.
pub fn draw(ui: &mut Ui, design: &Design, run: &Run, t: f64) {
    let Some(line) = stroke_readout(run, t) else {
        return;
    };
    view_ui(ui, design, run, t, View::Side);
    ui.add_space(2.0);
    view_ui(ui, design, run, t, View::Front);
    ui.label(egui::RichText::new(line).small().monospace());
}

/// The read-out under the views: the time and each bag's mean stroke at `t` (s), in the
/// units' format (a stroke below the resolution of a metre, rounding noise of a zero, shows
/// as 0). `None` for a vertical run.
fn stroke_readout(run: &Run, t: f64) -> Option<String> {
    let l = run.trace.landing.as_ref()?;
    let ts = &run.trace.time_s;
    let strokes: Vec<String> = l
        .bag_stroke_m
        .iter()
        .map(|s| {
            format!(
                "{} {}",
                s.name,
                Unit::M.format(sample::at(ts, &s.values, t).unwrap_or(0.0))
            )
        })
        .collect();
    Some(format!(
        "t {} ms · stroke {}",
        format_sig(t * 1e3, 4),
        strokes.join(" · ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pull_points_along_the_wind_relative_to_the_body() {
        let mut d = airbag_core::document::presets::preset("tl-stream-crosswind.ron")
            .unwrap()
            .unwrap();
        let run = airbag_core::simulate(&d).unwrap();
        assert!(canopy_pull_at(&d, &run, 0.1).is_none());
        d.landing.as_mut().unwrap().canopy = Some(Default::default());
        let run = airbag_core::simulate(&d).unwrap();
        let t = run
            .summary
            .landing
            .as_ref()
            .unwrap()
            .canopy
            .as_ref()
            .unwrap()
            .peak_force_time_s;
        let (force, unit) = canopy_pull_at(&d, &run, t).unwrap();
        assert!(force > 0.0);
        // The crosswind drifts to the left (90°): the pull is to the left, the side view's
        // part of it small.
        assert!(unit[1] > 0.9, "{unit:?}");
        assert!((unit[0].hypot(unit[1]) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn the_stroke_read_out_shows_rounding_noise_as_zero() {
        let d = airbag_core::document::presets::preset("tl-stream-drift.ron")
            .unwrap()
            .unwrap();
        let mut run = airbag_core::simulate(&d).unwrap();
        let l = run.trace.landing.as_mut().unwrap();
        // What the window showed at touch-down: "stroke main 2.220e-16 m".
        l.bag_stroke_m[0].values[0] = 2.220e-16;
        let first = l.bag_stroke_m[0].name.clone();
        let line = stroke_readout(&run, 0.0).unwrap();
        assert!(
            line.starts_with(&format!("t 0 ms · stroke {first} 0 m")),
            "{line}"
        );
        assert!(!line.contains("e-"), "{line}");
        // Later in the stroke a real stroke shows with its digits.
        let t = run.summary.peak_g_time_s;
        let line = stroke_readout(&run, t).unwrap();
        assert!(
            line.contains(" m") && !line.contains(&format!("{first} 0 m")),
            "{line}"
        );
        // A vertical run has no read-out.
        let vertical = airbag_core::simulate(&airbag_core::Design::default()).unwrap();
        assert!(stroke_readout(&vertical, 0.0).is_none());
    }

    #[test]
    fn nose_up_raises_the_nose_and_right_wing_down_lowers_the_right_wing() {
        let up = Pose {
            z: 1.0,
            pitch: 10f64.to_radians(),
            roll: 0.0,
            travel: [0.0; 2],
        };
        assert!(up.world([2.0, 0.0, 0.0])[2] > 1.0);
        let bank = Pose {
            z: 1.0,
            pitch: 0.0,
            roll: 10f64.to_radians(),
            travel: [0.0; 2],
        };
        // The right wing is −y.
        assert!(bank.world([0.0, -4.0, 0.0])[2] < 1.0);
        assert!(bank.world([0.0, 4.0, 0.0])[2] > 1.0);
    }
}
