use airbag_core::document::presets::preset;
use airbag_core::run::simulation::simulate;
fn main() {
    for name in [
        "tl-stream-2509-dynamic-lid.ron",
        "drop-rig-dynamic-lid.ron",
        "drop-rig-variable-vent.ron",
        "drop-rig-fixed-vent.ron",
    ] {
        let d = preset(name).unwrap().unwrap();
        let r = simulate(&d).unwrap();
        let s = &r.summary;
        let t = std::time::Instant::now();
        for _ in 0..100 {
            simulate(&d).unwrap();
        }
        println!(
            "{name}: n {:.2} p {:.0} W {:.0} s_end {:.3} v_end {:.2} max angle {:?} passes {} steps {} ({:?}/run)",
            s.peak_g,
            s.peak_pressure_pa,
            s.work_j,
            s.end_height_m,
            s.end_velocity_mps,
            s.bags
                .iter()
                .flat_map(|b| b.vents.iter().filter_map(|v| v.max_lid_angle_deg))
                .collect::<Vec<_>>(),
            s.passes,
            s.stats.steps,
            t.elapsed() / 100
        );
    }
}
