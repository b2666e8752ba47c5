//! What a rigid-body run watches besides the stroke: attitude extremes, seat peaks, the first
//! airframe strike, the support margin and the tip-over verdict, and the landing's trace
//! columns. The simulation feeds it every accepted step, and locates the extremes (the
//! largest pitch and roll, the seats' peaks, the least support margin) between the steps on
//! the dense output, as it does the stroke's peak deceleration.
//!
//! **Tip-over** (after Messuri & Klein 1985 and Papadopoulos & Rey 1996, the force-angle
//! family of stability measures): the support polygon is the convex hull, on the ground, of
//! every bag strip's footprint edges and every airframe point, whether touching or not — the
//! places the body could come to rest on. The margin is the signed distance of the CG's
//! projection along gravity from that polygon's boundary (positive inside). The body has
//! tipped over when it ends the landing with the CG outside the polygon (it is still going
//! over the outermost support) or tilts past 90°.

use crate::document::landing_section::{REST_RATE, REST_SPEED, REST_TIME};
use crate::physics::rigid_body::{convex_hull_of_sorted, euler, hull_order, support_margin, tilt};
use crate::physics::spine::{SpineModel, dri_response};
use crate::run::model::Model;
use crate::run::model::body::{BodyModel, Loads, Pose};
use crate::run::peak::Peak;
use crate::run::results::{
    CanopySummary, LandingEnergy, LandingSummary, LandingTrace, NamedSeries, SeatSummary, Strike,
    Trace,
};
use nalgebra::Vector2;

/// The rigid body's bookkeeping during a run.
#[derive(Clone, Debug)]
pub(crate) struct Watch {
    /// Per seat, its peak acceleration (g).
    pub(crate) seat_peaks: Vec<Peak>,
    /// End of the landing (s); infinite until the stroke ends.
    pub(crate) end_time: f64,
    /// Time followed after the stroke (s).
    pub(crate) settle_time: f64,
    /// The largest `|pitch|` (rad), refined between steps.
    pub(crate) pitch_peak: Peak,
    /// The largest `|roll|` (rad), refined between steps.
    pub(crate) roll_peak: Peak,
    /// The least support margin, as the largest of its negative (m), refined between steps.
    pub(crate) margin_peak: Peak,
    /// `|pitch|` (rad) at the last observation.
    pub(crate) last_pitch: f64,
    /// `|roll|` (rad) at the last observation.
    pub(crate) last_roll: f64,
    /// The support margin at the last observation (m).
    pub(crate) last_margin: f64,
    last_tilt: f64,
    struck: Vec<bool>,
    strike: Option<(usize, f64)>,
    initial_energy: f64,
    /// The support polygon at the step ends.
    support: Support,
    /// The support polygon for the margin between the steps (a margin found there is
    /// refined on the dense output through a shared reference).
    pub(crate) probe: std::cell::RefCell<Support>,
    /// The last observation's attitude and ground position, as bits: the rotation, the CG's
    /// ground point and its projection along gravity ([`Self::observe`]).
    last_key: Option<[u64; 13]>,
    /// Since when the body has been at rest (s), if it is.
    rest_since: Option<f64>,
    last_t: f64,
    /// The canopy's largest pull (N), for designs with a canopy pull.
    pub(crate) canopy_peak: Option<Peak>,
    /// When the riser release fired (s).
    pub(crate) released: Option<f64>,
}

/// The support polygon's buffers ([`Support::margin`]).
#[derive(Clone, Debug, Default)]
pub(crate) struct Support {
    /// The support polygon's candidate points on the ground, in a fixed order.
    pts: Vec<Vector2<f64>>,
    /// `pts` in [`hull_order`] at the last observation: the order moves little between
    /// steps, so re-sorting it by insertion costs about one comparison a point.
    order: Vec<usize>,
    sorted: Vec<Vector2<f64>>,
    hull: Vec<Vector2<f64>>,
}

/// How far a body moving at `speed` (m/s) and turning at `rate` (rad/s) is from rest (–):
/// `max(speed/REST_SPEED, rate/REST_RATE) − 1`, negative at rest. The one definition of rest,
/// for the watch, for locating the moment of coming to rest inside a step, and for the
/// warning that a landing was cut off while moving.
pub(crate) fn rest_excess(speed: f64, rate: f64) -> f64 {
    (speed / REST_SPEED).max(rate / REST_RATE) - 1.0
}

/// [`rest_excess`] of the body at state `y` (the rate's size is the same in either frame).
pub(crate) fn rest_measure(model: &Model, y: &[f64]) -> f64 {
    let e = model.body_index();
    let v = (y[e] * y[e] + y[e + 1] * y[e + 1] + y[crate::run::model::V].powi(2)).sqrt();
    let w = (y[e + 6] * y[e + 6] + y[e + 7] * y[e + 7] + y[e + 8] * y[e + 8]).sqrt();
    rest_excess(v, w)
}

impl Watch {
    /// Starts watching from the touch-down state `y0`.
    pub(crate) fn new(model: &Model, body: &BodyModel, y0: &[f64]) -> Self {
        let mut w = Self {
            seat_peaks: body
                .seats
                .iter()
                .map(|(_, r)| Peak::new(0.0, model.point_accel_g(body, y0, r)))
                .collect(),
            end_time: f64::INFINITY,
            settle_time: body.settle_time,
            pitch_peak: Peak::new(0.0, 0.0),
            roll_peak: Peak::new(0.0, 0.0),
            margin_peak: Peak::new(0.0, f64::NEG_INFINITY),
            last_pitch: 0.0,
            last_roll: 0.0,
            last_margin: f64::INFINITY,
            last_tilt: 0.0,
            struck: vec![false; body.points.len()],
            strike: None,
            initial_energy: model.body_energy(body, y0),
            support: Support::default(),
            probe: std::cell::RefCell::new(Support::default()),
            last_key: None,
            rest_since: None,
            last_t: 0.0,
            canopy_peak: body
                .canopy
                .as_ref()
                .map(|_| Peak::new(0.0, model.canopy_force(body, y0).norm())),
            released: None,
        };
        w.observe(body, &model.pose(body, y0), 0.0);
        w.pitch_peak = Peak::resolved(0.0, w.last_pitch);
        w.roll_peak = Peak::resolved(0.0, w.last_roll);
        w.margin_peak = Peak::resolved(0.0, -w.last_margin);
        w
    }

    /// Whether airframe point `k` has touched the ground.
    pub(crate) fn struck(&self, k: usize) -> bool {
        self.struck[k]
    }

    /// Airframe point `k` touched the ground at `t` (s).
    pub(crate) fn strike(&mut self, k: usize, t: f64) {
        self.struck[k] = true;
        if self.strike.is_none() {
            self.strike = Some((k, t));
        }
    }

    /// True once the body has tilted past 90°: nothing after that is a landing.
    pub(crate) fn beyond_recovery(&self) -> bool {
        self.last_tilt > std::f64::consts::FRAC_PI_2
    }

    /// True once the body has been at rest ([`REST_SPEED`], [`REST_RATE`]) for [`REST_TIME`].
    pub(crate) fn settled(&self) -> bool {
        self.rest_end().is_some_and(|t| self.last_t >= t)
    }

    /// When the body will have been at rest for [`REST_TIME`] if it stays at rest (s): the
    /// simulation ends a step there, so that the landing's end does not depend on where the
    /// steps fall.
    pub(crate) fn rest_end(&self) -> Option<f64> {
        self.rest_since.map(|t0| t0 + REST_TIME)
    }

    /// True when the body came to rest at the last observation, at `t` (s).
    pub(crate) fn came_to_rest_at(&self, t: f64) -> bool {
        self.rest_since == Some(t)
    }

    /// The body came to rest at `t` (s), located inside the last step.
    pub(crate) fn set_rest_start(&mut self, t: f64) {
        if self.rest_since.is_some() {
            self.rest_since = Some(t);
        }
    }

    /// Takes in the body's `pose` at time `t` (s): whether it is at rest, and its attitude,
    /// tilt and support margin there (the simulation takes the extremes from these,
    /// [`Self::pitch_peak`] and its siblings).
    pub(crate) fn observe(&mut self, body: &BodyModel, pose: &Pose, t: f64) {
        let resting = rest_excess(pose.vel.norm(), pose.w_body.norm()) < 0.0;
        self.rest_since = if resting {
            self.rest_since.or(Some(t))
        } else {
            None
        };
        self.last_t = t;
        // The attitude's extremes, the tilt and the support margin are functions of the
        // rotation, the CG's ground point and its projection along gravity alone: where those
        // are the same to the bit as at the last observation (a level landing stays level),
        // so are they.
        let cg = cg_projection(body, pose);
        let mut key = [0u64; 13];
        for (k, v) in pose
            .r
            .iter()
            .chain(&[pose.pos.x, pose.pos.y, cg.x, cg.y])
            .enumerate()
        {
            key[k] = v.to_bits();
        }
        if self.last_key == Some(key) {
            return;
        }
        self.last_key = Some(key);
        let (pitch, roll, _) = euler(&pose.r);
        self.last_pitch = pitch.abs();
        self.last_roll = roll.abs();
        self.last_tilt = tilt(&pose.r);
        self.last_margin = self.support.margin(body, pose, cg);
    }
}

/// `|pitch|` of the body at `pose` (rad): what [`Watch::pitch_peak`] follows.
pub(crate) fn pitch_of(pose: &Pose) -> f64 {
    euler(&pose.r).0.abs()
}

/// `|roll|` of the body at `pose` (rad): what [`Watch::roll_peak`] follows.
pub(crate) fn roll_of(pose: &Pose) -> f64 {
    euler(&pose.r).1.abs()
}

/// The CG's projection along gravity onto the ground (m, ground frame).
#[inline]
pub(crate) fn cg_projection(body: &BodyModel, pose: &Pose) -> Vector2<f64> {
    let g = body.gravity;
    let k = pose.pos.z / g.z;
    Vector2::new(pose.pos.x - g.x * k, pose.pos.y - g.y * k)
}

impl Support {
    /// The support margin with the body at `pose` and the CG's projection `cg` (m), see the
    /// module docs.
    pub(crate) fn margin(&mut self, body: &BodyModel, pose: &Pose, cg: Vector2<f64>) -> f64 {
        let c = Vector2::new(pose.pos.x, pose.pos.y);
        self.pts.clear();
        for (strips, e) in body.strips.iter().zip(&body.edges) {
            let e = pose.offset(e);
            // The strips lie on a line: its two ends span the bag's hull.
            let ends = [strips.first(), strips.last()];
            for s in ends.into_iter().flatten() {
                let d = pose.offset(&s.r);
                self.pts.push(c + Vector2::new(d.x + e.x, d.y + e.y));
                self.pts.push(c + Vector2::new(d.x - e.x, d.y - e.y));
            }
        }
        for (_, r) in &body.points {
            let d = pose.offset(r);
            self.pts.push(c + Vector2::new(d.x, d.y));
        }
        if self.order.len() != self.pts.len() {
            self.order = (0..self.pts.len()).collect();
        }
        // Insertion sort from the last order: the same sequence of points as a fresh sort
        // (points that compare equal are equal to the bit).
        let pts = &self.pts;
        for k in 1..self.order.len() {
            let mut j = k;
            while j > 0 && hull_order(&pts[self.order[j - 1]], &pts[self.order[j]]).is_gt() {
                self.order.swap(j - 1, j);
                j -= 1;
            }
        }
        self.sorted.clear();
        self.sorted.extend(self.order.iter().map(|&k| pts[k]));
        convex_hull_of_sorted(&self.sorted, &mut self.hull);
        support_margin(&self.hull, cg)
    }
}

impl Watch {
    /// The landing's summary at the end of the run (state `y_end` at `t_end`).
    pub(crate) fn summary(
        &self,
        model: &Model,
        body: &BodyModel,
        y_end: &[f64],
        t_end: f64,
        cg_peak_g: f64,
    ) -> LandingSummary {
        let pose = model.pose(body, y_end);
        let seats: Vec<SeatSummary> = body
            .seats
            .iter()
            .zip(&self.seat_peaks)
            .map(|((name, _), p)| SeatSummary {
                name: name.clone(),
                peak_g: p.best,
                peak_time_s: p.t_best,
            })
            .collect();
        let seat_peak_g = seats
            .iter()
            .map(|s| s.peak_g)
            .reduce(f64::max)
            .unwrap_or(cg_peak_g);
        let e0 = self.initial_energy;
        let final_j = model.body_energy(body, y_end);
        let gas = y_end[model.work_index()];
        let contact = y_end[model.contact_work_index()];
        let friction = y_end[model.friction_work_index()];
        let canopy_work = model.canopy_work(body, y_end);
        LandingSummary {
            max_pitch_deg: self.pitch_peak.best.to_degrees(),
            max_pitch_time_s: self.pitch_peak.t_best,
            max_roll_deg: self.roll_peak.best.to_degrees(),
            max_roll_time_s: self.roll_peak.t_best,
            tipped_over: self.beyond_recovery() || self.last_margin < 0.0,
            tip_margin_m: -self.margin_peak.best,
            strike: self.strike.map(|(k, t)| Strike {
                point: body.points[k].0.clone(),
                time_s: t,
            }),
            slide_m: pose.pos.xy().norm(),
            end_ground_speed_mps: pose.vel.xy().norm(),
            seat_peak_g,
            seats,
            landing_end_time_s: t_end,
            landing_energy: LandingEnergy {
                initial_j: e0,
                final_j,
                gas_work_j: gas,
                contact_work_j: contact,
                friction_j: friction,
                canopy_work_j: canopy_work,
                residual: (e0 + canopy_work - (final_j + gas + contact + friction))
                    / e0.abs().max(1e-300),
            },
            canopy: self.canopy_peak.as_ref().map(|p| CanopySummary {
                peak_force_n: p.best,
                peak_force_time_s: p.t_best,
                work_j: canopy_work,
                released_time_s: self.released,
            }),
        }
    }
}

/// The Dynamic Response Index (–) at each seat of a rigid-body run, from its trace's seat
/// accelerations and the spine model of `physics::spine`; empty without a trace.
pub fn seat_dri(trace: &Trace) -> Vec<f64> {
    let spine = SpineModel::default();
    trace.landing.as_ref().map_or_else(Vec::new, |l| {
        l.seat_g
            .iter()
            .map(|s| dri_response(&trace.time_s, &s.values, spine, spine.damped_period_s()).dri)
            .collect()
    })
}

/// Appends the landing's trace columns at state `y`.
pub(crate) fn record(
    model: &Model,
    body: &BodyModel,
    y: &[f64],
    pose: &Pose,
    loads: &Loads,
    tr: &mut LandingTrace,
) {
    if tr.seat_g.is_empty() && tr.pitch_deg.is_empty() {
        let named = |n: &String| NamedSeries {
            name: n.clone(),
            values: Vec::new(),
        };
        tr.seat_g = body.seats.iter().map(|(n, _)| named(n)).collect();
        tr.clearance_m = body.points.iter().map(|(n, _)| named(n)).collect();
        tr.bag_stroke_m = model.bags.iter().map(|b| named(&b.name)).collect();
    }
    let (pitch, roll, yaw) = euler(&pose.r);
    tr.pitch_deg.push(pitch.to_degrees());
    tr.roll_deg.push(roll.to_degrees());
    tr.yaw_deg.push(yaw.to_degrees());
    tr.pitch_rate_dps.push(-pose.w_body.y.to_degrees());
    tr.roll_rate_dps.push(pose.w_body.x.to_degrees());
    tr.x_m.push(pose.pos.x);
    tr.y_m.push(pose.pos.y);
    tr.z_m.push(pose.pos.z);
    tr.ground_speed_mps.push(pose.vel.xy().norm());
    if !body.seats.is_empty() {
        let acc = model.accelerations_of(body, pose, loads);
        for (s, (_, r)) in tr.seat_g.iter_mut().zip(&body.seats) {
            s.values.push(model.point_accel_g_at(pose, acc, r));
        }
    }
    for (s, (_, r)) in tr.clearance_m.iter_mut().zip(&body.points) {
        s.values.push(pose.pos.z + pose.offset(r).z);
    }
    if body.canopy.is_some() {
        // The loads' canopy pull is `Model::canopy_force` at `y`.
        let f = loads.canopy_force;
        tr.canopy_force_n.push(f.norm());
        tr.canopy_force_x_n.push(f.x);
        tr.canopy_force_y_n.push(f.y);
    }
    for (i, s) in tr.bag_stroke_m.iter_mut().enumerate() {
        let b = &model.bags[i];
        // The strips' heights as the loads have them (`Model::strip_line`).
        let (az, uz) = model.strip_line(body, pose, i);
        let h = y[crate::run::model::H];
        let xis = &body.xi[i];
        let mean: f64 = xis
            .iter()
            .map(|&xi| (h + (body.c_ref + (az + xi * uz))).min(b.h0))
            .sum::<f64>()
            / xis.len().max(1) as f64;
        s.values.push(b.h0 - mean);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;
    use crate::physics::rigid_body::attitude;

    /// A watch that skips a pose it has just seen keeps the extremes, tilt and margin a
    /// watch computing every pose afresh keeps, through repeated and changing poses.
    #[test]
    fn a_repeated_pose_is_observed_alike() {
        let d = preset("tl-stream-drift.ron").unwrap().unwrap();
        let m = Model::new(&d);
        let body = m.body.as_ref().unwrap();
        let y0 = m.initial_state();
        let e = m.body_index();
        let mut cached = Watch::new(&m, body, &y0);
        let mut fresh = cached.clone();
        let mut skipped = 0;
        for k in 0..40 {
            let mut y = y0.clone();
            // Each pose twice, then a new one: pitch and roll grow, the CG moves.
            let s = (k / 2) as f64;
            let q = attitude(0.05 * s, -0.03 * s, 0.01 * s);
            y[e + 2..e + 6].copy_from_slice(&[q.w, q.i, q.j, q.k]);
            y[m.position_index()] = 0.1 * s;
            let pose = m.pose(body, &y);
            let before = cached.last_key;
            cached.observe(body, &pose, k as f64);
            skipped += usize::from(before == cached.last_key && before.is_some());
            fresh.last_key = None;
            fresh.observe(body, &pose, k as f64);
            assert_eq!(cached.last_pitch.to_bits(), fresh.last_pitch.to_bits());
            assert_eq!(cached.last_roll.to_bits(), fresh.last_roll.to_bits());
            assert_eq!(cached.last_tilt.to_bits(), fresh.last_tilt.to_bits());
            assert_eq!(cached.last_margin.to_bits(), fresh.last_margin.to_bits());
            // The functions the extremes are refined with give the same numbers.
            assert_eq!(pitch_of(&pose).to_bits(), fresh.last_pitch.to_bits());
            assert_eq!(roll_of(&pose).to_bits(), fresh.last_roll.to_bits());
            let probe = fresh
                .probe
                .borrow_mut()
                .margin(body, &pose, cg_projection(body, &pose));
            assert_eq!(probe.to_bits(), fresh.last_margin.to_bits());
        }
        assert_eq!(skipped, 20, "every second pose repeats the one before");
    }

    /// The least support margin is the dense output's: at most the margin at every point of a
    /// 0.1 ms trace and within 1e-6 m of their least (the margin from the trace's attitude and
    /// position), on the drift and crosswind presets and a slowly rocking two-box body.
    #[test]
    fn the_least_support_margin_is_located_between_steps() {
        use crate::run::simulation::simulate;
        let mut rocking =
            crate::validation::problems::resting_two_box_body(600.0, 1.0, 0.6, 0.3, 670.0, 0.0);
        rocking.solver.max_time_s = 1.5;
        let t = &mut rocking.landing.as_mut().unwrap().touchdown;
        t.pitch_rate_dps = 3.0;
        t.roll_rate_dps = -2.0;
        let presets = ["tl-stream-drift.ron", "tl-stream-crosswind.ron"];
        let designs = presets
            .iter()
            .map(|n| preset(n).unwrap().unwrap())
            .chain([rocking]);
        for mut d in designs {
            let located = simulate(&d).unwrap().summary.landing.unwrap().tip_margin_m;
            d.solver.output_interval_s = Some(1e-4);
            let r = simulate(&d).unwrap();
            let m = Model::new(&d);
            let body = m.body.as_ref().unwrap();
            let tr = r.trace.landing.as_ref().unwrap();
            let mut support = Support::default();
            let least = (0..r.trace.len())
                .map(|k| {
                    let q = attitude(
                        tr.pitch_deg[k].to_radians(),
                        tr.roll_deg[k].to_radians(),
                        tr.yaw_deg[k].to_radians(),
                    );
                    let zero = nalgebra::Vector3::zeros();
                    let pose = Pose {
                        r: q.to_rotation_matrix().into_inner(),
                        pos: nalgebra::Vector3::new(tr.x_m[k], tr.y_m[k], tr.z_m[k]),
                        vel: zero,
                        w_body: zero,
                        w: zero,
                    };
                    support.margin(body, &pose, cg_projection(body, &pose))
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                located <= least + 1e-9 && located >= least - 1e-6,
                "{}: {located} against the trace's {least}",
                d.name
            );
        }
    }
}
