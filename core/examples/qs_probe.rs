use airbag_core::document::presets::preset;
use airbag_core::run::simulation::simulate;
fn main() {
    for name in [
        "tl-stream.ron",
        "tl-stream-2524.ron",
        "tl-stream-2104.ron",
        "tl-stream-2581.ron",
        "tl-stream-2509.ron",
        "drop-rig-variable-vent.ron",
    ] {
        let d = preset(name).unwrap().unwrap();
        let base = simulate(&d).unwrap();
        let nb: std::collections::HashMap<_, _> = base.summary.numbers().into_iter().collect();
        let mut h = d.clone();
        for b in &mut h.bags {
            for v in &mut b.vents {
                if let Some(n) = v.hinged_like(v.max_area().sqrt(), 1e-10, 1.0, 30.0) {
                    *v = n;
                }
            }
        }
        let r = simulate(&h).unwrap();
        let mut errs: Vec<(f64, String, f64, f64)> = r
            .summary
            .numbers()
            .into_iter()
            .filter_map(|(k, x)| {
                nb.get(&k)
                    .map(|&y| ((x - y).abs() / y.abs().max(1e-300), k, x, y))
            })
            .collect();
        errs.sort_by(|a, b| b.0.total_cmp(&a.0));
        println!(
            "{name}: steps {} vs {}",
            r.summary.stats.steps, base.summary.stats.steps
        );
        for e in errs.iter().take(4) {
            println!("   {:.2e} {} {} {}", e.0, e.1, e.2, e.3);
        }
    }
}
