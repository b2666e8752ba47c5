//! The rigid body of a landing design as the model holds it: its compiled description
//! ([`BodyModel`], built by `BodyModel::new` in the landing module), the pose read from a state
//! vector and the loads on the body. Data only: the rigid-body equations are the landing
//! module's (`run::model::landing`).

use nalgebra::{Matrix3, Vector2, Vector3};

/// The rescue canopy's pull after touch-down, compiled from `landing.canopy`
/// ([`crate::physics::parachute::canopy_pull`]).
#[derive(Clone, Debug, PartialEq)]
pub struct CanopyModel {
    /// `½·ρ·C_D·S` (kg/m), `ρ` the ambient air's density.
    pub k: f64,
    /// Ground wind, ground frame (m/s).
    pub wind: Vector2<f64>,
    /// Riser attachment, body frame (m).
    pub riser: Vector3<f64>,
    /// `1/τ` of the collapse `φ̇ = −φ/τ` (1/s).
    pub inv_tau: f64,
    /// Time of the riser release (s).
    pub release: Option<f64>,
}

/// One strip of a bag, compiled.
#[derive(Clone, Debug, PartialEq)]
pub struct Strip {
    /// Body-frame point on the bag's top line (m).
    pub r: Vector3<f64>,
}

/// The rigid body and its ground, compiled from a design's landing section.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyModel {
    /// Inertia tensor about the CG, body frame (kg·m²).
    pub inertia: Matrix3<f64>,
    /// Its inverse.
    pub inverse: Matrix3<f64>,
    /// Per bag, its strips.
    pub strips: Vec<Vec<Strip>>,
    /// Per bag, its mount point (body frame, m): strip `s` is at `mount + ξ_s·axis`.
    pub mounts: Vec<Vector3<f64>>,
    /// Per bag, its axis (body frame, unit).
    pub axes: Vec<Vector3<f64>>,
    /// Per bag, the strips' positions `ξ_s` along the axis from the mount (m).
    pub xi: Vec<Vec<f64>>,
    /// Per bag, the largest `|ξ_s|` (m): the outermost strip's distance from the mount.
    pub half_span: Vec<f64>,
    /// Per bag, `Σ ξ_s²/N` (m²).
    pub xi_sq_mean: Vec<f64>,
    /// Per bag, the strip spacing's half `δ` (m): `ξ_s = j_s·δ` with the odd integers
    /// `j_s = 2s + 1 − N`.
    pub strip_step: Vec<f64>,
    /// Prefix sums `(s, Σ j, Σ j², Σ j³)` over the first `s` strips (`N + 1` rows, exact
    /// integers): the moments `Σ ξᵐ = δᵐ·Σ jᵐ` of any run of consecutive strips, for the
    /// closed-form sums of `Model::tilted_bag_loads`.
    pub strip_moments: Vec<[f64; 4]>,
    /// Whether tilted bags with polynomial volume laws are summed in closed form
    /// (`Model::tilted_bag_loads`); false forces the strip-by-strip sums (for tests that
    /// compare the two). Default true.
    pub closed_form: bool,
    /// Whether level bags' strips collapse into one (`Model::level_bag_loads`); false forces
    /// the strip-by-strip sums (for tests that compare the two). Default true.
    pub collapse_level: bool,
    /// Per bag, the first earlier bag that is a copy of it ([`copies`]).
    pub copies: Vec<Option<usize>>,
    /// Whether a bag whose gas state or vent flows would be computed from the same numbers
    /// as its copy's takes the copy's instead; false computes every bag (for tests that
    /// compare the two). Default true.
    pub share_copies: bool,
    /// Per bag, `1/N`.
    pub inv_n: Vec<f64>,
    /// Per bag, half its width across the axis as a body-frame vector (m): the support
    /// polygon's edges.
    pub edges: Vec<Vector3<f64>>,
    /// Seat names and body-frame positions (m).
    pub seats: Vec<(String, Vector3<f64>)>,
    /// Airframe point names and body-frame positions (m).
    pub points: Vec<(String, Vector3<f64>)>,
    /// Friction coefficient (–).
    pub mu: f64,
    /// Friction regularisation speed (m/s).
    pub v_eps: f64,
    /// Contact stiffness of a point (N/m).
    pub k: f64,
    /// Hunt–Crossley damping `λ = 2·ζ·√(k·m)/δ_s`, `δ_s = m·g/k` (N·s/m²): at the static
    /// depth of the whole body on one point the contact has the damping ratio `ζ`.
    pub lambda: f64,
    /// Gravity in the ground frame (m/s²).
    pub gravity: Vector3<f64>,
    /// `z_cg − h` (m): the CG's height above the state's `h`.
    pub c_ref: f64,
    /// Attitude at touch-down `(w, i, j, k)`.
    pub q0: [f64; 4],
    /// CG velocity at touch-down, ground frame (m/s).
    pub v0: Vector3<f64>,
    /// The state's `h` at touch-down (m): the design's initial height, or the CG height asked
    /// for less `c_ref`.
    pub h_init: f64,
    /// Body rates at touch-down (rad/s).
    pub w0: Vector3<f64>,
    /// Time followed after the stroke (s).
    pub settle_time: f64,
    /// Strip height below which a bag counts as flat (m): `BOTTOM_MARGIN·h0`, where the
    /// vertical model ends its stroke. Below it the strip's gas volume stays at `V(h_flat)`
    /// and pushes no more (the law is singular at zero volume); the flat fabric bears as a
    /// contact instead.
    pub h_flat: f64,
    /// The canopy's pull after touch-down, when the design has one.
    pub canopy: Option<CanopyModel>,
}

/// Calls `f` with a zeroed buffer of `n` bag states `(gauge, density)`: on the stack for up to
/// 16 bags (the right-hand side allocates nothing), on the heap beyond.
pub(crate) fn with_bag_states<R>(n: usize, f: impl FnOnce(&mut [(f64, f64)]) -> R) -> R {
    if n <= 16 {
        let mut stack = [(0.0f64, 0.0f64); 16];
        f(&mut stack[..n])
    } else {
        f(&mut vec![(0.0, 0.0); n])
    }
}

/// The kinematic state of the body, read from a state vector.
#[derive(Clone, Copy, Debug)]
pub struct Pose {
    /// Rotation body → ground.
    pub r: Matrix3<f64>,
    /// CG position, ground frame (m).
    pub pos: Vector3<f64>,
    /// CG velocity, ground frame (m/s).
    pub vel: Vector3<f64>,
    /// Angular velocity, body frame (rad/s).
    pub w_body: Vector3<f64>,
    /// Angular velocity, ground frame (rad/s).
    pub w: Vector3<f64>,
}

impl Pose {
    /// Ground-frame offset from the CG of the body point `r_body` (m).
    #[inline]
    pub fn offset(&self, r_body: &Vector3<f64>) -> Vector3<f64> {
        self.r * r_body
    }

    /// Velocity of the body point at ground-frame offset `d` from the CG (m/s).
    #[inline]
    pub fn velocity_at(&self, d: &Vector3<f64>) -> Vector3<f64> {
        self.vel + self.w.cross(d)
    }
}

/// Forces on the body at one state, and the power of each kind.
#[derive(Clone, Copy, Debug, Default)]
pub struct Loads {
    /// Total force without gravity, ground frame (N).
    pub force: Vector3<f64>,
    /// Torque about the CG, ground frame (N·m).
    pub torque: Vector3<f64>,
    /// Power of the bags' gas forces on the body (W).
    pub gas_power: f64,
    /// Power of the contact normal forces (W).
    pub contact_power: f64,
    /// Power of friction (W, ≤ 0).
    pub friction_power: f64,
    /// Power of the canopy's pull (W).
    pub canopy_power: f64,
    /// The canopy's pull, ground frame (N).
    pub canopy_force: Vector2<f64>,
}
