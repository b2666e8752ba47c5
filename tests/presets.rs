//! Every built-in preset loads from `presets/`, validates, simulates and round-trips.

use airbag_core::document::io::{self, Format};
use airbag_core::document::presets::PRESETS;
use airbag_core::simulate;
use std::path::Path;

fn presets_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../presets"))
}

#[test]
fn every_preset_file_loads_validates_and_simulates() {
    let mut seen = 0;
    for entry in std::fs::read_dir(presets_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "ron") {
            continue;
        }
        let Ok(design) = io::load_design(&path) else {
            // Sidecar files (sweep and dispersion specs) are not designs.
            let name = path.to_string_lossy();
            if name.contains("dispersion") {
                let text = std::fs::read_to_string(&path).unwrap();
                let spec: airbag_core::study::dispersion::DispersionSpec =
                    io::parse(&text, Format::Ron, Some(&name)).unwrap();
                assert!(!spec.description.is_empty(), "{name} needs a description");
            } else {
                assert!(name.contains("sweep"), "{} does not load", path.display());
            }
            continue;
        };
        design
            .validate()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let run = simulate(&design).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let s = &run.summary;
        assert!(s.peak_g.is_finite() && s.peak_pressure_pa.is_finite() && s.work_j > 0.0);
        assert!(
            !design.description.is_empty(),
            "{} needs a description",
            path.display()
        );
        seen += 1;
    }
    assert!(seen >= 8, "only {seen} presets");
}

#[test]
fn built_in_presets_match_the_files() {
    for (name, text) in PRESETS {
        let on_disk = std::fs::read_to_string(presets_dir().join(name)).unwrap();
        assert_eq!(&on_disk, text, "{name}");
    }
}

#[test]
fn presets_round_trip_losslessly_through_ron_and_json() {
    for (name, text) in PRESETS {
        let d = io::parse_design(text, Format::Ron, Some(name)).unwrap();
        for f in [Format::Ron, Format::Json] {
            let back = io::parse_design(&io::to_string(&d, f), f, None).unwrap();
            assert_eq!(back, d, "{name} via {f:?}");
        }
    }
}

#[test]
fn saving_is_atomic_and_reloads_identically() {
    let dir = std::env::temp_dir().join(format!("airbag-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("design.ron");
    let d = airbag_core::document::presets::default_design();
    io::save_design(&path, &d).unwrap();
    assert_eq!(io::load_design(&path).unwrap(), d);
    // No temporary file is left behind.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
    // A failing save (target is a directory) leaves the previous file as it was.
    let before = std::fs::read(&path).unwrap();
    let blocked = dir.join("blocked.ron");
    std::fs::create_dir_all(blocked.join("x")).unwrap();
    assert!(io::save_design(&blocked, &d).is_err());
    assert_eq!(std::fs::read(&path).unwrap(), before);
    std::fs::remove_dir_all(&dir).unwrap();
}
