//! Picking a point of a scatter plot with the mouse.

use egui_plot::{PlotPoint, PlotResponse};

/// Within this distance of the click (screen points), a plotted point is picked.
pub const PICK_RADIUS: f32 = 8.0;

/// The key of the point nearest a click on the plot, if one lies within [`PICK_RADIUS`].
pub fn clicked_point<K: Copy, R>(
    response: &PlotResponse<R>,
    points: &[(K, PlotPoint)],
) -> Option<K> {
    if !response.response.clicked() {
        return None;
    }
    let pos = response.response.interact_pointer_pos()?;
    points
        .iter()
        .map(|(k, p)| (*k, response.transform.position_from_point(p).distance(pos)))
        .filter(|(_, d)| *d < PICK_RADIUS)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(k, _)| k)
}
