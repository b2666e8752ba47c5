//! The Airbag Workbench: a desktop window (`airbag-workbench [DESIGN]` opens on the last
//! session, or on the design file given; `--help` says so), or (built for `wasm32` by
//! `app/web/build.sh`) the same app on the canvas of `app/web/index.html`.

use airbag_workbench::WorkbenchApp;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    use airbag_workbench::launch::{self, Launch};
    use std::process::ExitCode;

    let design = match launch::parse(std::env::args_os().skip(1)) {
        Launch::Window(design) => design,
        Launch::Help => {
            print!("{}", launch::usage());
            return ExitCode::SUCCESS;
        }
        Launch::Version => {
            println!("airbag-workbench {}", env!("CARGO_PKG_VERSION"));
            return ExitCode::SUCCESS;
        }
        Launch::Wrong(why) => {
            eprintln!("airbag-workbench: {why}\n\n{}", launch::usage());
            return ExitCode::from(2);
        }
    };
    if let Some(reason) = launch::missing_display(|v| std::env::var_os(v)) {
        eprintln!("{}", launch::no_window(&reason));
        return ExitCode::FAILURE;
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("Airbag Workbench")
            .with_inner_size([1440.0, 900.0])
            .with_min_inner_size([900.0, 560.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    let started = eframe::run_native(
        "airbag-workbench",
        options,
        Box::new(move |cc| {
            let mut app = WorkbenchApp::new(cc);
            if let Some(path) = design {
                // A file that does not open is shown in the error dialog; the session stays.
                let _ = app.open_path(&path);
            }
            Ok(Box::new(app))
        }),
    );
    match started {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{}", launch::no_window(&launch::start_error(&e)));
            ExitCode::FAILURE
        }
    }
}

/// In the browser: starts eframe's web runner on the page's `airbag_canvas`. A panic is shown
/// on the page by `index.html` (its `airbagHook("panic", …)`), over the canvas.
#[cfg(target_arch = "wasm32")]
fn main() {
    use wasm_bindgen::JsCast as _;

    let runner = eframe::WebRunner::new();
    // eframe's own hook logs the panic to the console; this one also tells the page.
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        previous(info);
        airbag_workbench::web_hook("panic", &info.to_string());
    }));
    wasm_bindgen_futures::spawn_local(async move {
        let canvas = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id("airbag_canvas"))
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok());
        let Some(canvas) = canvas else {
            airbag_workbench::web_hook("panic", "the page has no canvas #airbag_canvas");
            return;
        };
        let started = runner
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(|cc| Ok(Box::new(WorkbenchApp::new(cc)))),
            )
            .await;
        match started {
            Ok(()) => airbag_workbench::web_hook("started", ""),
            Err(e) => airbag_workbench::web_hook("panic", &format!("cannot start: {e:?}")),
        }
    });
}
