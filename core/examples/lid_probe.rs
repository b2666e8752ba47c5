//! Probe: hinged lids against the variable vent (scratch, not committed).
use airbag_core::document::design::Design;
use airbag_core::document::presets::preset;
use airbag_core::physics::hinged_lid::{Flap, LidAreaLaw};
use airbag_core::physics::vent::Vent;
use airbag_core::run::simulation::simulate;

/// A square curtain flap of areal density `rho_a` matching the variable vent's window.
fn plausible(v: &Vent, rho_a: f64, zeta: f64, limit: f64) -> Option<Vent> {
    let Vent::Variable {
        name,
        max_area_m2,
        open_pressure_pa,
        min_pressure_pa,
        max_pressure_pa,
        discharge,
    } = v
    else {
        return None;
    };
    let l = max_area_m2.sqrt();
    let probe = Flap::new(
        *max_area_m2,
        l,
        1.0,
        1.0,
        0.0,
        0.0,
        limit,
        0.0,
        LidAreaLaw::Curtain,
    );
    let full = probe.full_open_angle();
    let k = Flap::matching_stiffness(*max_area_m2, l, *min_pressure_pa, *max_pressure_pa, full);
    Some(Vent::Hinged {
        name: name.clone(),
        area_m2: *max_area_m2,
        length_m: l,
        mass_kg: rho_a * max_area_m2,
        stiffness_nm_per_rad: k,
        crack_pressure_pa: *min_pressure_pa,
        open_pressure_pa: *open_pressure_pa,
        damping_ratio: zeta,
        max_angle_deg: limit,
        restitution: 0.0,
        area_law: LidAreaLaw::Curtain,
        discharge: discharge.clone(),
    })
}

fn convert(d: &Design, rho_a: f64, zeta: f64, limit: f64) -> Design {
    let mut h = d.clone();
    for b in &mut h.bags {
        for v in &mut b.vents {
            if let Some(n) = plausible(v, rho_a, zeta, limit) {
                *v = n;
            }
        }
    }
    h
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).cloned().unwrap_or("tl-stream-2524.ron".into());
    let d = preset(&name).unwrap().unwrap();
    let base = simulate(&d).unwrap();
    let s = &base.summary;
    println!(
        "{name} static: n {:.2} p {:.0} W {:.0} s_end {:.3} v_end {:.2}",
        s.peak_g, s.peak_pressure_pa, s.work_j, s.end_height_m, s.end_velocity_mps
    );
    for (rho_a, zeta, limit) in [
        (2.4, 0.2, 45.0),
        (1.2, 0.2, 45.0),
        (4.8, 0.2, 45.0),
        (2.4, 0.05, 45.0),
        (2.4, 0.7, 45.0),
        (2.4, 0.2, 90.0),
        (0.1, 0.2, 45.0),
    ] {
        let h = convert(&d, rho_a, zeta, limit);
        let r = simulate(&h).unwrap();
        let s = &r.summary;
        let v = &s.bags[0].vents;
        let lid = v.iter().find(|v| v.max_lid_angle_deg.is_some()).unwrap();
        let f = h.bags[0].vents.iter().find_map(|v| v.flap()).unwrap();
        println!(
            "  rho_a {rho_a} zeta {zeta} lim {limit}: m {:.3} kg k {:.1} f {:.1} Hz | n {:.2} p {:.0} W {:.0} s_end {:.3} v_end {:.2} max angle {:.1} closings {} reopen {} {:?}",
            h.bags[0]
                .vents
                .iter()
                .find_map(|v| if let Vent::Hinged { mass_kg, .. } = v {
                    Some(*mass_kg)
                } else {
                    None
                })
                .unwrap(),
            f.stiffness,
            f.natural_frequency_hz(),
            s.peak_g,
            s.peak_pressure_pa,
            s.work_j,
            s.end_height_m,
            s.end_velocity_mps,
            lid.max_lid_angle_deg.unwrap(),
            lid.lid_closings,
            lid.lid_reopenings,
            s.end_reason
        );
    }
}
