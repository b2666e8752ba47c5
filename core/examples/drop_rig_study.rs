//! The drop rig's 7 g (docs/validation.md, "Hinged lid"): the least peak g over a grid of
//! hinged flaps, and the fixed and variable vents under a plate-limited volume law (the force
//! acting on the 364 × 305 mm plate only). `cargo run --release -p airbag_core --example
//! drop_rig_study`.
use airbag_core::document::presets::preset;
use airbag_core::physics::discharge::DischargeModel;
use airbag_core::physics::shape::Shape;
use airbag_core::physics::vent::Vent;
use airbag_core::run::simulation::simulate;

fn flap(area: f64, mass: f64, crack: f64, span: f64, membrane: f64, zeta: f64) -> Vent {
    let mut v = Vent::square_flap("lid", area, mass, crack, crack + span, membrane, zeta);
    if let Vent::Hinged { discharge, .. } = &mut v {
        *discharge = DischargeModel::PaperEq10;
    }
    v
}

/// A semicylinder of radius r, length l pressed by a plate of area a_plate: dV/dh = min(l(rk − 2h), a_plate).
fn plate_limited(r: f64, l: f64, a_plate: f64) -> Shape {
    let k = 1.0 + std::f64::consts::PI / 2.0;
    let n = 200;
    let h0 = r;
    let mut hs = Vec::new();
    let mut vs = Vec::new();
    let v0 = l * (r * h0 * k - h0 * h0);
    let mut v = v0;
    let dh = h0 / n as f64;
    let mut pts = vec![(h0, v0)];
    for i in (0..n).rev() {
        let hm = (i as f64 + 0.5) * dh;
        v -= (l * (r * k - 2.0 * hm)).min(a_plate) * dh;
        pts.push((i as f64 * dh, v.max(0.0)));
    }
    pts.reverse();
    for (h, v) in pts {
        hs.push(h);
        vs.push(v);
    }
    Shape::Table {
        heights_m: hs,
        volumes_m3: vs,
        fabric_area_m2: 1.0,
    }
}

fn main() {
    fabric_study();
    let fixed = preset("drop-rig-fixed-vent.ron").unwrap().unwrap();
    let var = preset("drop-rig-variable-vent.ron").unwrap().unwrap();
    println!(
        "fixed {:.2} g, variable {:.2} g",
        simulate(&fixed).unwrap().summary.peak_g,
        simulate(&var).unwrap().summary.peak_g
    );
    let mut best = (f64::INFINITY, String::new());
    for mass in [0.01, 0.045, 0.1] {
        for crack in [0.0, 1000.0, 2500.0, 4000.0, 5500.0, 8000.0] {
            for span in [300.0, 1000.0, 3000.0, 10000.0, 30000.0] {
                for membrane in [0.0, 5500.0] {
                    for zeta in [0.2, 1.0] {
                        let mut d = var.clone();
                        d.bags[0].vents[0] = flap(0.0118, mass, crack, span, membrane, zeta);
                        let Ok(r) = simulate(&d) else {
                            println!("fail");
                            continue;
                        };
                        let g = r.summary.peak_g;
                        if g < best.0 {
                            best = (
                                g,
                                format!(
                                    "m {mass} crack {crack} span {span} membrane {membrane} zeta {zeta}: {g:.2} g p {:.0} end {:.3} {:?}",
                                    r.summary.peak_pressure_pa,
                                    r.summary.end_height_m,
                                    r.summary.end_reason
                                ),
                            );
                        }
                    }
                }
            }
        }
    }
    println!("best hinged: {}", best.1);
    // Plate-limited law: calibrate the length to 12.5 g with the fixed vent.
    let a_plate = 0.364 * 0.305;
    for l in [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0] {
        let mut f = fixed.clone();
        f.bags[0].shape = plate_limited(0.3, l, a_plate);
        let rf = simulate(&f).unwrap();
        let mut v = var.clone();
        v.bags[0].shape = plate_limited(0.3, l, a_plate);
        let rv = simulate(&v).unwrap();
        let mut h = var.clone();
        h.bags[0].shape = plate_limited(0.3, l, a_plate);
        h.bags[0].vents[0] = flap(0.0118, 0.045, 1000.0, 2000.0, 5500.0, 0.2);
        let rh = simulate(&h).unwrap();
        println!(
            "plate-limited l {l}: fixed {:.2} g (end {:.3} {:?}), variable {:.2} g (end {:.3}), hinged 45 g {:.2} g p {:.0}",
            rf.summary.peak_g,
            rf.summary.end_height_m,
            rf.summary.end_reason,
            rv.summary.peak_g,
            rv.summary.end_height_m,
            rh.summary.peak_g,
            rh.summary.peak_pressure_pa
        );
    }
}

/// Fabric stretch: the fixed and the variable vent with a compliant fabric of membrane
/// stiffness `E·t` (N/m), ν 0.3, radius 0.3 m.
#[allow(dead_code)]
fn fabric_study() {
    use airbag_core::physics::fabric::Fabric;
    let fixed = preset("drop-rig-fixed-vent.ron").unwrap().unwrap();
    let var = preset("drop-rig-variable-vent.ron").unwrap().unwrap();
    for et in [f64::INFINITY, 1e6, 3e5, 1e5, 3e4, 1e4, 3e3] {
        let mut row = Vec::new();
        for d in [&fixed, &var] {
            let mut d = d.clone();
            if et.is_finite() {
                d.bags[0].fabric = Some(Fabric {
                    membrane_stiffness_n_per_m: et,
                    poisson: 0.3,
                    radius_m: None,
                });
            }
            let r = simulate(&d).unwrap();
            row.push(format!(
                "{:.2} g (p {:.0}, end {:.3} {:?})",
                r.summary.peak_g,
                r.summary.peak_pressure_pa,
                r.summary.end_height_m,
                r.summary.end_reason
            ));
        }
        println!("E·t {et:e} N/m: fixed {} variable {}", row[0], row[1]);
    }
}
