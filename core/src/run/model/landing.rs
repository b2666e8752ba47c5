//! The rigid-body landing model: the vertical model's bags and gas under a body that also
//! drifts, pitches, rolls and yaws (the paper's future work, "the airbag's stability in forward
//! motion caused by wind").
//!
//! **Bags under a tilted body.** Each bag stays one control volume (one pressure, its own
//! vents, the gas and orifice laws of the vertical model). It is cut into `N` strips along its
//! axis; strip `s` at body point `r_s` (on the bag's top line, the attachment) has the local
//! height `h_s = z_cg + (R·r_s)·ẑ` above the ground, measured along the ground's normal, and the
//! volume `V_s = V(h_s)/N` of the shape's law. The bag's volume is `V = Σ V_s`, its pressure
//! `p = K·(m/V)^γ`, and strip `s` pushes the body along the normal with
//! `F_s = (p − p_atm)·V'(h_s)/N` at `r_s`. This is the virtual-work force of the gas
//! (`Q = (p − p_atm)·∂V/∂q` for every coordinate `q` of the body), so the energy balances
//! exactly; at zero tilt every `h_s` is the payload height and the model is the vertical one.
//! Exact for shapes that are extrusions along their axis (box, horizontal cylinder,
//! semicylinder); for vertical cylinders, pillows and tables the law is shared out along the
//! axis as if it were one. Tilt across a bag's axis does not change its volume (the
//! bag's own roll stiffness is left out; the roll stiffness of bags side by side is in).
//! The strip sums are taken in closed form where that is exact to rounding: a level bag's
//! (`Model::level_bag_loads`), and a tilted bag's with a polynomial volume law over its runs
//! of flat, shaped and full strips ([`Model::strip_runs`], `Model::tilted_bag_loads`).
//!
//! **Ground.** A strip touching the ground carries regularised Coulomb friction
//! ([`crate::physics::rigid_body::friction`]) at the ground point below it, against the
//! slip of the body point there; a strip pressed below the ground (a flattened bag) and an
//! airframe point below the ground bear as Hunt–Crossley contacts with friction.
//!
//! **Body.** Newton for the CG in the ground frame, Euler's equations in the body frame,
//! attitude as a quaternion ([`crate::physics::rigid_body`]).
//!
//! State vector of a rigid-body design (after the vertical model's `h`, `v`, gas masses): the
//! horizontal velocity `v_x, v_y` (m/s), attitude quaternion `(w, i, j, k)`, body rates `ω`
//! (rad/s); the quadratures are the vertical ones followed by the horizontal position `x, y`
//! (m), the contact work and the friction dissipation (J). `h` is the CG height less a constant, equal to the
//! bags' top height in a level landing.

use crate::document::design::Design;
use crate::document::landing_section::{Landing, bag_length, bag_width};
use crate::physics::parachute::canopy_pull;
use crate::physics::rigid_body::{
    NOISE_SPEED, angular_acceleration, attitude, contact, friction, quaternion_rate, rotation,
};
use crate::run::model::body::{BodyModel, CanopyModel, Loads, Pose, Strip, with_bag_states};
use crate::run::model::{BOTTOM_MARGIN, H, Model, V, VentModel};
use nalgebra::{Matrix3, Vector2, Vector3};

pub mod jacobian;

/// Number of rigid-body states after the vertical model's core: `v_x, v_y`, the quaternion
/// and the body rates (a design with a canopy pull adds its drag-area share `φ`, see
/// [`BodyModel::extra`]). The position `x, y` is a quadrature (nothing depends on it on a
/// plane) and sits with the others at the end, out of the stiff solver's Jacobian.
pub const EXTRA: usize = 9;

/// Height spread of a bag's strips (relative to its height) below which the bag counts as
/// level and its strips collapse into one (`Model::level_bag_loads`): rounding level.
pub const LEVEL_SPREAD: f64 = 1e-13;

/// Spread of the slip along a bag, relative to the friction law's `σ = √(|s|² + v_ε²)`, below
/// which `Model::tilted_bag_loads` takes one slip under every strip: the friction of each
/// strip then moves by at most this fraction of `μ·N` (rounding level; a yaw rate of
/// rounding noise gives such spreads).
pub const ONE_SLIP: f64 = 1e-13;

impl BodyModel {
    /// Compiles the landing section `l` of the (validated) design `d`; `h0` is the design's
    /// initial height.
    pub fn new(d: &Design, l: &Landing, h0: f64) -> Self {
        let b = &l.body;
        let inertia = Matrix3::new(
            b.ixx_kg_m2,
            0.0,
            -b.ixz_kg_m2,
            0.0,
            b.iyy_kg_m2,
            0.0,
            -b.ixz_kg_m2,
            0.0,
            b.izz_kg_m2,
        );
        let inverse = inertia.try_inverse().unwrap_or_else(Matrix3::identity);
        let n = l.strips.max(1);
        let t = &l.touchdown;
        let q = attitude(t.pitch_deg.to_radians(), t.roll_deg.to_radians(), 0.0);
        let rot = q.to_rotation_matrix().into_inner();
        let mut strips = Vec::with_capacity(d.bags.len());
        let mut edges = Vec::with_capacity(d.bags.len());
        let mut mounts = Vec::with_capacity(d.bags.len());
        let mut axes = Vec::with_capacity(d.bags.len());
        let mut xis = Vec::with_capacity(d.bags.len());
        let mut steps = Vec::with_capacity(d.bags.len());
        let mut c_ref = f64::NEG_INFINITY;
        for bag in &d.bags {
            let m = l.mount(&bag.name).cloned().unwrap_or_default();
            let a = m.axis_deg.to_radians();
            let u = Vector3::new(a.cos(), a.sin(), 0.0);
            edges.push(Vector3::new(-a.sin(), a.cos(), 0.0) * (0.5 * bag_width(&bag.shape)));
            let len = bag_length(&bag.shape);
            let step = len / (2 * n) as f64;
            let h0_i = bag.shape.initial_height();
            // Symmetric about the mount to the last bit: (2k + 1 − N) is an integer.
            let xi: Vec<f64> = (0..n)
                .map(|k| ((2 * k + 1) as f64 - n as f64) * step)
                .collect();
            let mount = Vector3::new(m.x_m, m.y_m, m.z_m);
            let list: Vec<Strip> = xi.iter().map(|&x| Strip { r: mount + u * x }).collect();
            mounts.push(mount);
            axes.push(u);
            xis.push(xi);
            steps.push(step);
            for s in &list {
                c_ref = c_ref.max(h0_i - h0 - (rot * s.r).z);
            }
            strips.push(list);
        }
        let mass = d.payload.mass_kg;
        let g = d.environment.gravity_mps2;
        let gr = &l.ground;
        let (sl, dd) = (gr.slope_deg.to_radians(), gr.downhill_deg.to_radians());
        let gravity = Vector3::new(
            g * sl.sin() * dd.cos(),
            g * sl.sin() * dd.sin(),
            -g * sl.cos(),
        );
        let k = gr.contact_stiffness_n_per_m;
        let delta_s = mass * g / k;
        let lambda = 2.0 * gr.contact_damping_ratio * (k * mass).sqrt() / delta_s;
        let dir = t.drift_direction_deg.to_radians();
        let v1 = d.impact_speed();
        let point = |p: &crate::document::landing_section::BodyPoint| {
            (p.name.clone(), Vector3::new(p.x_m, p.y_m, p.z_m))
        };
        Self {
            inertia,
            inverse,
            strips,
            inv_n: vec![1.0 / n as f64; d.bags.len()],
            edges,
            mounts,
            axes,
            collapse_level: true,
            strip_step: steps,
            strip_moments: strip_moments(n),
            closed_form: true,
            copies: copies(d),
            share_copies: true,
            xi_sq_mean: xis
                .iter()
                .map(|x| x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64)
                .collect(),
            half_span: xis
                .iter()
                .map(|x| x.iter().fold(0.0f64, |m, v| m.max(v.abs())))
                .collect(),
            xi: xis,
            seats: l.seats.iter().map(point).collect(),
            points: l.points.iter().map(point).collect(),
            mu: gr.friction,
            v_eps: gr.friction_speed_mps,
            k,
            lambda,
            gravity,
            c_ref,
            q0: [q.w, q.i, q.j, q.k],
            v0: Vector3::new(
                t.drift_speed_mps * dir.cos(),
                t.drift_speed_mps * dir.sin(),
                t.vertical_speed_mps.unwrap_or(-v1),
            ),
            h_init: t.cg_height_m.map_or(h0, |z| z - c_ref),
            w0: Vector3::new(
                t.roll_rate_dps.to_radians(),
                -t.pitch_rate_dps.to_radians(),
                t.yaw_rate_dps.to_radians(),
            ),
            settle_time: l.settle_time_s,
            h_flat: BOTTOM_MARGIN * h0,
            canopy: l.canopy.as_ref().map(|c| {
                let (speed, dir) = c.wind(t);
                let dir = dir.to_radians();
                CanopyModel {
                    k: c.drag_constant(d.environment.ambient.density_kg_m3()),
                    wind: Vector2::new(speed * dir.cos(), speed * dir.sin()),
                    riser: Vector3::new(c.riser_x_m, c.riser_y_m, c.riser_z_m),
                    inv_tau: 1.0 / c.collapse_time_s,
                    release: c.release_time_s,
                }
            }),
        }
    }

    /// The moments `(n, Σ ξ, Σ ξ², Σ ξ³)` of bag `i`'s strips in the run `r` (–, m, m², m³).
    #[inline]
    pub fn moments(&self, i: usize, r: &std::ops::Range<usize>) -> [f64; 4] {
        if r.is_empty() {
            return [0.0; 4];
        }
        let (p, q) = (&self.strip_moments[r.start], &self.strip_moments[r.end]);
        let d = self.strip_step[i];
        [
            q[0] - p[0],
            (q[1] - p[1]) * d,
            (q[2] - p[2]) * (d * d),
            (q[3] - p[3]) * (d * d * d),
        ]
    }

    /// Rigid-body states after the vertical model's core: [`EXTRA`], plus the canopy's
    /// drag-area share `φ` when the design has a canopy pull.
    pub fn extra(&self) -> usize {
        EXTRA + usize::from(self.canopy.is_some())
    }
}

/// Per bag, the first earlier bag that is a copy of it: the same shape, gas, fabric and vents
/// (every number but the names), and no hinged lid. A copy's gas state is the same function
/// of its volume and gas mass, and its vent flows the same function of its pressure,
/// density and burst vents, so where those numbers are equal to the bit the results are
/// too, and the right-hand side takes them from the copy instead of computing them again.
/// The TL Stream's wing bags are copies: in a level landing, or one drifting along the
/// fuselage, they hold the same gas at every instant, and a third of the gas and vent work
/// is saved.
pub fn copies(d: &Design) -> Vec<Option<usize>> {
    let same = |a: &crate::physics::bag::Bag, b: &crate::physics::bag::Bag| {
        a.shape == b.shape
            && a.gas == b.gas
            && a.fabric == b.fabric
            && a.vents.len() == b.vents.len()
            && a.vents.iter().zip(&b.vents).all(|(x, y)| {
                let (x, y) = (VentModel::of(x), VentModel::of(y));
                x.flap.is_none() && x == y
            })
    };
    (0..d.bags.len())
        .map(|i| (0..i).find(|&j| same(&d.bags[i], &d.bags[j])))
        .collect()
}

/// A bag's line on the ground: the ground point under its mount `g₀ = (a_x, a_y, −z_cg)` and
/// its axis's ground projection `g₁ = (u_x, u_y, 0)` (ground frame, from the CG, m and –), so
/// that the ground point under the strip at `ξ` is `g₀ + ξ·g₁`, and the slip of the body
/// point there, `s₀ + ξ·s₁` with `s₀ = v + ω × g₀`, `s₁ = ω × g₁` (m/s, 1/s).
struct GroundLine {
    g0: Vector3<f64>,
    g1: Vector3<f64>,
    s0: Vector3<f64>,
    s1: Vector3<f64>,
}

impl GroundLine {
    /// The line of the bag with rotated mount `a` and axis `u` under the body at `pose`.
    #[inline(always)]
    fn of(pose: &Pose, a: &Vector3<f64>, u: &Vector3<f64>) -> Self {
        let (v, w) = (pose.vel, pose.w);
        let g0 = Vector3::new(a.x, a.y, -pose.pos.z);
        let g1 = Vector3::new(u.x, u.y, 0.0);
        Self {
            s0: v + w.cross(&g0),
            s1: w.cross(&g1),
            g0,
            g1,
        }
    }

    /// The slip at the ground point below the strip at `ξ`: `s₀ + ξ·s₁` (m/s), horizontal.
    #[inline(always)]
    fn slip_at(&self, xi: f64) -> Vector2<f64> {
        Vector2::new(self.s0.x + xi * self.s1.x, self.s0.y + xi * self.s1.y)
    }

    /// Adds the bag's friction `fr` to `l`: the force `Σ f`, and the torque
    /// `g₀ × Σ f + g₁ × Σ ξ·f` about the CG.
    #[inline(always)]
    fn add(&self, fr: &LineFriction, l: &mut Loads) {
        let (f0, f1) = (fr.sum, fr.moment);
        let (f0, f1) = (Vector3::new(f0.x, f0.y, 0.0), Vector3::new(f1.x, f1.y, 0.0));
        l.force += f0;
        l.torque += self.g0.cross(&f0) + self.g1.cross(&f1);
    }
}

/// A bag's friction on the ground ([`crate::physics::rigid_body::friction`]), summed along its
/// ground line: the force `Σ f` (N) and its moment along the line `Σ ξ·f` (N·m), both
/// horizontal. Its power `Σ f·s` (W) goes to the loads as each part is added.
struct LineFriction {
    /// `Σ f` (N).
    sum: Vector2<f64>,
    /// `Σ ξ·f` (N·m).
    moment: Vector2<f64>,
}

impl LineFriction {
    /// No friction yet.
    #[inline(always)]
    fn none() -> Self {
        Self {
            sum: Vector2::zeros(),
            moment: Vector2::zeros(),
        }
    }

    /// One slip `slip` (m/s) under every strip, with the strips' normal forces summing to
    /// `n0` (N) and their moments along the line to `n1` (N·m): friction is linear in the
    /// normal force, so `Σ f(N_s) = f(Σ N_s)` and `Σ ξ·f = f(Σ ξ·N_s)`. Adds its power to `l`.
    #[inline(always)]
    fn one_slip(body: &BodyModel, n0: f64, n1: f64, slip: Vector2<f64>, l: &mut Loads) -> Self {
        let sum = friction(body.mu, n0, slip, body.v_eps);
        let moment = friction(body.mu, n1, slip, body.v_eps);
        l.friction_power += sum.dot(&slip);
        Self { sum, moment }
    }

    /// Adds the friction of the strip at `ξ` (m) on `line` with normal force `normal` (N), and
    /// its power to `l`.
    #[inline(always)]
    fn add_strip(
        &mut self,
        body: &BodyModel,
        line: &GroundLine,
        xi: f64,
        normal: f64,
        l: &mut Loads,
    ) {
        let slip = line.slip_at(xi);
        let f = friction(body.mu, normal, slip, body.v_eps);
        self.sum += f;
        self.moment += f * xi;
        l.friction_power += f.dot(&slip);
    }
}

/// A tilted bag's strips in three runs of consecutive strips and its volume sums over them
/// ([`Model::strip_runs`]).
#[derive(Clone, Debug, PartialEq)]
pub struct StripRuns {
    /// The bag's volume `Σ V_s/N` (m³).
    pub volume: f64,
    /// `Σ V'_s` over the shaped run (m², not divided by `N`).
    pub sum_dv: f64,
    /// `Σ ξ_s·V'_s` over the shaped run (m³, not divided by `N`).
    pub sum_xi_dv: f64,
    /// The volume law's `(c₁, c₂)` (m², m).
    pub poly: (f64, f64),
    /// Height of the mount above the ground, `c = h + c_ref + a_z` (m).
    pub centre: f64,
    /// The strips below the flat height.
    pub flat: std::ops::Range<usize>,
    /// The strips between the flat and the inflated height.
    pub shaped: std::ops::Range<usize>,
}

/// Prefix sums `(s, Σ j, Σ j², Σ j³)` of the strips' odd integers `j = 2s + 1 − n` over the
/// first `s` strips, `s = 0..=n` ([`BodyModel::strip_moments`]). Exact: every partial sum is an
/// integer far below 2⁵³.
fn strip_moments(n: usize) -> Vec<[f64; 4]> {
    let mut rows = Vec::with_capacity(n + 1);
    let mut acc = [0.0f64; 4];
    rows.push(acc);
    for s in 0..n {
        let j = (2 * s + 1) as f64 - n as f64;
        acc[0] += 1.0;
        acc[1] += j;
        acc[2] += j * j;
        acc[3] += j * j * j;
        rows.push(acc);
    }
    rows
}

/// Number of bags whose gas-state inputs a right-hand side remembers for their copies.
const MEMO: usize = 16;

impl Model {
    /// Index of the first rigid-body state (`v_x`).
    #[inline]
    pub fn body_index(&self) -> usize {
        2 + self.bags.len()
    }

    /// Index of the horizontal position `x` (then `y`), the first of the rigid body's
    /// quadratures (rigid-body designs).
    pub fn position_index(&self) -> usize {
        3 + 2 * self.bags.len() + self.open.len() + self.extra()
    }

    /// Index of the contact-work quadrature (rigid-body designs).
    pub fn contact_work_index(&self) -> usize {
        self.position_index() + 2
    }

    /// Index of the friction-dissipation quadrature (rigid-body designs).
    pub fn friction_work_index(&self) -> usize {
        self.position_index() + 3
    }

    /// Index of the canopy's drag-area share `φ` (rigid-body designs with a canopy pull).
    pub fn canopy_index(&self) -> usize {
        self.body_index() + EXTRA
    }

    /// Index of the canopy-work quadrature (rigid-body designs with a canopy pull).
    pub fn canopy_work_index(&self) -> usize {
        self.position_index() + 4
    }

    /// Whether bags `i` and `j`, copies ([`copies`]), have the same vents burst open.
    #[inline(always)]
    pub(crate) fn same_vents_open(&self, i: usize, j: usize) -> bool {
        let (a, b) = (self.bags[i].first_vent, self.bags[j].first_vent);
        (0..self.bags[i].vents.len()).all(|k| self.open[a + k] == self.open[b + k])
    }

    /// Whether bags `i` and `j`, copies ([`copies`]), hold the same gas mass at state `y` with
    /// the same vents burst open.
    #[inline]
    pub(crate) fn same_gas(&self, y: &[f64], i: usize, j: usize) -> bool {
        y[self.mass_index(i)] == y[self.mass_index(j)] && self.same_vents_open(i, j)
    }

    /// The body's pose at state `y` (rigid-body designs).
    #[inline]
    pub fn pose(&self, body: &BodyModel, y: &[f64]) -> Pose {
        let e = self.body_index();
        let r = rotation(y[e + 2], y[e + 3], y[e + 4], y[e + 5]);
        let w_body = Vector3::new(y[e + 6], y[e + 7], y[e + 8]);
        let x = self.position_index();
        Pose {
            r,
            pos: Vector3::new(y[x], y[x + 1], y[H] + body.c_ref),
            vel: Vector3::new(y[e], y[e + 1], y[V]),
            w_body,
            w: r * w_body,
        }
    }

    /// Height above the ground of the body point `r_body` (m).
    pub fn point_height(&self, body: &BodyModel, y: &[f64], r_body: &Vector3<f64>) -> f64 {
        Self::point_height_in(&self.pose(body, y), r_body)
    }

    /// [`Self::point_height`] with the body's pose at hand.
    #[inline]
    pub fn point_height_in(pose: &Pose, r_body: &Vector3<f64>) -> f64 {
        pose.pos.z + pose.offset(r_body).z
    }

    /// The heights of bag `i`'s mount and axis above the CG at `pose`, `(a_z, u_z)` (m, –):
    /// strip `k`'s local height is `h + (c_ref + (a_z + ξ_k·u_z))`.
    #[inline]
    pub fn strip_line(&self, body: &BodyModel, pose: &Pose, i: usize) -> (f64, f64) {
        ((pose.r * body.mounts[i]).z, (pose.r * body.axes[i]).z)
    }

    /// A strip's volume law at local height `hs` (m): `(V, dV/dh)` of bag `i`'s shape, held
    /// at `h_flat` below it (the module docs).
    #[inline(always)]
    fn strip_volume(&self, body: &BodyModel, i: usize, hs: f64) -> (f64, f64) {
        let (v, d) = self.bags[i].volume(hs.max(body.h_flat));
        (v, if hs < body.h_flat { 0.0 } else { d })
    }

    /// Whether bag `i`, whose axis rises `u_z` (–) over the ground, lies level: its strips'
    /// heights differ by at most [`LEVEL_SPREAD`] of its height.
    #[inline(always)]
    pub(crate) fn bag_is_level(&self, body: &BodyModel, i: usize, uz: f64) -> bool {
        (uz * body.half_span[i]).abs() <= LEVEL_SPREAD * self.bags[i].h0
    }

    /// Bag `i`'s volume (m³) and summed `dV/dh` (m²) under the body at state `y`: in closed
    /// form for a tilted bag with a polynomial law ([`Self::strip_runs`]), strip by strip
    /// otherwise.
    #[inline]
    pub fn body_bag_volume(&self, body: &BodyModel, pose: &Pose, i: usize, h: f64) -> (f64, f64) {
        let (az, uz) = ((pose.r * body.mounts[i]).z, (pose.r * body.axes[i]).z);
        // A tilted bag as its loads have it ([`Self::tilted_bag_loads`]).
        if body.closed_form
            && !self.bag_is_level(body, i, uz)
            && let Some(r) = self.strip_runs(body, i, h, (az, uz))
        {
            return (r.volume, r.sum_dv * body.inv_n[i]);
        }
        let (mut vol, mut dv) = (0.0, 0.0);
        for &xi in &body.xi[i] {
            // h + (c_ref + d.z), d.z = a.z + ξ·u.z: exactly h at zero tilt.
            let hs = h + (body.c_ref + (az + xi * uz));
            let (v, d) = self.strip_volume(body, i, hs);
            vol += v;
            dv += d;
        }
        (vol * body.inv_n[i], dv * body.inv_n[i])
    }

    /// Local height of strip `k` of bag `i` at state `y` (m).
    pub fn strip_height_at(&self, body: &BodyModel, y: &[f64], i: usize, k: usize) -> f64 {
        let (az, uz) = self.strip_line(body, &self.pose(body, y), i);
        y[H] + (body.c_ref + (az + body.xi[i][k] * uz))
    }

    /// Local heights of bag `i`'s strips at state `y` into `out` (m).
    pub fn strip_heights(&self, body: &BodyModel, y: &[f64], i: usize, out: &mut Vec<f64>) {
        let (az, uz) = self.strip_line(body, &self.pose(body, y), i);
        out.clear();
        out.extend(
            body.xi[i]
                .iter()
                .map(|&xi| y[H] + (body.c_ref + (az + xi * uz))),
        );
    }

    /// Friction and normal contact at a ground point below the body-frame offset `d`, with
    /// normal force `n` (N), added to `loads`.
    #[inline]
    fn add_friction(&self, body: &BodyModel, pose: &Pose, d: &Vector3<f64>, n: f64, l: &mut Loads) {
        if body.mu <= 0.0 || n <= 0.0 {
            return;
        }
        let g = Vector3::new(d.x, d.y, -pose.pos.z);
        let v = pose.velocity_at(&g);
        let f2 = friction(body.mu, n, Vector2::new(v.x, v.y), body.v_eps);
        let f = Vector3::new(f2.x, f2.y, 0.0);
        l.force += f;
        l.torque += g.cross(&f);
        l.friction_power += f2.x * v.x + f2.y * v.y;
    }

    /// A point contact at body offset `d` whose bottom is `depth` (m) below the ground, with
    /// stiffness scale `scale` (1 for an airframe point, `1/N` for a strip), added to `loads`.
    #[inline]
    fn add_contact(
        &self,
        body: &BodyModel,
        pose: &Pose,
        d: &Vector3<f64>,
        depth: f64,
        scale: f64,
        l: &mut Loads,
    ) {
        if depth <= 0.0 {
            return;
        }
        let vz = pose.velocity_at(d).z;
        let n = scale * contact(body.k, body.lambda, depth, -vz);
        if n <= 0.0 {
            return;
        }
        let f = Vector3::new(0.0, 0.0, n);
        l.force += f;
        l.torque += d.cross(&f);
        l.contact_power += n * vz;
        self.add_friction(body, pose, d, n, l);
    }

    /// Every force on the body at state `y` except gravity, with each bag's gauge pressure
    /// (Pa) and gas density (kg/m³) into `bags`.
    ///
    /// Strip `s` of a bag sits at `d = a + ξ_s·u` from the CG (`a` the mount, `u` the axis,
    /// both rotated into the ground frame), so forces that are the same along the bag (the
    /// gas's, a flat bag's contact) reduce to the sums `Σ F_s` and `Σ ξ_s·F_s`: the torque is
    /// `a × Σ F + u × Σ ξ·F`, the power linear in them too. Only friction, whose direction
    /// follows each strip's slip, is summed strip by strip.
    pub fn body_loads(&self, body: &BodyModel, y: &[f64], bags: &mut [(f64, f64)]) -> Loads {
        self.body_loads_at(body, &self.pose(body, y), y, bags)
    }

    /// [`Self::body_loads_only`] with the body's `pose` at `y` already at hand.
    pub fn body_loads_at_pose(&self, body: &BodyModel, pose: &Pose, y: &[f64]) -> Loads {
        with_bag_states(self.bags.len(), |st| self.body_loads_at(body, pose, y, st))
    }

    /// [`Self::body_loads`] with the body's `pose` at `y` already at hand.
    #[inline]
    fn body_loads_at(
        &self,
        body: &BodyModel,
        pose: &Pose,
        y: &[f64],
        bags: &mut [(f64, f64)],
    ) -> Loads {
        let h = y[H];
        let (v, w) = (pose.vel, pose.w);
        let mut l = Loads::default();
        let friction_on = body.mu > 0.0;
        // Each bag's gas-state inputs `(V, m)`, for its copies ([`copies`]).
        let mut memo = [(f64::NAN, f64::NAN); MEMO];
        for (i, b) in self.bags.iter().enumerate() {
            let a = pose.r * body.mounts[i];
            let u = pose.r * body.axes[i];
            if body.collapse_level
                && self.level_bag_loads(body, pose, y, i, &a, &u, &mut memo, bags, &mut l)
            {
                continue;
            }
            if body.closed_form
                && self.tilted_bag_loads(body, pose, y, i, &a, &u, &mut memo, bags, &mut l)
            {
                continue;
            }
            // First pass: each strip's height and volume law (kept for the second when the
            // bag has at most CACHE strips), the bag's volume and so its pressure.
            const CACHE: usize = 64;
            let xis = &body.xi[i];
            let cached = xis.len() <= CACHE;
            let mut hs_buf = [0.0f64; CACHE];
            let mut dv_buf = [0.0f64; CACHE];
            let mut vol = 0.0;
            for (k, &xi) in xis.iter().enumerate() {
                let hs = h + (body.c_ref + (a.z + xi * u.z));
                let (vs, dv) = self.strip_volume(body, i, hs);
                vol += vs;
                if cached {
                    hs_buf[k] = hs;
                    dv_buf[k] = dv;
                }
            }
            let inv_n = body.inv_n[i];
            let input = (vol * inv_n, y[self.mass_index(i)]);
            let (gauge, _) = self.bag_gas(body, i, input, &mut memo, bags);
            // Vertical velocity of the strip at ξ: va + ξ·vu.
            let va = v.z + w.cross(&a).z;
            let vu = w.cross(&u).z;
            // Slip at the ground point below the strip at ξ: s0 + ξ·s1.
            let line = GroundLine::of(pose, &a, &u);
            let (mut sf, mut sfx, mut sn, mut snx) = (0.0, 0.0, 0.0, 0.0);
            let mut fr = LineFriction::none();
            for (k, &xi) in xis.iter().enumerate() {
                let (hs, dv) = if cached {
                    (hs_buf[k], dv_buf[k])
                } else {
                    let hs = h + (body.c_ref + (a.z + xi * u.z));
                    (hs, self.strip_volume(body, i, hs).1)
                };
                let fz = gauge * dv * inv_n;
                let mut normal = 0.0;
                if fz != 0.0 {
                    sf += fz;
                    sfx += fz * xi;
                    if hs < b.h0 {
                        normal = fz;
                    }
                }
                if hs < body.h_flat {
                    let vz = va + xi * vu;
                    let n = inv_n * contact(body.k, body.lambda, body.h_flat - hs, -vz);
                    if n > 0.0 {
                        sn += n;
                        snx += n * xi;
                        l.contact_power += n * vz;
                        normal += n;
                    }
                }
                if friction_on && normal > 0.0 {
                    fr.add_strip(body, &line, xi, normal, &mut l);
                }
            }
            let (fz, fzx) = (sf + sn, sfx + snx);
            l.force.z += fz;
            l.torque +=
                a.cross(&Vector3::new(0.0, 0.0, fz)) + u.cross(&Vector3::new(0.0, 0.0, fzx));
            l.gas_power += sf * va + sfx * vu;
            if friction_on {
                line.add(&fr, &mut l);
            }
        }
        for (_, r) in &body.points {
            let d = pose.offset(r);
            let z = pose.pos.z + d.z;
            self.add_contact(body, pose, &d, -z, 1.0, &mut l);
        }
        if let Some((d, vp, f2)) = self.canopy_load(body, pose, y) {
            let f = Vector3::new(f2.x, f2.y, 0.0);
            l.force += f;
            l.torque += d.cross(&f);
            l.canopy_power += f2.dot(&vp);
            l.canopy_force = f2;
        }
        l
    }

    /// Bag `i`'s gauge pressure (Pa) and gas density (kg/m³) at the gas-state inputs `(V, m)`
    /// (m³, kg): its copy's, already in `bags`, when the copy's inputs in `memo` are the
    /// same to the bit ([`copies`]); [`crate::run::model::BagModel::gas_state`] otherwise.
    /// Recorded as bag `i`'s in `bags` and its inputs in `memo`, for its own copies. (A path
    /// that then declines the bag leaves them to the strip sums, which record theirs.)
    #[inline(always)]
    fn bag_gas(
        &self,
        body: &BodyModel,
        i: usize,
        input: (f64, f64),
        memo: &mut [(f64, f64); MEMO],
        bags: &mut [(f64, f64)],
    ) -> (f64, f64) {
        let state = match body.copies[i] {
            Some(j) if body.share_copies && memo.get(j) == Some(&input) => bags[j],
            _ => {
                let (p, _, rho) = self.bags[i].gas_state(input.0, input.1, self.p_atm);
                (p - self.p_atm, rho)
            }
        };
        bags[i] = state;
        if let Some(m) = memo.get_mut(i) {
            *m = input;
        }
        state
    }

    /// The canopy's pull at state `y` with the body at `pose`: the riser attachment's offset
    /// from the CG (ground frame, m), its horizontal velocity (m/s) and the pull (N); `None`
    /// without a canopy or once it has collapsed or been released.
    #[inline]
    fn canopy_load(
        &self,
        body: &BodyModel,
        pose: &Pose,
        y: &[f64],
    ) -> Option<(Vector3<f64>, Vector2<f64>, Vector2<f64>)> {
        let c = body.canopy.as_ref()?;
        let phi = y[self.canopy_index()];
        if phi <= 0.0 {
            return None;
        }
        let d = pose.offset(&c.riser);
        let vp = pose.velocity_at(&d).xy();
        Some((d, vp, canopy_pull(c.k, phi, c.wind - vp)))
    }

    /// The work the canopy's pull has done on the body by state `y` (J); zero without one.
    pub fn canopy_work(&self, body: &BodyModel, y: &[f64]) -> f64 {
        if body.canopy.is_some() {
            y[self.canopy_work_index()]
        } else {
            0.0
        }
    }

    /// The canopy's horizontal pull at state `y` (N, ground frame); zero without one.
    pub fn canopy_force(&self, body: &BodyModel, y: &[f64]) -> Vector2<f64> {
        let pose = self.pose(body, y);
        self.canopy_load(body, &pose, y)
            .map_or(Vector2::zeros(), |(_, _, f)| f)
    }

    /// [`Self::body_loads`] for bag `i` when it lies level: its strips' heights differ by
    /// less than [`LEVEL_SPREAD`] of its height, so every strip has the centre's volume law
    /// and depth. The strips are symmetric about the mount (`Σ ξ = 0`), so the gas force sums
    /// to `N` times the centre strip's with no moment along the bag, and a flat bag's contact,
    /// linear in each strip's rate `va + ξ·vu` while no strip's damper would pull, sums in
    /// closed form with `Σ ξ² /N`. Friction, linear in the normal force, collapses too when the
    /// slip varies along the bag by less than `NOISE_SPEED`; otherwise it is summed strip by
    /// strip. The difference from the strip-by-strip sums is rounding plus terms of the order
    /// of the spread squared (1e-26 relative). Returns false (nothing added) when the bag is
    /// not level or a strip's contact is clamped.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn level_bag_loads(
        &self,
        body: &BodyModel,
        pose: &Pose,
        y: &[f64],
        i: usize,
        a: &Vector3<f64>,
        u: &Vector3<f64>,
        memo: &mut [(f64, f64); MEMO],
        bags: &mut [(f64, f64)],
        l: &mut Loads,
    ) -> bool {
        let b = &self.bags[i];
        let half = body.half_span[i];
        if !self.bag_is_level(body, i, u.z) {
            return false;
        }
        let (v, w) = (pose.vel, pose.w);
        let va = v.z + w.cross(a).z;
        let vu = w.cross(u).z;
        let hs = y[H] + (body.c_ref + a.z);
        let depth = body.h_flat - hs;
        let m2 = body.xi_sq_mean[i];
        // A flat bag's contact: per strip inv_n·depth·(k − λ·(va + ξ·vu)), if positive for all.
        let (mut sn, mut snx, mut power) = (0.0, 0.0, 0.0);
        if depth > 0.0 {
            let least = body.k - body.lambda * (va + half * vu.abs());
            if least <= 0.0 {
                return false;
            }
            let k_eff = body.k - body.lambda * va;
            sn = depth * k_eff;
            snx = -depth * body.lambda * vu * m2;
            power = depth * (k_eff * va - body.lambda * vu * vu * m2);
        }
        let (vs, dv) = self.strip_volume(body, i, hs);
        let input = (vs, y[self.mass_index(i)]);
        let (gauge, _) = self.bag_gas(body, i, input, memo, bags);
        // The gas's normal share under the strips (only while the bag is below its height).
        let fz = gauge * dv;
        let normal_gas = if fz != 0.0 && hs < b.h0 { fz } else { 0.0 };
        let friction_on = body.mu > 0.0;
        // Each strip's normal force is inv_n·(normal_gas + sn) + ξ·(per-ξ part of the contact):
        // its extremes are at ξ = ±half.
        let spread_n = if depth > 0.0 {
            depth * body.lambda * vu.abs() * half
        } else {
            0.0
        };
        let (n_lo, n_hi) = (
            (normal_gas + sn) * body.inv_n[i] - spread_n * body.inv_n[i],
            (normal_gas + sn) * body.inv_n[i] + spread_n * body.inv_n[i],
        );
        if friction_on && n_lo <= 0.0 && n_hi > 0.0 {
            // Some strips slip under load, some not: strip by strip.
            return false;
        }
        let f_z = fz + sn;
        l.force.z += f_z;
        l.torque += a.cross(&Vector3::new(0.0, 0.0, f_z)) + u.cross(&Vector3::new(0.0, 0.0, snx));
        l.gas_power += fz * va;
        l.contact_power += power;
        if friction_on && n_lo > 0.0 {
            let line = GroundLine::of(pose, a, u);
            let (s0, s1) = (line.s0, line.s1);
            let fr = if s1.x.hypot(s1.y) * half <= NOISE_SPEED {
                let slip = Vector2::new(s0.x, s0.y);
                LineFriction::one_slip(body, normal_gas + sn, snx, slip, l)
            } else {
                let inv_n = body.inv_n[i];
                let n0 = (normal_gas + sn) * inv_n;
                let n1 = -depth.max(0.0) * body.lambda * vu * inv_n;
                let mut fr = LineFriction::none();
                for &xi in &body.xi[i] {
                    fr.add_strip(body, &line, xi, n0 + xi * n1, l);
                }
                fr
            };
            line.add(&fr, l);
        }
        true
    }

    /// The runs of bag `i`'s strips and their sums in closed form, with the state's `h` and
    /// the heights `(a_z, u_z)` of the bag's mount and axis above the CG
    /// ([`Self::strip_line`]); `None` for a bag whose volume law is not a polynomial
    /// ([`crate::run::model::BagModel::volume_poly`]).
    ///
    /// Strip `s` stands at `h_s = c + ξ_s·u_z`, `c = h + c_ref + a_z`: affine in `ξ`, and so
    /// is its rounding monotone. The strips below the flat height, those between it and the
    /// inflated height and those above are therefore three runs of consecutive strips, found by
    /// bisection on the heights as the strip-by-strip sums compute them, so that every strip
    /// is in the same regime in both. Over the shaped run `V = c₁·h + c₂·h²` sums exactly with
    /// the run's moments `Σ ξᵐ` ([`BodyModel::strip_moments`]):
    /// `Σ V_s = c₁·H₁ + c₂·H₂`, `Σ V'_s = c₁·n + 2·c₂·H₁`,
    /// `Σ ξ_s·V'_s = c₁·Σξ + 2·c₂·(c·Σξ + u_z·Σξ²)`, with `H₁ = Σ h_s = n·c + u_z·Σξ` and
    /// `H₂ = Σ h_s² = n·c² + 2·c·u_z·Σξ + u_z²·Σξ²`. A flat strip holds `V(h_flat)`, a full
    /// one `V₀`. The difference from the strip-by-strip sums is rounding.
    #[inline]
    pub fn strip_runs(
        &self,
        body: &BodyModel,
        i: usize,
        h: f64,
        (az, uz): (f64, f64),
    ) -> Option<StripRuns> {
        let b = &self.bags[i];
        let (c1, c2) = b.volume_poly()?;
        if b.h0 <= body.h_flat {
            return None;
        }
        let xis = &body.xi[i];
        let n = xis.len();
        // h + (c_ref + (a_z + ξ·u_z)), as the strip-by-strip sums have it.
        let hs = |xi: f64| h + (body.c_ref + (az + xi * uz));
        // The strips below `th`: a prefix where the heights rise along the axis, a suffix
        // where they fall.
        let below = |th: f64| {
            if uz >= 0.0 {
                0..xis.partition_point(|&x| hs(x) < th)
            } else {
                xis.partition_point(|&x| hs(x) >= th)..n
            }
        };
        let flat = below(body.h_flat);
        let under = below(b.h0);
        let shaped = if uz >= 0.0 {
            flat.end..under.end
        } else {
            under.start..flat.start
        };
        let full = n - under.len();
        let c = h + (body.c_ref + az);
        let [m0, m1, m2, _] = body.moments(i, &shaped);
        let h1 = m0 * c + uz * m1;
        let h2 = m0 * c * c + 2.0 * c * uz * m1 + uz * uz * m2;
        let sum_v = c1 * h1 + c2 * h2;
        let v_flat = if flat.is_empty() {
            0.0
        } else {
            b.volume(body.h_flat).0 * flat.len() as f64
        };
        Some(StripRuns {
            volume: (v_flat + sum_v + full as f64 * b.v0) * body.inv_n[i],
            sum_dv: c1 * m0 + 2.0 * c2 * h1,
            sum_xi_dv: c1 * m1 + 2.0 * c2 * (c * m1 + uz * m2),
            poly: (c1, c2),
            centre: c,
            flat,
            shaped,
        })
    }

    /// [`Self::body_loads`] for bag `i` when it is tilted and its volume law is a polynomial:
    /// the strips' sums in closed form over their runs ([`Self::strip_runs`]). The gas force
    /// is `(p − p_atm)/N` times `Σ V'_s` and its moment along the bag `Σ ξ_s·V'_s`. A flat
    /// strip's contact `depth·(k − λ·v_z)/N`, `depth = D − ξ·u_z`, `v_z = v_a + ξ·v_u`, is a
    /// quadratic in `ξ` while no strip's damper pulls (the factor is affine, so its ends
    /// bound it), and sums with the run's `Σ ξᵐ`, `m ≤ 3`. Friction, linear in the normal
    /// force, sums the same way while the slip is the same under every strip (no yaw rate, or
    /// one of rounding noise: [`ONE_SLIP`]);
    /// otherwise it is summed strip by strip with each strip's normal force in closed form.
    /// The difference from the strip-by-strip sums is rounding. Returns false (nothing added)
    /// for a law that is not a polynomial or a contact whose damper pulls.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn tilted_bag_loads(
        &self,
        body: &BodyModel,
        pose: &Pose,
        y: &[f64],
        i: usize,
        a: &Vector3<f64>,
        u: &Vector3<f64>,
        memo: &mut [(f64, f64); MEMO],
        bags: &mut [(f64, f64)],
        l: &mut Loads,
    ) -> bool {
        let Some(runs) = self.strip_runs(body, i, y[H], (a.z, u.z)) else {
            return false;
        };
        let (v, w) = (pose.vel, pose.w);
        let va = v.z + w.cross(a).z;
        let vu = w.cross(u).z;
        let xis = &body.xi[i];
        let inv_n = body.inv_n[i];
        // The flat run's contact, per strip inv_n·(D − ξ·u_z)·(K − λ·v_u·ξ).
        let (lam, uz) = (body.lambda, u.z);
        let depth0 = body.h_flat - runs.centre;
        let k_eff = body.k - lam * va;
        let (mut sn, mut snx, mut power) = (0.0, 0.0, 0.0);
        if !runs.flat.is_empty() {
            let ends = [xis[runs.flat.start], xis[runs.flat.end - 1]];
            if ends.iter().any(|&xi| body.k - lam * (va + xi * vu) <= 0.0) {
                return false;
            }
            let [m0, m1, m2, m3] = body.moments(i, &runs.flat);
            let (q0, q1, q2) = (
                depth0 * k_eff,
                -(depth0 * lam * vu + uz * k_eff),
                uz * lam * vu,
            );
            sn = inv_n * (q0 * m0 + q1 * m1 + q2 * m2);
            snx = inv_n * (q0 * m1 + q1 * m2 + q2 * m3);
            power = va * sn + vu * snx;
        }
        let input = (runs.volume, y[self.mass_index(i)]);
        let (gauge, _) = self.bag_gas(body, i, input, memo, bags);
        let sf = gauge * runs.sum_dv * inv_n;
        let sfx = gauge * runs.sum_xi_dv * inv_n;
        let (fz, fzx) = (sf + sn, sfx + snx);
        l.force.z += fz;
        l.torque += a.cross(&Vector3::new(0.0, 0.0, fz)) + u.cross(&Vector3::new(0.0, 0.0, fzx));
        l.gas_power += sf * va + sfx * vu;
        l.contact_power += power;
        if body.mu > 0.0 {
            let line = GroundLine::of(pose, a, u);
            let (s0, s1) = (line.s0, line.s1);
            // The gas bears on the ground under the shaped strips only at a gauge pressure.
            let gas_bears = gauge > 0.0;
            let mut fr = LineFriction::none();
            let slip = Vector2::new(s0.x, s0.y);
            let sigma = (slip.norm_squared() + body.v_eps * body.v_eps).sqrt();
            if s1.x.hypot(s1.y) * body.half_span[i] <= ONE_SLIP * sigma {
                // One slip under every strip: Σ f(N_s) = f(Σ N_s), Σ ξ·f = f(Σ ξ·N_s).
                let (n0, n1) = if gas_bears {
                    (sf + sn, sfx + snx)
                } else {
                    (sn, snx)
                };
                if n0 != 0.0 || n1 != 0.0 {
                    fr = LineFriction::one_slip(body, n0, n1, slip, l);
                }
            } else {
                let (c1, c2) = runs.poly;
                let mut strip = |xi: f64, normal: f64| {
                    if normal > 0.0 {
                        fr.add_strip(body, &line, xi, normal, l);
                    }
                };
                for &xi in &xis[runs.flat.clone()] {
                    strip(xi, inv_n * (depth0 - xi * uz) * (k_eff - lam * vu * xi));
                }
                if gas_bears {
                    for &xi in &xis[runs.shaped.clone()] {
                        let hs = runs.centre + xi * uz;
                        strip(xi, gauge * (c1 + 2.0 * c2 * hs) * inv_n);
                    }
                }
            }
            line.add(&fr, l);
        }
        true
    }

    /// The rigid-body right-hand side.
    pub(crate) fn rhs_body(&self, body: &BodyModel, y: &[f64], dy: &mut [f64]) {
        with_bag_states(self.bags.len(), |st| self.rhs_body_with(body, y, dy, st));
    }

    /// [`Self::rhs_body`] with a buffer for the bags' states.
    fn rhs_body_with(&self, body: &BodyModel, y: &[f64], dy: &mut [f64], st: &mut [(f64, f64)]) {
        let pose = self.pose(body, y);
        let l = self.body_loads_at(body, &pose, y, st);
        let e = self.body_index();
        // Gas: the vertical model's flows at each bag's pressure.
        let wi = self.work_index();
        for (i, b) in self.bags.iter().enumerate() {
            if body.share_copies
                && let Some(j) = body.copies[i]
                && st[i] == st[j]
                && self.same_vents_open(i, j)
            {
                // The copy's flows: the same function of the same numbers ([`copies`]).
                let n = b.vents.len();
                let from = self.vent_mass_index(self.bags[j].first_vent);
                let to = self.vent_mass_index(b.first_vent);
                dy.copy_within(from..from + n, to);
                dy[self.mass_index(i)] = dy[self.mass_index(j)];
                dy[self.enthalpy_index(i)] = dy[self.enthalpy_index(j)];
                continue;
            }
            let (gauge, rho) = st[i];
            let p = gauge + self.p_atm;
            let first = self.vent_mass_index(b.first_vent);
            let vents = &mut dy[first..first + b.vents.len()];
            let (out, enthalpy) = self.bag_outflow(i, p, rho, y, vents);
            dy[self.mass_index(i)] = -out;
            dy[self.enthalpy_index(i)] = enthalpy;
            if !self.hinges.is_empty() {
                self.lid_rhs(i, gauge, y, dy);
            }
        }
        let a = l.force / self.mass + body.gravity;
        dy[H] = y[V];
        dy[V] = a.z;
        let x = self.position_index();
        dy[x] = y[e];
        dy[x + 1] = y[e + 1];
        dy[e] = a.x;
        dy[e + 1] = a.y;
        let qd = quaternion_rate([y[e + 2], y[e + 3], y[e + 4], y[e + 5]], &pose.w_body);
        dy[e + 2..e + 6].copy_from_slice(&qd);
        let tau = pose.r.transpose() * l.torque;
        let wd = angular_acceleration(&body.inertia, &body.inverse, &pose.w_body, &tau);
        dy[e + 6] = wd.x;
        dy[e + 7] = wd.y;
        dy[e + 8] = wd.z;
        dy[wi] = -l.gas_power;
        dy[self.contact_work_index()] = -l.contact_power;
        dy[self.friction_work_index()] = -l.friction_power;
        if let Some(c) = &body.canopy {
            let k = self.canopy_index();
            dy[k] = -c.inv_tau * y[k];
            dy[self.canopy_work_index()] = l.canopy_power;
        }
    }

    /// [`Self::body_loads`] with the bag states kept on the stack (up to 16 bags).
    pub fn body_loads_only(&self, body: &BodyModel, y: &[f64]) -> Loads {
        self.body_loads_at_pose(body, &self.pose(body, y), y)
    }

    /// Acceleration of the CG (ground frame, m/s²) and angular acceleration (ground frame,
    /// rad/s²) at state `y`.
    pub fn body_accelerations(&self, body: &BodyModel, y: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let pose = self.pose(body, y);
        let l = self.body_loads_at_pose(body, &pose, y);
        self.accelerations_of(body, &pose, &l)
    }

    /// The CG's acceleration along the ground's normal under the loads `l` (m/s², up
    /// positive): `F_z/m + g_z`, Newton's second law.
    #[inline]
    pub fn heave_acceleration(&self, body: &BodyModel, l: &Loads) -> f64 {
        l.force.z / self.mass + body.gravity.z
    }

    /// [`Self::body_accelerations`] from the body's `pose` and the loads `l` at one state.
    pub fn accelerations_of(
        &self,
        body: &BodyModel,
        pose: &Pose,
        l: &Loads,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let a = l.force / self.mass + body.gravity;
        let tau = pose.r.transpose() * l.torque;
        let wd = angular_acceleration(&body.inertia, &body.inverse, &pose.w_body, &tau);
        (a, pose.r * wd)
    }

    /// What the run observes of the body at state `y` in one evaluation: its pose, its loads,
    /// each bag's gauge pressure into `gauges` (Pa) and the CG's vertical acceleration (g, up
    /// positive), as [`Model::pressures_and_accel`] gives it.
    pub fn body_observables(
        &self,
        body: &BodyModel,
        y: &[f64],
        gauges: &mut [f64],
    ) -> (Pose, Loads, f64) {
        let pose = self.pose(body, y);
        let l = with_bag_states(self.bags.len(), |st| {
            let l = self.body_loads_at(body, &pose, y, st);
            for (o, (g, _)) in gauges.iter_mut().zip(st.iter()) {
                *o = *g;
            }
            l
        });
        let accel = self.heave_acceleration(body, &l) / self.g;
        (pose, l, accel)
    }

    /// Acceleration (g) of the body point `r_body` along the body's `z` axis (the seat's spine
    /// axis, up positive like the CG's `accel_g`): `a_p = a + α × d + ω × (ω × d)`,
    /// `d = R·r_body`.
    pub fn point_accel_g(&self, body: &BodyModel, y: &[f64], r_body: &Vector3<f64>) -> f64 {
        let acc = self.body_accelerations(body, y);
        self.point_accel_g_at(&self.pose(body, y), acc, r_body)
    }

    /// [`Self::point_accel_g`] from the body's `pose` and its accelerations `(a, α)` of
    /// [`Self::body_accelerations`] at one state, for several points at the cost of one.
    pub fn point_accel_g_at(
        &self,
        pose: &Pose,
        (a, alpha): (Vector3<f64>, Vector3<f64>),
        r_body: &Vector3<f64>,
    ) -> f64 {
        let d = pose.offset(r_body);
        let ap = a + alpha.cross(&d) + pose.w.cross(&pose.w.cross(&d));
        let up = pose.r.column(2);
        ap.dot(&up) / self.g
    }

    /// The kinetic plus potential energy of the body at state `y` (J), potential from the
    /// ground frame's origin: `½·m·|v|² + ½·ωᵀ·I·ω − m·g⃗·r`.
    pub fn body_energy(&self, body: &BodyModel, y: &[f64]) -> f64 {
        let p = self.pose(body, y);
        0.5 * self.mass * p.vel.norm_squared() + 0.5 * p.w_body.dot(&(body.inertia * p.w_body))
            - self.mass * body.gravity.dot(&p.pos)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;

    /// The collapsed sums of a level bag equal the strip-by-strip ones: pressed in, flat on the
    /// ground with a pitch rate and a roll rate, sliding, at rest.
    #[test]
    fn level_bags_collapse_to_the_strip_sums() {
        let d = preset("tl-stream-level.ron").unwrap().unwrap();
        let mut m = Model::new(&d);
        let y0 = m.initial_state();
        let e = m.body_index();
        let nb = m.bags.len();
        let mut cases = Vec::new();
        for (h, vz, vx, wx, wy) in [
            (0.9, -10.0, 0.0, 0.0, 0.0),
            (0.5, -3.0, 4.0, 0.0, 0.0),
            (0.005, -0.5, 2.0, 0.3, -0.2),
            (0.005, 0.0, 1e-9, 0.0, 0.0),
            (0.0, 0.2, 0.0, 0.0, 1e-13),
        ] {
            let mut y = y0.clone();
            y[H] = h;
            y[V] = vz;
            y[e] = vx;
            y[e + 6] = wx;
            y[e + 7] = wy;
            cases.push(y);
        }
        for y in &cases {
            let body = m.body.as_ref().unwrap();
            let mut st = vec![(0.0, 0.0); nb];
            let fast = m.body_loads(body, y, &mut st);
            let st_fast = st.clone();
            m.body.as_mut().unwrap().collapse_level = false;
            m.body.as_mut().unwrap().closed_form = false;
            let body = m.body.as_ref().unwrap();
            let slow = m.body_loads(body, y, &mut st);
            m.body.as_mut().unwrap().collapse_level = true;
            m.body.as_mut().unwrap().closed_form = true;
            let scale = slow.force.norm().max(1.0);
            assert!((fast.force - slow.force).norm() <= 1e-11 * scale, "{y:?}");
            assert!(
                (fast.torque - slow.torque).norm() <= 1e-11 * scale * 3.0,
                "{y:?}"
            );
            for (a, b) in [
                (fast.gas_power, slow.gas_power),
                (fast.contact_power, slow.contact_power),
                (fast.friction_power, slow.friction_power),
            ] {
                assert!((a - b).abs() <= 1e-11 * scale * 10.0, "{y:?}: {a} {b}");
            }
            for (a, b) in st_fast.iter().zip(&st) {
                assert!(
                    (a.0 - b.0).abs() <= 1e-9 * b.0.abs().max(1.0),
                    "{a:?} {b:?}"
                );
            }
        }
    }

    /// Tilted bags summed in closed form equal the strip-by-strip sums to rounding, in every
    /// regime: full, shaped, partly and wholly flat, pitched, rolled and yawed, sliding with
    /// and without a yaw rate, at a gauge pressure and below ambient.
    #[test]
    fn tilted_bags_sum_in_closed_form() {
        use crate::physics::rigid_body::attitude;
        let mut d = preset("tl-stream-drift.ron").unwrap().unwrap();
        // Each shape with a polynomial law, and one without (which keeps the strip sums).
        let shapes = [
            d.bags[0].shape.clone(),
            crate::physics::shape::Shape::HorizontalCylinder {
                diameter_m: 1.1,
                length_m: 2.0,
            },
            crate::physics::shape::Shape::Box {
                length_m: 2.0,
                width_m: 1.0,
                height_m: 1.1,
            },
            crate::physics::shape::Shape::Pillow {
                diameter_m: 2.0,
                height_m: 1.1,
            },
        ];
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rand = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut checked, mut taken) = (0, 0);
        for shape in shapes {
            d.bags[0].shape = shape;
            let mut m = Model::new(&d);
            let y0 = m.initial_state();
            let e = m.body_index();
            let nb = m.bags.len();
            for case in 0..400 {
                let mut y = y0.clone();
                let (pitch, roll, yaw) = (
                    (rand() - 0.5) * 0.6,
                    (rand() - 0.5) * 0.4,
                    (rand() - 0.5) * 0.4,
                );
                let q = attitude(pitch, roll, yaw);
                y[H] = -0.3 + 1.6 * rand();
                y[V] = (rand() - 0.7) * 8.0;
                y[e] = (rand() - 0.5) * 10.0;
                y[e + 1] = (rand() - 0.5) * 10.0;
                y[e + 2..e + 6].copy_from_slice(&[q.w, q.i, q.j, q.k]);
                y[e + 6] = (rand() - 0.5) * 2.0;
                y[e + 7] = (rand() - 0.5) * 2.0;
                // Half the cases without a yaw rate: one slip under every strip.
                y[e + 8] = if case % 2 == 0 { 0.0 } else { rand() - 0.5 };
                for i in 0..nb {
                    // Gas masses from near empty (below ambient) to well above the fill.
                    y[m.mass_index(i)] *= 0.05 + 1.5 * rand();
                }
                let body = m.body.as_ref().unwrap();
                let mut st = vec![(0.0, 0.0); nb];
                let fast = m.body_loads(body, &y, &mut st);
                let st_fast = st.clone();
                let vols: Vec<_> = (0..nb)
                    .map(|i| m.body_bag_volume(body, &m.pose(body, &y), i, y[H]))
                    .collect();
                m.body.as_mut().unwrap().closed_form = false;
                let body = m.body.as_ref().unwrap();
                let slow = m.body_loads(body, &y, &mut st);
                for (i, fv) in vols.iter().enumerate() {
                    let sv = m.body_bag_volume(body, &m.pose(body, &y), i, y[H]);
                    assert!(
                        (fv.0 - sv.0).abs() <= 1e-12 * sv.0.abs().max(1e-3),
                        "{fv:?} {sv:?}"
                    );
                    assert!(
                        (fv.1 - sv.1).abs() <= 1e-12 * sv.1.abs().max(1e-3),
                        "{fv:?} {sv:?}"
                    );
                }
                m.body.as_mut().unwrap().closed_form = true;
                let scale = slow.force.norm().max(1.0);
                assert!(
                    (fast.force - slow.force).norm() <= 1e-11 * scale,
                    "{case}: {} {}",
                    fast.force,
                    slow.force
                );
                assert!(
                    (fast.torque - slow.torque).norm() <= 1e-11 * scale * 5.0,
                    "{case}: {} {}",
                    fast.torque,
                    slow.torque
                );
                for (a, b) in [
                    (fast.gas_power, slow.gas_power),
                    (fast.contact_power, slow.contact_power),
                    (fast.friction_power, slow.friction_power),
                ] {
                    assert!((a - b).abs() <= 1e-11 * scale * 20.0, "{case}: {a} {b}");
                }
                for (a, b) in st_fast.iter().zip(&st) {
                    assert!(
                        (a.0 - b.0).abs() <= 1e-9 * b.0.abs().max(1.0),
                        "{a:?} {b:?}"
                    );
                }
                checked += 1;
                // The closed form was taken (its rounding differs), or fell back to the strips.
                taken += usize::from(fast.force != slow.force || fast.torque != slow.torque);
            }
        }
        assert_eq!(checked, 1600);
        eprintln!("closed form taken in {taken} of {checked}");
        assert!(
            taken > 800,
            "closed form taken in only {taken} of {checked} cases"
        );
    }
}
