//! The four TL Stream presets against the paper's Table 2 (section 2.4).
//!
//! W must agree within 2 %. The rest depends on the bag geometry the paper does not give (the
//! presets' descriptions and docs/validation.md say what was chosen); the bounds below hold the current
//! agreement so a change that moves it is noticed.

use airbag_core::document::presets::preset;
use airbag_core::simulate;

/// `(id, n_max g, p_max Pa, W J, s_end m, v_end m/s)` as printed in Table 2.
const TABLE_2: [(&str, f64, f64, f64, f64, f64); 4] = [
    ("2524", 12.99, 13093.0, 49312.0, 0.06, -0.41),
    ("2104", 11.77, 12678.0, 49103.0, 0.09, -0.41),
    ("2581", 14.29, 13703.0, 48505.0, 0.00, -1.98),
    ("2509", 13.86, 13319.0, 48493.0, 0.00, -1.99),
];

#[test]
fn tl_stream_presets_against_table_2() {
    println!(
        "| ID | n_max [g] paper / here | p_max [Pa] paper / here | W [J] paper / here (diff) | s_end [m] paper / here | v_end [m/s] paper / here |"
    );
    println!("|---|---|---|---|---|---|");
    for (id, n, p, w, s, v) in TABLE_2 {
        let d = preset(&format!("tl-stream-{id}.ron")).unwrap().unwrap();
        let r = simulate(&d).unwrap().summary;
        let dw = r.work_j / w - 1.0;
        println!(
            "| {id} | {n:.2} / {:.2} | {p:.0} / {:.0} | {w:.0} / {:.0} ({:+.1} %) | {s:.2} / {:.3} | {v:.2} / {:.2} |",
            r.peak_g,
            r.peak_pressure_pa,
            r.work_j,
            100.0 * dw,
            r.end_height_m,
            r.end_velocity_mps
        );
        assert!(dw.abs() < 0.02, "{id}: W {} vs {w}", r.work_j);
        assert!(
            (r.peak_g / n - 1.0).abs() < 0.20,
            "{id}: n_max {} vs {n}",
            r.peak_g
        );
        assert!(
            (r.peak_pressure_pa / p - 1.0).abs() < 0.25,
            "{id}: p_max {} vs {p}",
            r.peak_pressure_pa
        );
        assert!(r.end_height_m < 0.1, "{id}: s_end {}", r.end_height_m);
        assert!(
            r.end_velocity_mps < 0.0 && r.end_velocity_mps > -2.0,
            "{id}: v_end {}",
            r.end_velocity_mps
        );
        assert!(
            !r.oscillating,
            "{id}: Table 2's sets passed the oscillation filter"
        );
    }
}
