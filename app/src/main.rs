//! The Airbag Workbench desktop application: `airbag-workbench [DESIGN]` opens on the last
//! session, or on the design file given.

use airbag_workbench::WorkbenchApp;

fn main() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("Airbag Workbench")
            .with_inner_size([1440.0, 900.0])
            .with_min_inner_size([900.0, 560.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    eframe::run_native(
        "airbag-workbench",
        options,
        Box::new(|cc| {
            let mut app = WorkbenchApp::new(cc);
            if let Some(path) = std::env::args_os().nth(1) {
                // A file that does not open is shown in the error dialog; the session stays.
                let _ = app.open_path(std::path::Path::new(&path));
            }
            Ok(Box::new(app))
        }),
    )
}
