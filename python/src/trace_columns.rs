//! A run's trace as named columns, keyed in the summary's style (`time_s`,
//! `bags[0].gauge_pressure_pa`, `bags[0].vents[1].mass_flow_kgps`, `seats[0].acceleration_g`):
//! the columns of `airbag simulate --csv`, in its order, each with its unit and a label for
//! people.

use airbag_core::Trace;

/// One column of a trace.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// Key, e.g. `bags[0].gauge_pressure_pa`.
    pub key: String,
    /// Unit, e.g. `Pa`; empty for a code.
    pub unit: &'static str,
    /// For people, with the names of the bag, vent, seat or point, e.g. `main gauge pressure`.
    pub label: String,
    /// One value per trace point.
    pub values: Vec<f64>,
}

fn column(key: String, unit: &'static str, label: String, values: &[f64]) -> Column {
    Column {
        key,
        unit,
        label,
        values: values.to_vec(),
    }
}

/// Every column of `trace`, in the CSV's order: the payload's motion, each bag with its vents
/// (a vent's flow regime coded 0 closed, 1 no flow, 2 subsonic, 3 choked), then, for
/// rigid-body runs, the body's attitude, rates and travel, each seat's acceleration, each
/// airframe point's clearance, each bag's mean stroke and the canopy's pull.
pub fn columns(trace: &Trace) -> Vec<Column> {
    let mut out = vec![
        column("time_s".into(), "s", "time".into(), &trace.time_s),
        column("height_m".into(), "m", "height".into(), &trace.height_m),
        column(
            "velocity_mps".into(),
            "m/s",
            "velocity".into(),
            &trace.velocity_mps,
        ),
        column(
            "acceleration_g".into(),
            "g",
            "acceleration".into(),
            &trace.accel_g,
        ),
        column("force_n".into(), "N", "bag force".into(), &trace.force_n),
    ];
    for (i, b) in trace.bags.iter().enumerate() {
        let (k, n) = (format!("bags[{i}]"), &b.name);
        for (field, unit, what, values) in [
            (
                "gauge_pressure_pa",
                "Pa",
                "gauge pressure",
                &b.gauge_pressure_pa,
            ),
            ("volume_m3", "m^3", "volume", &b.volume_m3),
            ("gas_mass_kg", "kg", "gas mass", &b.gas_mass_kg),
            ("temperature_k", "K", "temperature", &b.temperature_k),
            ("mass_flow_kgps", "kg/s", "mass flow", &b.mass_flow_kgps),
        ] {
            out.push(column(
                format!("{k}.{field}"),
                unit,
                format!("{n} {what}"),
                values,
            ));
        }
        for (j, v) in b.vents.iter().enumerate() {
            let (kv, nv) = (format!("{k}.vents[{j}]"), format!("{n}/{}", v.name));
            out.push(column(
                format!("{kv}.area_m2"),
                "m^2",
                format!("{nv} area"),
                &v.area_m2,
            ));
            out.push(column(
                format!("{kv}.mass_flow_kgps"),
                "kg/s",
                format!("{nv} mass flow"),
                &v.mass_flow_kgps,
            ));
            let regime: Vec<f64> = v.regime.iter().map(|r| f64::from(r.code())).collect();
            out.push(column(
                format!("{kv}.regime"),
                "",
                format!("{nv} regime (0 closed, 1 no flow, 2 subsonic, 3 choked)"),
                &regime,
            ));
            if !v.lid_angle_deg.is_empty() {
                out.push(column(
                    format!("{kv}.lid_angle_deg"),
                    "deg",
                    format!("{nv} lid angle"),
                    &v.lid_angle_deg,
                ));
            }
        }
    }
    if let Some(l) = &trace.landing {
        for (key, unit, label, values) in [
            ("pitch_deg", "deg", "pitch", &l.pitch_deg),
            ("roll_deg", "deg", "roll", &l.roll_deg),
            ("yaw_deg", "deg", "yaw", &l.yaw_deg),
            ("pitch_rate_dps", "deg/s", "pitch rate", &l.pitch_rate_dps),
            ("roll_rate_dps", "deg/s", "roll rate", &l.roll_rate_dps),
            ("x_m", "m", "CG x", &l.x_m),
            ("y_m", "m", "CG y", &l.y_m),
            ("z_m", "m", "CG height", &l.z_m),
            (
                "ground_speed_mps",
                "m/s",
                "ground speed",
                &l.ground_speed_mps,
            ),
        ] {
            out.push(column(key.into(), unit, label.into(), values));
        }
        for (k, q) in l.seat_g.iter().enumerate() {
            out.push(column(
                format!("seats[{k}].acceleration_g"),
                "g",
                format!("seat {} acceleration", q.name),
                &q.values,
            ));
        }
        for (k, q) in l.clearance_m.iter().enumerate() {
            out.push(column(
                format!("points[{k}].clearance_m"),
                "m",
                format!("{} clearance", q.name),
                &q.values,
            ));
        }
        for (k, q) in l.bag_stroke_m.iter().enumerate() {
            out.push(column(
                format!("bags[{k}].stroke_m"),
                "m",
                format!("{} mean stroke", q.name),
                &q.values,
            ));
        }
        if !l.canopy_force_n.is_empty() {
            for (key, label, values) in [
                ("canopy.force_n", "canopy pull", &l.canopy_force_n),
                ("canopy.force_x_n", "canopy pull x", &l.canopy_force_x_n),
                ("canopy.force_y_n", "canopy pull y", &l.canopy_force_y_n),
            ] {
                out.push(column(key.into(), "N", label.into(), values));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::document::presets::preset;

    /// The columns are the CSV's, one for one, in its order and with its values.
    fn same_as_csv(name: &str) {
        let d = preset(name).unwrap().unwrap();
        let run = airbag_core::simulate(&d).unwrap();
        let cols = columns(&run.trace);
        let csv = run.trace.to_csv();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header.len(), cols.len(), "{name}");
        for (h, c) in header.iter().zip(&cols) {
            assert!(
                h.ends_with(&format!("[{}]", c.unit))
                    || (c.unit.is_empty() && h.contains("regime")),
                "{name}: {h} against {} [{}]",
                c.key,
                c.unit
            );
            assert_eq!(c.values.len(), run.trace.len(), "{}", c.key);
        }
        for (row, line) in lines.enumerate() {
            for (field, c) in line.split(',').zip(&cols) {
                let v: f64 = field.parse().unwrap();
                assert_eq!(v.to_bits(), c.values[row].to_bits(), "{} row {row}", c.key);
            }
        }
    }

    #[test]
    fn vertical_and_rigid_body_columns_are_the_csvs() {
        same_as_csv("tl-stream-2509-dynamic-lid.ron");
        same_as_csv("tl-stream-canopy-drag.ron");
    }
}
