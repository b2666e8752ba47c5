//! The landing envelope's plots: the polar diagram seen from above the aircraft (nose up the
//! screen, each direction's largest passing drift speed as the radius, the safe region shaded)
//! and the plain speed-against-direction view. Both give the direction clicked, if any.

use crate::widgets::pick::clicked_point;
use airbag_core::study::landing_envelope::DirectionLimit;
use egui::{Align2, Color32, RichText, Ui};
use egui_plot::{
    Arrows, HLine, HoverPosition, Line, LineStyle, MarkerShape, Plot, PlotPoint, PlotPoints,
    PlotUi, Points, Polygon, Text,
};

/// Colour of a direction that passes up to the largest speed searched.
pub const FULL: Color32 = Color32::from_rgb(0x5c, 0xd6, 0x7a);
/// Colour of a direction limited by a criterion.
pub const LIMITED: Color32 = Color32::from_rgb(0xff, 0x9f, 0x40);
/// Colour of a direction that fails without drift.
pub const NONE: Color32 = Color32::from_rgb(0xff, 0x55, 0x44);

/// Half the width of the polar diagram, in units of the largest speed searched (room for the
/// spokes' labels round the rim): the centre and scale a pointer needs.
pub const POLAR_REACH: f64 = 1.35;

/// Colour of the rings and spokes of the polar diagram.
const GRID: Color32 = Color32::from_gray(90);

/// The names of the 45° spokes, from the nose round to the left.
const SPOKES: [&str; 8] = [
    "nose 0°",
    "45°",
    "left 90°",
    "135°",
    "tail 180°",
    "225°",
    "right 270°",
    "315°",
];

/// What a plot shows: the directions found (in direction order), the largest speed searched
/// and the design's drift now (direction, speed).
pub struct EnvelopeData<'a> {
    /// The directions found, in direction order.
    pub directions: &'a [DirectionLimit],
    /// The largest drift speed searched (m/s).
    pub max_speed_mps: f64,
    /// True when the directions go all round (the envelope is closed from the last to the
    /// first).
    pub closed: bool,
    /// The design's drift now: direction (degrees), speed (m/s).
    pub current: Option<(f64, f64)>,
    /// Text describing a direction's limit for people.
    pub describe: &'a dyn Fn(&DirectionLimit) -> String,
}

/// The colour of a direction's marker.
fn color(d: &DirectionLimit) -> Color32 {
    match (d.max_speed_mps, d.limiting.is_empty()) {
        (None, _) => NONE,
        (Some(_), true) => FULL,
        (Some(_), false) => LIMITED,
    }
}

/// The polar diagram's point (seen from above, nose up the screen, left to the left) of a
/// drift at `speed` (m/s) towards `direction_deg` (0 nose first, 90 to the left).
pub fn polar_point(direction_deg: f64, speed: f64) -> [f64; 2] {
    let t = direction_deg.to_radians();
    [-speed * t.sin(), speed * t.cos()]
}

/// The drift (direction in [0, 360) degrees, speed in m/s) at a point of the polar diagram.
pub fn polar_drift(p: PlotPoint) -> (f64, f64) {
    let direction = (-p.x).atan2(p.y).to_degrees().rem_euclid(360.0);
    (direction, p.x.hypot(p.y))
}

/// Spacing of the speed rings: 1, 2 or 5 × 10ⁿ m/s, giving two to five rings up to `max`.
pub fn ring_step(max: f64) -> f64 {
    if !(max.is_finite() && max > 0.0) {
        return 1.0;
    }
    let decade = 10f64.powf((max / 2.0).log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|s| max / s <= 5.0)
        .unwrap_or(10.0 * decade)
}

/// A circle of `radius` round the origin.
fn circle(radius: f64) -> Vec<[f64; 2]> {
    (0..=120)
        .map(|k| polar_point(f64::from(k) * 3.0, radius))
        .collect()
}

/// The label formatter of both plots: a marker's name, else the position as `polar` says.
fn hover_text(hover: &HoverPosition<'_>, polar: bool) -> Option<String> {
    Some(match hover {
        HoverPosition::NearDataPoint { plot_name, .. } if !plot_name.is_empty() => {
            (*plot_name).to_owned()
        }
        HoverPosition::NearDataPoint { position, .. } | HoverPosition::Elsewhere { position } => {
            let (dir, v) = if polar {
                polar_drift(*position)
            } else {
                (position.x, position.y)
            };
            format!("{dir:.0}°, {v:.2} m/s")
        }
    })
}

/// The summary the plot carries for assistive technology (and tests).
/// The marker of the design's drift now, at plot point `p`.
fn current_marker(p: [f64; 2]) -> Points<'static> {
    Points::new("the design's drift now", vec![p])
        .id("envelope_current")
        .color(Color32::WHITE)
        .shape(MarkerShape::Diamond)
        .radius(5.0)
}

/// Gives the plot `id` its accessible `label`, with the envelope's summary as its value.
fn describe(ui: &Ui, id: egui::Id, label: &str, data: &EnvelopeData<'_>) {
    let text = summary(data);
    ui.ctx().accesskit_node_builder(id, |node| {
        node.set_label(label);
        node.set_value(text);
    });
}

fn summary(data: &EnvelopeData<'_>) -> String {
    let count = |c: Color32| data.directions.iter().filter(|d| color(d) == c).count();
    format!(
        "{} directions: {} pass up to {} m/s, {} limited by a criterion, {} fail without drift",
        data.directions.len(),
        count(FULL),
        data.max_speed_mps,
        count(LIMITED),
        count(NONE)
    )
}

/// Draws the polar diagram; gives the index (into `data.directions`) of the direction
/// clicked.
pub fn polar(ui: &mut Ui, data: &EnvelopeData<'_>) -> Option<usize> {
    let v_max = data.max_speed_mps;
    let found = data.directions;
    let step = ring_step(v_max);
    // The markers, pickable: at the boundary, or on the rim for a failure without drift.
    let markers: Vec<(usize, PlotPoint)> = found
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let [x, y] = polar_point(d.direction_deg, d.max_speed_mps.unwrap_or(v_max));
            (k, PlotPoint::new(x, y))
        })
        .collect();
    let boundary: Vec<[f64; 2]> = found
        .iter()
        .map(|d| polar_point(d.direction_deg, d.max_speed_mps.unwrap_or(0.0)))
        .collect();
    let side = ui.available_width().clamp(240.0, 460.0);
    let reach = POLAR_REACH * v_max;
    let response = Plot::new("landing_envelope_polar")
        .width(side)
        .height(side)
        .data_aspect(1.0)
        // The labels' reach is the margin: the centre and scale stay put.
        .set_margin_fraction(egui::Vec2::ZERO)
        .include_x(-reach)
        .include_x(reach)
        .include_y(-reach)
        .include_y(reach)
        .show_axes(false)
        .show_grid(false)
        // (No x and y rulers at the hovered point: they mean nothing here.)
        .show_crosshair(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .label_formatter(|hover| hover_text(hover, true))
        .show(ui, |pui| {
            polar_grid(pui, v_max, step);
            shade(pui, &boundary, data.closed);
            let mut line = boundary.clone();
            if data.closed && line.len() > 2 {
                line.push(line[0]);
            }
            pui.line(
                Line::new("", PlotPoints::new(line))
                    .id("envelope_boundary")
                    .color(Color32::from_gray(200))
                    .width(1.5)
                    .allow_hover(false),
            );
            for (d, (k, p)) in found.iter().zip(&markers) {
                let name = format!("{}°: {}", d.direction_deg, (data.describe)(d));
                let mut points = Points::new(name, vec![[p.x, p.y]])
                    .id(("envelope_direction", *k))
                    .color(color(d))
                    .radius(4.0);
                if d.max_speed_mps.is_none() {
                    // Fails without drift: a red spoke and a cross on the rim.
                    pui.line(
                        Line::new("", vec![[0.0, 0.0], [p.x, p.y]])
                            .id(("envelope_failing", *k))
                            .color(NONE)
                            .style(LineStyle::dashed_dense())
                            .width(2.0)
                            .allow_hover(false),
                    );
                    points = points.shape(MarkerShape::Cross).radius(6.0);
                }
                pui.points(points);
            }
            if let Some((dir, v)) = data.current {
                pui.points(current_marker(polar_point(dir, v)));
            }
        });
    describe(
        ui,
        response.response.id,
        "Landing envelope polar plot",
        data,
    );
    clicked_point(&response, &markers)
}

/// The polar diagram's frame: speed rings every `step` (labelled in m/s) and the rim at
/// `v_max`, the 45° spokes labelled, the heading arrow and the aircraft at the centre.
fn polar_grid(pui: &mut PlotUi<'_>, v_max: f64, step: f64) {
    for k in 1.. {
        // (Rounded so that the labels read 0.3, not 0.30000000000000004.)
        let r = (f64::from(k) * step * 1e9).round() / 1e9;
        if r >= v_max - 1e-9 {
            break;
        }
        pui.line(
            Line::new("", circle(r))
                .id(("envelope_ring", k))
                .color(GRID)
                .width(1.0)
                .allow_hover(false),
        );
        let [x, y] = polar_point(337.5, r);
        pui.text(
            Text::new(
                "",
                PlotPoint::new(x, y),
                RichText::new(format!("{r} m/s")).small(),
            )
            .id(("envelope_ring_label", k))
            .color(Color32::GRAY)
            .anchor(Align2::LEFT_BOTTOM)
            .allow_hover(false),
        );
    }
    // The rim: the largest speed searched.
    pui.line(
        Line::new("", circle(v_max))
            .id("envelope_rim")
            .color(FULL.gamma_multiply(0.5))
            .style(LineStyle::dashed_loose())
            .width(1.0)
            .allow_hover(false),
    );
    let [x, y] = polar_point(337.5, v_max);
    pui.text(
        Text::new(
            "",
            PlotPoint::new(x, y),
            RichText::new(format!("{v_max} m/s")).small(),
        )
        .id("envelope_rim_label")
        .color(FULL)
        .anchor(Align2::LEFT_BOTTOM)
        .allow_hover(false),
    );
    for (k, name) in SPOKES.iter().enumerate() {
        let dir = 45.0 * k as f64;
        pui.line(
            Line::new("", vec![[0.0, 0.0], polar_point(dir, 1.05 * v_max)])
                .id(("envelope_spoke", k))
                .color(GRID)
                .width(if k % 2 == 0 { 1.0 } else { 0.5 })
                .allow_hover(false),
        );
        let [x, y] = polar_point(dir, 1.18 * v_max);
        let label = RichText::new(*name);
        pui.text(
            Text::new(
                "",
                PlotPoint::new(x, y),
                if k % 2 == 0 {
                    label.strong()
                } else {
                    label.small()
                },
            )
            .id(("envelope_spoke_label", k))
            .color(Color32::LIGHT_GRAY)
            .allow_hover(false),
        );
    }
    // The heading: an arrow off the nose, and the aircraft (a faint dart, nose up) at the
    // centre.
    pui.arrows(
        Arrows::new(
            "",
            vec![polar_point(0.0, 1.05 * v_max)],
            vec![polar_point(0.0, 1.12 * v_max)],
        )
        .id("envelope_heading")
        .color(Color32::WHITE)
        .allow_hover(false),
    );
    let s = 0.05 * v_max;
    pui.polygon(
        Polygon::new(
            "",
            vec![[0.0, s], [-0.6 * s, -0.8 * s], [0.6 * s, -0.8 * s]],
        )
        .id("envelope_aircraft")
        .stroke((1.0, Color32::from_gray(120)))
        .fill_color(Color32::from_white_alpha(12))
        .allow_hover(false),
    );
}

/// Shades the safe region inside the `boundary` points: a fan of triangles from the origin
/// (each convex, as the plot's polygons must be), round to the first when `closed`.
fn shade(pui: &mut PlotUi<'_>, boundary: &[[f64; 2]], closed: bool) {
    let n = boundary.len();
    let pairs = if closed && n > 2 {
        n
    } else {
        n.saturating_sub(1)
    };
    for k in 0..pairs {
        let (a, b) = (boundary[k], boundary[(k + 1) % n]);
        pui.polygon(
            Polygon::new("", vec![[0.0, 0.0], a, b])
                .id(("envelope_safe", k))
                .stroke((0.0, Color32::TRANSPARENT))
                .fill_color(FULL.gamma_multiply(0.18))
                .allow_hover(false),
        );
    }
}

/// Draws the speed-against-direction view; gives the index (into `data.directions`) of the
/// direction clicked.
pub fn cartesian(ui: &mut Ui, data: &EnvelopeData<'_>) -> Option<usize> {
    let v_max = data.max_speed_mps;
    let found = data.directions;
    let pts: Vec<(usize, PlotPoint)> = found
        .iter()
        .enumerate()
        .map(|(k, d)| {
            (
                k,
                PlotPoint::new(d.direction_deg, d.max_speed_mps.unwrap_or(0.0)),
            )
        })
        .collect();
    let response = Plot::new("landing_envelope_plot")
        .height(280.0)
        .include_x(0.0)
        .include_x(360.0)
        .include_y(0.0)
        .include_y(v_max)
        .allow_drag(false)
        .allow_scroll(false)
        .x_axis_label("drift direction [°] (0 nose first, 90 to the left)")
        .y_axis_label("largest passing drift [m/s]")
        .label_formatter(|hover| hover_text(hover, false))
        .show(ui, |pui| {
            let mut line: Vec<[f64; 2]> = pts.iter().map(|(_, p)| [p.x, p.y]).collect();
            // Close the envelope round 360°.
            if let Some(first) = found.first()
                && first.direction_deg == 0.0
            {
                line.push([360.0, first.max_speed_mps.unwrap_or(0.0)]);
            }
            pui.line(
                Line::new("", PlotPoints::new(line))
                    .color(Color32::from_gray(170))
                    .width(1.5),
            );
            pui.hline(
                HLine::new("", v_max)
                    .color(FULL.gamma_multiply(0.5))
                    .allow_hover(false),
            );
            for (k, d) in found.iter().enumerate() {
                let name = format!("{}°: {}", d.direction_deg, (data.describe)(d));
                pui.points(
                    Points::new(
                        name,
                        vec![[d.direction_deg, d.max_speed_mps.unwrap_or(0.0)]],
                    )
                    .id(("envelope_direction", k))
                    .color(color(d))
                    .radius(4.0),
                );
            }
            if let Some((dir, v)) = data.current {
                pui.points(current_marker([dir.rem_euclid(360.0), v]));
            }
        });
    describe(ui, response.response.id, "Landing envelope plot", data);
    clicked_point(&response, &pts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nose_is_up_and_the_left_is_left() {
        let close =
            |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12;
        assert!(close(polar_point(0.0, 2.0), [0.0, 2.0]));
        assert!(close(polar_point(90.0, 2.0), [-2.0, 0.0]));
        assert!(close(polar_point(180.0, 2.0), [0.0, -2.0]));
        assert!(close(polar_point(270.0, 2.0), [2.0, 0.0]));
        for dir in [0.0, 30.0, 135.0, 200.0, 359.0] {
            let [x, y] = polar_point(dir, 3.5);
            let (d, v) = polar_drift(PlotPoint::new(x, y));
            assert!(
                (d - dir).abs() < 1e-9 && (v - 3.5).abs() < 1e-12,
                "{dir}: {d} {v}"
            );
        }
    }

    #[test]
    fn rings_are_round_numbers_two_to_five_to_the_rim() {
        for (max, step) in [
            (12.0, 5.0),
            (4.0, 1.0),
            (8.0, 2.0),
            (100.0, 20.0),
            (0.3, 0.1),
        ] {
            let s = ring_step(max);
            assert!((s - step).abs() < 1e-12, "{max}: {s}");
            let rings = (max / s).floor();
            assert!((2.0..=5.0).contains(&rings), "{max}: {rings}");
        }
        assert_eq!(ring_step(f64::NAN), 1.0);
    }
}
