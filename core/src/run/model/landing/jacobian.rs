//! The rigid-body landing's Jacobian `J = ∂f/∂y` over the stiff states, assembled in one pass.
//!
//! RODAS3 needs `J` at every step. By forward differences it costs one right-hand side per
//! stiff state (14 for three bags), each summing every strip of every bag. Here it is built
//! from the same laws as [`Model::body_loads`] by the chain rule (units: the state's, per
//! unit of the state it is differentiated by):
//!
//! - **Strips as moments.** Along bag `i` every strip quantity is affine in the strip's
//!   position `ξ`: height `h_s = H0 + ξ·H1`, vertical speed `v_s = W0 + ξ·W1`, slip
//!   `s_s = S0 + ξ·S1`, lever `d_s = a + ξ·u` (module docs of [`crate::run::model::landing`]). The
//!   gradient of a sum over strips of `c(h_s, v_s, s_s, p_i)` is therefore
//!   `Σ ∂c/∂h·(∇H0 + ξ·∇H1) + …`: the moments `Σ ∂c/∂h`, `Σ ξ·∂c/∂h`, `Σ ξ²·∂c/∂h` (the last for
//!   torques) of scalar partials, times the gradients of the bag's handful of quantities. A
//!   strip costs a few scalar products whatever the number of states. A level bag whose strips
//!   all bear alike (one contact and friction regime, one slip) has summands that are cubics
//!   in `ξ`, summed exactly by the symmetric two-point rule at `±√(Σ ξ²/N)`.
//! - **Strip laws.** Gas `F = p_g·V'(h_s)/N` (`∂F/∂h_s = p_g·V''/N`, `V''` the shape law's
//!   ([`crate::run::model::BagModel::volume_curvature`])); Hunt–Crossley contact
//!   `n = δ·(k − λ·v_s)/N`; regularised friction `f = −μ·n·s/σ`, `σ = √(|s|² + v_ε²)`, with
//!   `∂f/∂n = −μ·s/σ` and `∂f/∂s = −(μ·n/σ)·(I − s·sᵀ/σ²)`.
//! - **Gas.** Each bag's pressure, vent flows and vented enthalpy depend on the state only
//!   through its volume `V_i` and gas mass `m_i`; their derivatives in `V` and `m` are forward
//!   differences of the bag's gas law and vent laws, by the steps the solver's own
//!   differences would take (the volume its step in `h` sweeps): the vents' `√Δp` cusp at
//!   ambient makes the slope there depend on the step, and so a level landing keeps the
//!   vertical model's. `∇V_i = (Σ V'_s·∇h_s)/N`.
//! - **Body.** `R(q) = Q(q)/|q|²` for the normalised quaternion (Q quadratic in `q`), so
//!   `∂R/∂q_j = (∂Q/∂q_j − 2·q_j·R)/|q|²`; `ω = R·ω_b`; the quaternion rate is bilinear; Euler's
//!   equations give `∂ω̇_b = I⁻¹·(∂(Rᵀ·τ) − ∂ω_b × I·ω_b − ω_b × I·∂ω_b)`.
//!
//! Quadrature rows (vent masses, enthalpies, work and energy books, position) are filled too:
//! the solver's block-triangular solve uses them. A bag with no vents has its mass's column
//! left at zero: its mass then stays bit for bit (see [`Model::body_jacobian`]'s end). Designs with hinged lids, more than 16 bags
//! or more than 13 vents on a bag keep forward differences ([`Model::body_jacobian`] returns
//! false). A test checks every entry against
//! central differences of the right-hand side in ten states of each rigid-body preset.
//!
//! Why not differences throughout: at an event cut (a strip reaching the flat-bag height, where
//! the gas force jumps) a forward difference straddles the jump and gives entries that scale
//! with one over the step; the step after every such cut then failed repeatedly.

use crate::physics::rigid_body::{NOISE_SPEED, friction_derivatives};
use crate::run::model::body::BodyModel;
use crate::run::model::landing::EXTRA;
use crate::run::model::{H, Model, V};
use nalgebra::{Matrix2, Matrix3, SVector, Vector2, Vector3};

/// Local columns: `h, v, v_x, v_y, q_w, q_i, q_j, q_k, ω_x, ω_y, ω_z, φ`.
const K: usize = 12;
const LH: usize = 0;
const LV: usize = 1;
const LVX: usize = 2;
const LVY: usize = 3;
const LQ: usize = 4;
const LW: usize = 8;
const LPHI: usize = 11;
/// Gas rows per bag: gauge, outflow, enthalpy, then up to 13 vents.
const GAS_ROWS: usize = 16;
/// Bags the closed form takes (its buffers are on the stack); more keep differences.
const MAX_BAGS: usize = 16;

/// Gradient of a scalar over the local columns.
type G = SVector<f64, K>;
/// Gradient of a 2-vector: one row per component.
type G2 = [G; 2];
/// Gradient of a 3-vector: one row per component.
type G3 = [G; 3];

/// The zero gradient of a 3-vector.
#[inline]
fn zero3() -> G3 {
    [G::zeros(); 3]
}

/// `∇p × s + p × ∇s`.
#[inline]
fn cross_grad(gp: &G3, p: &Vector3<f64>, s: &Vector3<f64>, gs: &G3) -> G3 {
    [
        gp[1] * s.z - gp[2] * s.y + gs[2] * p.y - gs[1] * p.z,
        gp[2] * s.x - gp[0] * s.z + gs[0] * p.z - gs[2] * p.x,
        gp[0] * s.y - gp[1] * s.x + gs[1] * p.x - gs[0] * p.y,
    ]
}

/// `∇a + ∇b`.
#[inline]
fn add3(a: &G3, b: &G3) -> G3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `M·∇v` for a constant matrix `M`.
#[inline]
fn mat3(m: &Matrix3<f64>, g: &G3) -> G3 {
    std::array::from_fn(|r| g[0] * m[(r, 0)] + g[1] * m[(r, 1)] + g[2] * m[(r, 2)])
}

/// `M·∇v` for a constant 2×2 matrix `M`.
#[inline]
fn mat2(m: &Matrix2<f64>, g: &G2) -> G2 {
    [
        g[0] * m[(0, 0)] + g[1] * m[(0, 1)],
        g[0] * m[(1, 0)] + g[1] * m[(1, 1)],
    ]
}

/// `c ⊗ ∇x`: the gradient of `c·x` for a constant 2-vector `c` and a scalar `x`.
#[inline]
fn outer2(c: &Vector2<f64>, g: &G) -> G2 {
    [g * c.x, g * c.y]
}

/// `(∇v)ᵀ·c`: the gradient of `c·v` for a constant 2-vector `c`.
#[inline]
fn dot2(g: &G2, c: &Vector2<f64>) -> G {
    g[0] * c.x + g[1] * c.y
}

/// `(∇x, ∇y, 0)` of a 2-vector gradient.
#[inline]
fn lift(g: &G2) -> G3 {
    [g[0], g[1], G::zeros()]
}

/// Gradients of the loads over the local columns, and their parts per bag's gas mass.
struct LoadGrad {
    /// Force (N per unit of the column).
    f: G3,
    /// Torque about the CG, ground frame.
    tau: G3,
    /// Gas, contact, friction and canopy powers (W).
    power: [G; 4],
    /// Per bag (up to [`MAX_BAGS`]): `∂F/∂m_i`, `∂τ/∂m_i`, `∂P/∂m_i` (gas, contact, friction).
    mass: [(Vector3<f64>, Vector3<f64>, [f64; 3]); MAX_BAGS],
}

/// A bag's gas laws at volume `vol` (m³) and mass `m` (kg): gauge pressure (Pa), total outflow
/// (kg/s), vented enthalpy rate (W), as the right-hand side has them
/// ([`Model::bag_outflow`]), and each vent's flow (kg/s) into `vents`.
#[inline]
fn gas_rows(model: &Model, i: usize, vol: f64, m: f64, y: &[f64], vents: &mut [f64]) -> [f64; 3] {
    let (p, _, rho) = model.bags[i].gas_state(vol, m, model.p_atm);
    let nv = model.bags[i].vents.len();
    let (out, enthalpy) = model.bag_outflow(i, p, rho, y, &mut vents[..nv]);
    [p - model.p_atm, out, enthalpy]
}

/// The rotation `R(q)` of the normalised quaternion and `∂R/∂q_j`, `j = w, i, j, k`.
fn rotation_grad(q: [f64; 4]) -> (Matrix3<f64>, [Matrix3<f64>; 4]) {
    let [w, x, y, z] = q;
    let s = w * w + x * x + y * y + z * z;
    let qm = Matrix3::new(
        w * w + x * x - y * y - z * z,
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        w * w - x * x + y * y - z * z,
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        w * w - x * x - y * y + z * z,
    );
    let r = qm / s;
    let dq = [
        Matrix3::new(w, -z, y, z, w, -x, -y, x, w),
        Matrix3::new(x, y, z, y, -x, -w, z, w, -x),
        Matrix3::new(-y, x, w, x, y, z, -w, z, -y),
        Matrix3::new(-z, -w, x, w, -z, y, x, y, z),
    ];
    let d = [0, 1, 2, 3].map(|j| (dq[j] * 2.0 - r * (2.0 * q[j])) / s);
    (r, d)
}

/// Kinematics of the body at one state and their gradients.
struct Kin {
    r: Matrix3<f64>,
    dr: [Matrix3<f64>; 4],
    pos_z: f64,
    vel: Vector3<f64>,
    w: Vector3<f64>,
    g_vel: G3,
    g_w: G3,
}

impl Kin {
    /// `R·r` and its gradient for a body-frame vector `r`.
    #[inline]
    fn rotate(&self, r: &Vector3<f64>) -> (Vector3<f64>, G3) {
        let mut g = zero3();
        for j in 0..4 {
            let d = self.dr[j] * r;
            for (row, v) in g.iter_mut().zip(d.iter()) {
                row[LQ + j] = *v;
            }
        }
        (self.r * r, g)
    }

    /// Velocity of the point at offset `d` (gradient `gd`): `v + ω × d`.
    #[inline]
    fn point_velocity(&self, d: &Vector3<f64>, gd: &G3) -> (Vector3<f64>, G3) {
        (
            self.vel + self.w.cross(d),
            add3(&self.g_vel, &cross_grad(&self.g_w, &self.w, d, gd)),
        )
    }

    /// `e_h`.
    fn g_z(&self) -> G {
        let mut g = G::zeros();
        g[LH] = 1.0;
        g
    }
}

/// Adds `p × (0, 0, s)` with gradients to the torque.
#[inline]
fn add_vertical_torque(
    tau: &mut Vector3<f64>,
    g_tau: &mut G3,
    p: &Vector3<f64>,
    gp: &G3,
    s: f64,
    gs: &G,
) {
    *tau += Vector3::new(p.y * s, -p.x * s, 0.0);
    g_tau[0] += gp[1] * s + gs * p.y;
    g_tau[1] -= gp[0] * s + gs * p.x;
}

/// Adds `p × (f_x, f_y, 0)` with gradients to the torque.
#[inline]
fn add_horizontal_torque(g_tau: &mut G3, p: &Vector3<f64>, gp: &G3, f: &Vector2<f64>, gf: &G2) {
    let f3 = Vector3::new(f.x, f.y, 0.0);
    *g_tau = add3(g_tau, &cross_grad(gp, p, &f3, &lift(gf)));
}

impl Model {
    /// The Jacobian of the rigid-body right-hand side over the stiff states at `y`, column-major
    /// `n × nc` into `jac` (`n` the state count, `nc` [`crate::solver::integrator::OdeSystem::stiff_dim`]),
    /// by the module's closed form. Returns false (and leaves `jac` alone) for a design it does
    /// not cover (module docs); the solver then takes forward differences.
    pub fn body_jacobian(&self, y: &[f64], steps: &[f64], jac: &mut [f64]) -> bool {
        let Some(body) = self.body.as_deref() else {
            return false;
        };
        if !self.hinges.is_empty() {
            return false;
        }
        let n = self.dim_total();
        let nc = 2 + self.bags.len() + self.extra();
        if jac.len() < n * nc
            || y.len() < n
            || steps.len() < nc
            || self.bags.len() > MAX_BAGS
            || self.bags.iter().any(|b| b.vents.len() > GAS_ROWS - 3)
        {
            return false;
        }
        jac[..n * nc].fill(0.0);
        let e = self.body_index();
        // Local column → state index.
        let mut col = [0usize; K];
        col[LH] = H;
        col[LV] = V;
        col[LVX] = e;
        col[LVY] = e + 1;
        for j in 0..4 {
            col[LQ + j] = e + 2 + j;
        }
        for k in 0..3 {
            col[LW + k] = e + 6 + k;
        }
        let has_phi = body.canopy.is_some();
        col[LPHI] = if has_phi { e + EXTRA } else { usize::MAX };
        let q = [y[e + 2], y[e + 3], y[e + 4], y[e + 5]];
        let (r, dr) = rotation_grad(q);
        let w_b = Vector3::new(y[e + 6], y[e + 7], y[e + 8]);
        let mut g_vel = zero3();
        g_vel[0][LVX] = 1.0;
        g_vel[1][LVY] = 1.0;
        g_vel[2][LV] = 1.0;
        let mut g_w = zero3();
        for j in 0..4 {
            let d = dr[j] * w_b;
            for rr in 0..3 {
                g_w[rr][LQ + j] = d[rr];
            }
        }
        for rr in 0..3 {
            for k in 0..3 {
                g_w[rr][LW + k] = r[(rr, k)];
            }
        }
        let kin = Kin {
            r,
            dr,
            pos_z: y[H] + body.c_ref,
            vel: Vector3::new(y[e], y[e + 1], y[V]),
            w: r * w_b,
            g_vel,
            g_w,
        };
        let mut lg = LoadGrad {
            f: zero3(),
            tau: zero3(),
            power: [G::zeros(); 4],
            mass: [(Vector3::zeros(), Vector3::zeros(), [0.0; 3]); MAX_BAGS],
        };
        // The torque's value (N·m, ground frame): Euler's equations need it with its gradient.
        let mut torque = Vector3::zeros();
        for i in 0..self.bags.len() {
            let nv = self.bags[i].vents.len();
            // Gas rows: ṁ_i, enthalpy, vent masses, through (V_i, m_i).
            let (g_vol, dv, dm) = self.bag_gradients(body, &kin, y, steps, i, &mut lg, &mut torque);
            let mi = self.mass_index(i);
            let first = self.bags[i].first_vent;
            let mut put = |state: usize, k: usize, sign: f64| {
                for c in 0..K {
                    if col[c] != usize::MAX && g_vol[c] != 0.0 {
                        jac[col[c] * n + state] += sign * dv[k] * g_vol[c];
                    }
                }
                jac[mi * n + state] += sign * dm[k];
            };
            put(mi, 1, -1.0);
            put(self.enthalpy_index(i), 2, 1.0);
            for j in 0..nv {
                put(self.vent_mass_index(first + j), 3 + j, 1.0);
            }
        }
        self.point_gradients(body, &kin, &mut lg, &mut torque);
        self.canopy_gradient(body, &kin, y, &mut lg, &mut torque);
        // Rows of the body's equations.
        let mass = self.mass;
        let set = |jac: &mut [f64], state: usize, g: &G, m: &dyn Fn(usize) -> f64| {
            for c in 0..K {
                if col[c] != usize::MAX {
                    jac[col[c] * n + state] += g[c];
                }
            }
            for i in 0..self.bags.len() {
                jac[self.mass_index(i) * n + state] += m(i);
            }
        };
        jac[V * n + H] = 1.0;
        let x = self.position_index();
        jac[e * n + x] = 1.0;
        jac[(e + 1) * n + x + 1] = 1.0;
        for (state, rr) in [(e, 0), (e + 1, 1), (V, 2)] {
            set(jac, state, &(lg.f[rr] / mass), &|i| lg.mass[i].0[rr] / mass);
        }
        // Quaternion rate, bilinear in (q, ω_b).
        let [qw, qx, qy, qz] = q;
        let (wx, wy, wz) = (w_b.x, w_b.y, w_b.z);
        let dq_dq = [
            [0.0, -wx, -wy, -wz],
            [wx, 0.0, wz, -wy],
            [wy, -wz, 0.0, wx],
            [wz, wy, -wx, 0.0],
        ];
        let dq_dw = [[-qx, -qy, -qz], [qw, -qz, qy], [qz, qw, -qx], [-qy, qx, qw]];
        for a in 0..4 {
            for b in 0..4 {
                jac[(e + 2 + b) * n + e + 2 + a] += 0.5 * dq_dq[a][b];
            }
            for k in 0..3 {
                jac[(e + 6 + k) * n + e + 2 + a] += 0.5 * dq_dw[a][k];
            }
        }
        // Euler's equations.
        let iw = body.inertia * w_b;
        let mut g_taub = mat3(&r.transpose(), &lg.tau);
        for j in 0..4 {
            let d = dr[j].transpose() * torque;
            for rr in 0..3 {
                g_taub[rr][LQ + j] += d[rr];
            }
        }
        for k in 0..3 {
            let ek = Vector3::ith(k, 1.0);
            let d = ek.cross(&iw) + w_b.cross(&(body.inertia * ek));
            for rr in 0..3 {
                g_taub[rr][LW + k] -= d[rr];
            }
        }
        let g_wd = mat3(&body.inverse, &g_taub);
        let m_wd: [Vector3<f64>; MAX_BAGS] =
            std::array::from_fn(|i| body.inverse * (r.transpose() * lg.mass[i].1));
        for k in 0..3 {
            set(jac, e + 6 + k, &g_wd[k], &|i| m_wd[i][k]);
        }
        // Energy books: d(work)/dt = −P_gas, contact −P_contact, friction −P_friction.
        let books = [
            (self.work_index(), 0, -1.0),
            (self.contact_work_index(), 1, -1.0),
            (self.friction_work_index(), 2, -1.0),
        ];
        for (state, kk, sign) in books {
            set(jac, state, &(lg.power[kk] * sign), &|i| {
                sign * lg.mass[i].2[kk]
            });
        }
        if let Some(c) = &body.canopy {
            let k = self.canopy_index();
            jac[k * n + k] = -c.inv_tau;
            set(jac, self.canopy_work_index(), &lg.power[3], &|_| 0.0);
        }
        // A bag with no vents keeps its gas: its mass's row is zero, and zeroing its column
        // too leaves that state alone in the LU (no pivot swaps it out), so every step keeps
        // it bit for bit. The column only ever multiplies that state's increment, which is zero.
        for (i, b) in self.bags.iter().enumerate() {
            if b.vents.is_empty() {
                let c = self.mass_index(i);
                jac[c * n..(c + 1) * n].fill(0.0);
            }
        }
        true
    }

    /// Bag `i`'s strips: adds the gradients of its gas, contact and friction loads to `lg`
    /// (the mass part for its own gas mass) and their torque to `torque`. Returns the gradient
    /// of its volume and the derivatives in volume and in gas mass of its gas rows (gauge,
    /// outflow, enthalpy, then each vent's flow).
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn bag_gradients(
        &self,
        body: &BodyModel,
        kin: &Kin,
        y: &[f64],
        steps: &[f64],
        i: usize,
        lg: &mut LoadGrad,
        torque: &mut Vector3<f64>,
    ) -> (G, [f64; GAS_ROWS], [f64; GAS_ROWS]) {
        let b = &self.bags[i];
        let (a, g_a) = kin.rotate(&body.mounts[i]);
        let (u, g_u) = kin.rotate(&body.axes[i]);
        let g_z = kin.g_z();
        let g_h0 = g_z + g_a[2];
        let g_h1 = g_u[2];
        let (va, g_va) = kin.point_velocity(&a, &g_a);
        let w0 = va.z;
        let g_w0 = g_va[2];
        let wu = kin.w.cross(&u);
        let g_wu = cross_grad(&kin.g_w, &kin.w, &u, &g_u);
        let w1 = wu.z;
        let g_w1 = g_wu[2];
        let g0 = Vector3::new(a.x, a.y, -kin.pos_z);
        let mut g_g0 = g_a;
        g_g0[2] = -g_z;
        let g1 = Vector3::new(u.x, u.y, 0.0);
        let mut g_g1 = g_u;
        g_g1[2] = G::zeros();
        let (s0v, g_s0v) = kin.point_velocity(&g0, &g_g0);
        let s0 = s0v.xy();
        let g_s0: G2 = [g_s0v[0], g_s0v[1]];
        let s1v = kin.w.cross(&g1);
        let s1 = s1v.xy();
        let g_s1v = cross_grad(&kin.g_w, &kin.w, &g1, &g_g1);
        let g_s1: G2 = [g_s1v[0], g_s1v[1]];
        let h = y[H];
        let inv_n = body.inv_n[i];
        // First pass: volume and Σ V', Σ ξ·V'.
        let (mut vol, mut sd, mut sxd) = (0.0, 0.0, 0.0);
        for &xi in &body.xi[i] {
            let hs = h + (body.c_ref + (a.z + xi * u.z));
            let (v, d) = self.bags[i].volume(hs.max(body.h_flat));
            let d = if hs < body.h_flat { 0.0 } else { d };
            vol += v;
            sd += d;
            sxd += xi * d;
        }
        vol *= inv_n;
        let m = y[self.mass_index(i)];
        let g_vol = (g_h0 * sd + g_h1 * sxd) * inv_n;
        // Forward differences of the gas laws in V and m (gauge, outflow, enthalpy, vents), by
        // the steps the solver's own differences would make: `m` by its step for `m`, `V` by
        // the volume its step for `h` sweeps (the vent laws have a √Δp cusp at ambient, where
        // the slope depends on the step; so a level landing sees the vertical model's).
        let d_m = steps[self.mass_index(i)];
        let dv_dh = sd * inv_n;
        let d_vol = if dv_dh > 0.0 {
            dv_dh * steps[H]
        } else {
            f64::EPSILON.sqrt() * vol.abs().max(1e-9)
        };
        let mut vents = [0.0f64; GAS_ROWS - 3];
        let mut rows = |v: f64, mm: f64| {
            let mut out = [0.0; GAS_ROWS];
            out[..3].copy_from_slice(&gas_rows(self, i, v, mm, y, &mut vents));
            out[3..].copy_from_slice(&vents);
            out
        };
        let (base, vp, mp) = (rows(vol, m), rows(vol + d_vol, m), rows(vol, m + d_m));
        let dv: [f64; GAS_ROWS] = std::array::from_fn(|k| (vp[k] - base[k]) / d_vol);
        let dm: [f64; GAS_ROWS] = std::array::from_fn(|k| (mp[k] - base[k]) / d_m);
        let gauge = base[0];
        let (gv, gm) = (dv[0], dm[0]);
        let g_gauge = g_vol * gv;
        // Second pass: moments of the strips' partials.
        let friction_on = body.mu > 0.0;
        #[derive(Default)]
        struct Mom {
            fz: [f64; 2],
            fh: [f64; 3],
            fv: [f64; 3],
            fg: [f64; 2],
            f: [Vector2<f64>; 2],
            pnh: [Vector2<f64>; 3],
            pnv: [Vector2<f64>; 3],
            png: [Vector2<f64>; 2],
            mm: [Matrix2<f64>; 3],
            // Powers: gas (h0, h1, g, v0, v1), contact (h0, h1, v0, v1), friction (h0, h1, v0, v1, g).
            gas: [f64; 5],
            con: [f64; 4],
            fr: [f64; 5],
            beta: [Vector2<f64>; 2],
        }
        let mut mo = Mom::default();
        // A level bag whose strips all bear alike (the same contact and friction regimes, one
        // slip) has summands that are cubics in ξ: the symmetric two-point rule at ±√(Σξ²/N),
        // weight N/2 each, sums them exactly.
        let half = body.half_span[i];
        let count = body.xi[i].len() as f64;
        let uniform = {
            let hs = h + (body.c_ref + a.z);
            let level = self.bag_is_level(body, i, u.z);
            let one_slip = s1.norm() * half <= NOISE_SPEED;
            let (mut base, mut spread, mut contact_ok) = (0.0, 0.0, true);
            if hs < body.h_flat {
                let depth = body.h_flat - hs;
                contact_ok = body.k - body.lambda * (w0 + half * w1.abs()) > 0.0;
                base = inv_n * depth * (body.k - body.lambda * w0);
                spread = inv_n * depth * body.lambda * half * w1.abs();
            }
            if hs < b.h0 && hs >= body.h_flat {
                base += gauge * b.volume(hs).1 * inv_n;
            }
            let friction_ok = !friction_on || base - spread > 0.0 || base + spread <= 0.0;
            level && one_slip && contact_ok && friction_ok
        };
        let rule = [
            (-body.xi_sq_mean[i].sqrt(), 0.5 * count),
            (body.xi_sq_mean[i].sqrt(), 0.5 * count),
        ];
        let xis = &body.xi[i];
        let npts = if uniform { 2 } else { xis.len() };
        for (xi, wt) in (0..npts).map(|k| if uniform { rule[k] } else { (xis[k], 1.0) }) {
            let hs = h + (body.c_ref + (a.z + xi * u.z));
            let vz = w0 + xi * w1;
            let slip = Vector2::new(s0.x + xi * s1.x, s0.y + xi * s1.y);
            let (d, dd) = if hs < body.h_flat {
                (0.0, 0.0)
            } else {
                let d = b.volume(hs).1;
                (d, b.volume_curvature(hs))
            };
            let fz = gauge * d * inv_n;
            let fz_h = gauge * dd * inv_n;
            let fz_g = d * inv_n;
            let (mut nc, mut nc_h, mut nc_v) = (0.0, 0.0, 0.0);
            if hs < body.h_flat {
                let depth = body.h_flat - hs;
                let raw = depth * (body.k - body.lambda * vz);
                if raw > 0.0 {
                    nc = inv_n * raw;
                    nc_h = -inv_n * (body.k - body.lambda * vz);
                    nc_v = -inv_n * body.lambda * depth;
                }
            }
            let under = hs < b.h0;
            let (nn, nn_h, nn_g) = if under && fz != 0.0 {
                (fz + nc, fz_h + nc_h, fz_g)
            } else if under {
                (nc, fz_h + nc_h, fz_g)
            } else {
                (nc, nc_h, 0.0)
            };
            let nn_v = nc_v;
            let fh = fz_h + nc_h;
            let fv = nc_v;
            let xs = [wt, wt * xi, wt * xi * xi];
            for p in 0..3 {
                mo.fh[p] += xs[p] * fh;
                mo.fv[p] += xs[p] * fv;
            }
            for p in 0..2 {
                mo.fz[p] += xs[p] * (fz + nc);
                mo.fg[p] += xs[p] * fz_g;
            }
            mo.gas[0] += xs[0] * vz * fz_h;
            mo.gas[1] += xs[1] * vz * fz_h;
            mo.gas[2] += xs[0] * vz * fz_g;
            mo.gas[3] += xs[0] * fz;
            mo.gas[4] += xs[1] * fz;
            mo.con[0] += xs[0] * vz * nc_h;
            mo.con[1] += xs[1] * vz * nc_h;
            mo.con[2] += xs[0] * (nc + vz * nc_v);
            mo.con[3] += xs[1] * (nc + vz * nc_v);
            if friction_on && nn > 0.0 {
                let (f, pp, mm) = friction_derivatives(body.mu, nn, slip, body.v_eps);
                for p in 0..3 {
                    mo.pnh[p] += pp * (xs[p] * nn_h);
                    mo.pnv[p] += pp * (xs[p] * nn_v);
                    mo.mm[p] += mm * xs[p];
                }
                for p in 0..2 {
                    mo.png[p] += pp * (xs[p] * nn_g);
                    mo.f[p] += f * xs[p];
                }
                let alpha = slip.dot(&pp);
                mo.fr[0] += xs[0] * alpha * nn_h;
                mo.fr[1] += xs[1] * alpha * nn_h;
                mo.fr[2] += xs[0] * alpha * nn_v;
                mo.fr[3] += xs[1] * alpha * nn_v;
                mo.fr[4] += xs[0] * alpha * nn_g;
                let beta = mm * slip + f;
                mo.beta[0] += beta * xs[0];
                mo.beta[1] += beta * xs[1];
            }
        }
        // Assemble: normal forces.
        let comb = |c: [f64; 5]| -> G {
            g_h0 * c[0] + g_h1 * c[1] + g_w0 * c[2] + g_w1 * c[3] + g_gauge * c[4]
        };
        let g_sf = comb([mo.fh[0], mo.fh[1], mo.fv[0], mo.fv[1], mo.fg[0]]);
        let g_sfx = comb([mo.fh[1], mo.fh[2], mo.fv[1], mo.fv[2], mo.fg[1]]);
        let (sf, sfx) = (mo.fz[0], mo.fz[1]);
        lg.f[2] += g_sf;
        let mp = &mut lg.mass[i];
        mp.0.z += mo.fg[0] * gm;
        add_vertical_torque(torque, &mut lg.tau, &a, &g_a, sf, &g_sf);
        add_vertical_torque(torque, &mut lg.tau, &u, &g_u, sfx, &g_sfx);
        // Mass part of those torques: a × ẑ·∂ΣF/∂m + u × ẑ·∂ΣξF/∂m.
        let (dm0, dm1) = (mo.fg[0] * gm, mo.fg[1] * gm);
        mp.1 += Vector3::new(a.y * dm0 + u.y * dm1, -(a.x * dm0 + u.x * dm1), 0.0);
        // Friction.
        if friction_on {
            let comb2 = |c: [Vector2<f64>; 5], m0: &Matrix2<f64>, m1: &Matrix2<f64>| -> G2 {
                let (a, b) = (mat2(m0, &g_s0), mat2(m1, &g_s1));
                std::array::from_fn(|r| {
                    g_h0 * c[0][r]
                        + g_h1 * c[1][r]
                        + g_w0 * c[2][r]
                        + g_w1 * c[3][r]
                        + g_gauge * c[4][r]
                        + a[r]
                        + b[r]
                })
            };
            let g_f0 = comb2(
                [mo.pnh[0], mo.pnh[1], mo.pnv[0], mo.pnv[1], mo.png[0]],
                &mo.mm[0],
                &mo.mm[1],
            );
            let g_f1 = comb2(
                [mo.pnh[1], mo.pnh[2], mo.pnv[1], mo.pnv[2], mo.png[1]],
                &mo.mm[1],
                &mo.mm[2],
            );
            let (f0, f1) = (mo.f[0], mo.f[1]);
            lg.f[0] += g_f0[0];
            lg.f[1] += g_f0[1];
            *torque +=
                g0.cross(&Vector3::new(f0.x, f0.y, 0.0)) + g1.cross(&Vector3::new(f1.x, f1.y, 0.0));
            add_horizontal_torque(&mut lg.tau, &g0, &g_g0, &f0, &g_f0);
            add_horizontal_torque(&mut lg.tau, &g1, &g_g1, &f1, &g_f1);
            let (m0, m1) = (mo.png[0] * gm, mo.png[1] * gm);
            mp.0.x += m0.x;
            mp.0.y += m0.y;
            mp.1 +=
                g0.cross(&Vector3::new(m0.x, m0.y, 0.0)) + g1.cross(&Vector3::new(m1.x, m1.y, 0.0));
            lg.power[2] += g_h0 * mo.fr[0]
                + g_h1 * mo.fr[1]
                + g_w0 * mo.fr[2]
                + g_w1 * mo.fr[3]
                + g_gauge * mo.fr[4]
                + dot2(&g_s0, &mo.beta[0])
                + dot2(&g_s1, &mo.beta[1]);
            mp.2[2] += mo.fr[4] * gm;
        }
        lg.power[0] += g_h0 * mo.gas[0]
            + g_h1 * mo.gas[1]
            + g_gauge * mo.gas[2]
            + g_w0 * mo.gas[3]
            + g_w1 * mo.gas[4];
        mp.2[0] += mo.gas[2] * gm;
        lg.power[1] += g_h0 * mo.con[0] + g_h1 * mo.con[1] + g_w0 * mo.con[2] + g_w1 * mo.con[3];
        (g_vol, dv, dm)
    }

    /// The airframe points' contacts and their friction, into `lg` and `torque`.
    fn point_gradients(
        &self,
        body: &BodyModel,
        kin: &Kin,
        lg: &mut LoadGrad,
        torque: &mut Vector3<f64>,
    ) {
        let g_z = kin.g_z();
        for (_, r) in &body.points {
            let (d, g_d) = kin.rotate(r);
            let z = kin.pos_z + d.z;
            if z >= 0.0 {
                continue;
            }
            let depth = -z;
            let g_depth = -(g_z + g_d[2]);
            let (vp, g_vp) = kin.point_velocity(&d, &g_d);
            let vz = vp.z;
            let g_vz = g_vp[2];
            let raw = depth * (body.k - body.lambda * vz);
            if raw <= 0.0 {
                continue;
            }
            let nn = raw;
            let g_n = g_depth * (body.k - body.lambda * vz) - g_vz * (body.lambda * depth);
            lg.f[2] += g_n;
            add_vertical_torque(torque, &mut lg.tau, &d, &g_d, nn, &g_n);
            lg.power[1] += g_n * vz + g_vz * nn;
            if body.mu <= 0.0 {
                continue;
            }
            let gp = Vector3::new(d.x, d.y, -kin.pos_z);
            let mut g_gp = g_d;
            g_gp[2] = -g_z;
            let (sv, g_sv) = kin.point_velocity(&gp, &g_gp);
            let slip = sv.xy();
            let g_slip: G2 = [g_sv[0], g_sv[1]];
            let (f, pp, mm) = friction_derivatives(body.mu, nn, slip, body.v_eps);
            let (a, b) = (outer2(&pp, &g_n), mat2(&mm, &g_slip));
            let g_f: G2 = [a[0] + b[0], a[1] + b[1]];
            lg.f[0] += g_f[0];
            lg.f[1] += g_f[1];
            *torque += gp.cross(&Vector3::new(f.x, f.y, 0.0));
            add_horizontal_torque(&mut lg.tau, &gp, &g_gp, &f, &g_f);
            lg.power[2] += dot2(&g_f, &slip) + dot2(&g_slip, &f);
        }
    }

    /// The canopy's pull, into `lg` and `torque`.
    fn canopy_gradient(
        &self,
        body: &BodyModel,
        kin: &Kin,
        y: &[f64],
        lg: &mut LoadGrad,
        torque: &mut Vector3<f64>,
    ) {
        let Some(c) = &body.canopy else {
            return;
        };
        let phi = y[self.canopy_index()];
        if phi <= 0.0 {
            return;
        }
        let (d, g_d) = kin.rotate(&c.riser);
        let (vp3, g_vp3) = kin.point_velocity(&d, &g_d);
        let vp = vp3.xy();
        let g_vp: G2 = [g_vp3[0], g_vp3[1]];
        let rel = c.wind - vp;
        let speed = rel.norm();
        let f = rel * (c.k * phi * speed);
        // ∂f/∂rel = k·φ·(|u|·I + u·uᵀ/|u|).
        let df = if speed > 0.0 {
            (Matrix2::identity() * speed + rel * rel.transpose() / speed) * (c.k * phi)
        } else {
            Matrix2::zeros()
        };
        let dg = mat2(&df, &g_vp);
        let mut g_f: G2 = [-dg[0], -dg[1]];
        let dphi = rel * (c.k * speed);
        g_f[0][LPHI] += dphi.x;
        g_f[1][LPHI] += dphi.y;
        lg.f[0] += g_f[0];
        lg.f[1] += g_f[1];
        *torque += d.cross(&Vector3::new(f.x, f.y, 0.0));
        add_horizontal_torque(&mut lg.tau, &d, &g_d, &f, &g_f);
        lg.power[3] += dot2(&g_f, &vp) + dot2(&g_vp, &f);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;
    use crate::physics::rigid_body::attitude;
    use crate::solver::integrator::OdeSystem;

    /// Central differences of the right-hand side over the stiff states, column-major.
    fn differences(m: &Model, y: &[f64]) -> Vec<f64> {
        let n = m.dim();
        let nc = m.stiff_dim();
        let mut jac = vec![0.0; n * nc];
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..nc {
            let d = 1e-6 * y[j].abs().max(1e-3);
            let mut yp = y.to_vec();
            yp[j] += d;
            m.rhs(0.0, &yp, &mut fp);
            yp[j] = y[j] - d;
            m.rhs(0.0, &yp, &mut fm);
            for i in 0..n {
                jac[j * n + i] = (fp[i] - fm[i]) / (2.0 * d);
            }
        }
        jac
    }

    /// States of a preset's model: heights from touch-down to flattened bags, tilts that put
    /// strips flat and airframe points into the ground, slides, rates, part-vented bags, and
    /// slack ones.
    fn states(m: &Model) -> Vec<Vec<f64>> {
        let y0 = m.initial_state();
        let e = m.body_index();
        let mut out = Vec::new();
        for (h, vz, vx, vy, pitch, roll, wx, wy, wz, fill) in [
            (0.9, -11.0, 4.0, 0.5, 5.0, 0.0, 0.1, -0.3, 0.05, 1.0),
            (0.5, -6.0, 3.0, -1.0, 3.0, 4.0, -0.4, 0.6, 0.1, 0.7),
            (0.2, -2.0, 0.4, 2.0, -2.0, 6.0, 0.8, 0.2, -0.2, 0.4),
            (0.02, -0.5, 1.5, 0.3, 4.0, -3.0, 0.2, -0.5, 0.3, 0.3),
            (0.0, -0.2, 0.01, -0.02, 8.0, 1.0, 0.0, 0.3, 0.0, 0.3),
            (-0.05, 0.1, 0.2, 0.0, -12.0, 9.0, 0.5, -0.5, 0.2, 0.2),
            // Level: the two-point rule (bags pressed in, flat with a pitch rate, at rest).
            (0.5, -6.0, 2.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.8),
            (0.005, -0.3, 1.0, -0.2, 0.0, 0.0, 0.0, 0.4, 0.0, 0.3),
            (0.005, -0.1, 0.0, 0.0, 0.0, 0.0, 0.3, 0.0, 0.0, 0.3),
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3),
            // Slack bags (their gas fills less than the envelope at ambient), tilted and level.
            (0.8, 1.0, 2.0, 0.5, 4.0, -3.0, 0.3, -0.4, 0.1, 0.3),
            (0.8, -1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5),
        ] {
            let mut y = y0.clone();
            y[H] = h;
            y[V] = vz;
            y[e] = vx;
            y[e + 1] = vy;
            let q = attitude(f64::to_radians(pitch), f64::to_radians(roll), 0.3);
            // Off the unit sphere, as integration leaves it.
            let s = 1.0 + 1e-7;
            y[e + 2..e + 6].copy_from_slice(&[q.w * s, q.i * s, q.j * s, q.k * s]);
            y[e + 6] = wx;
            y[e + 7] = wy;
            y[e + 8] = wz;
            for i in 0..m.bags.len() {
                y[m.mass_index(i)] *= fill;
            }
            out.push(y);
        }
        out
    }

    /// Every entry of the closed form equals central differences of the right-hand side, to
    /// 1e-5 of the larger of the entry and its row's largest, on the rigid-body presets (with
    /// all vents open, so the vent laws count), with bags taut and slack.
    #[test]
    fn the_closed_form_jacobian_equals_differences() {
        for name in crate::document::presets::RIGID_BODY_PRESETS {
            let d = preset(name).unwrap().unwrap();
            let mut m = Model::new(&d);
            m.open.iter_mut().for_each(|o| *o = true);
            let n = m.dim();
            let nc = m.stiff_dim();
            let slack = states(&m)
                .iter()
                .filter(|y| (0..m.bags.len()).any(|i| m.gauge(i, y) == 0.0))
                .count();
            assert!(slack >= 2, "{name}: {slack} states with a slack bag");
            for (k, y) in states(&m).iter().enumerate() {
                let mut jac = vec![f64::NAN; n * nc];
                let steps: Vec<f64> = y[..nc].iter().map(|v| 1.5e-8 * v.abs().max(1e-3)).collect();
                assert!(m.body_jacobian(y, &steps, &mut jac));
                let fd = differences(&m, y);
                for i in 0..n {
                    let scale = (0..nc).map(|j| fd[j * n + i].abs()).fold(0.0, f64::max);
                    for j in 0..nc {
                        let (a, b) = (jac[j * n + i], fd[j * n + i]);
                        assert!(
                            (a - b).abs() <= 1e-5 * b.abs().max(scale) + 1e-9,
                            "{name} state {k}: ∂f{i}/∂y{j} = {a:e}, differences {b:e}"
                        );
                    }
                }
            }
        }
    }

    /// Designs the closed form does not cover say so: the vertical model.
    #[test]
    fn the_vertical_model_keeps_differences() {
        let d = preset("tl-stream.ron").unwrap().unwrap();
        let m = Model::new(&d);
        let mut jac = vec![0.0; m.dim() * m.stiff_dim()];
        let steps = vec![1e-8; m.stiff_dim()];
        assert!(!m.body_jacobian(&m.initial_state(), &steps, &mut jac));
    }
}
