//! Exports: the current trace as CSV, and the plots as a PNG cropped from a screenshot.

use airbag_core::Run;
use egui::{ColorImage, Rect};
use std::path::Path;

/// Writes the run's trace as CSV (names and units in the header), atomically (a download in
/// the browser).
pub fn write_csv(path: &Path, run: &Run) -> Result<(), String> {
    crate::state::platform::save_bytes(path, run.trace.to_csv().into_bytes())
}

/// Crops `image` (a whole-window screenshot) to `rect` (in points) and writes it as PNG.
pub fn write_png(
    path: &Path,
    image: &ColorImage,
    rect: Rect,
    pixels_per_point: f32,
) -> Result<(), String> {
    let full = Rect::from_min_size(
        egui::Pos2::ZERO,
        egui::vec2(image.size[0] as f32, image.size[1] as f32) / pixels_per_point,
    );
    let rect = rect.intersect(full);
    if !rect.is_positive() {
        return Err("the plots are not on screen".into());
    }
    let cropped = image.region(&rect, Some(pixels_per_point));
    let [w, h] = cropped.size;
    let bytes: Vec<u8> = cropped.pixels.iter().flat_map(|c| c.to_array()).collect();
    let mut png = Vec::new();
    {
        use image::ImageEncoder as _;
        image::codecs::png::PngEncoder::new(&mut png)
            .write_image(&bytes, w as u32, h as u32, image::ExtendedColorType::Rgba8)
            .map_err(|e| format!("cannot encode PNG: {e}"))?;
    }
    crate::state::platform::save_bytes(path, png)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_is_cropped_and_written() {
        let img = ColorImage::new([40, 30], vec![egui::Color32::RED; 40 * 30]);
        let dir = std::env::temp_dir().join(format!("airbag-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("p.png");
        write_png(
            &path,
            &img,
            Rect::from_min_max(egui::pos2(5.0, 5.0), egui::pos2(15.0, 10.0)),
            2.0,
        )
        .unwrap();
        let back = image::open(&path).unwrap();
        assert_eq!((back.width(), back.height()), (20, 10));
        assert!(
            write_png(
                &path,
                &img,
                Rect::from_min_max(egui::pos2(500.0, 5.0), egui::pos2(600.0, 10.0)),
                1.0
            )
            .is_err()
        );
    }
}
