use airbag_core::document::presets::preset;
use airbag_core::physics::discharge::DischargeModel;
use airbag_core::physics::hinged_lid::{Flap, LidAreaLaw};
use airbag_core::physics::vent::Vent;
use airbag_core::run::simulation::{RunOptions, simulate_with};
fn main() {
    let mut h = preset("tl-stream-2509.ron").unwrap().unwrap();
    for b in &mut h.bags {
        for v in &mut b.vents {
            if let Vent::Variable { max_area_m2, .. } = v {
                let area = *max_area_m2;
                let l = area.sqrt();
                let probe = Flap::new(area, l, 1.0, 1.0, 0.0, 0.0, 90.0, 0.0, LidAreaLaw::Curtain);
                *v = Vent::Hinged {
                    name: "lid".into(),
                    area_m2: area,
                    length_m: l,
                    mass_kg: 0.1,
                    stiffness_nm_per_rad: Flap::matching_stiffness(
                        area,
                        l,
                        8000.0,
                        10200.0,
                        probe.full_open_angle(),
                    ),
                    crack_pressure_pa: 8000.0,
                    open_pressure_pa: 12000.0,
                    damping_ratio: 0.1,
                    max_angle_deg: 35.0,
                    restitution: 0.0,
                    area_law: LidAreaLaw::Curtain,
                    discharge: DischargeModel::PaperEq10,
                };
            }
        }
    }
    let r = simulate_with(&h, RunOptions { trace: true }).unwrap();
    for e in &r.events {
        println!("{:.5} {:?} {:?} {:?}", e.t, e.kind, e.bag, e.vent);
    }
    let vt = &r.trace.bags[2].vents[1];
    for (k, t) in r.trace.time_s.iter().enumerate() {
        if k % 3 == 0 && *t < 0.2 {
            println!(
                "{t:.5} {:.3} {:.0}",
                vt.lid_angle_deg[k], r.trace.bags[0].gauge_pressure_pa[k]
            );
        }
    }
}
