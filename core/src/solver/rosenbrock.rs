//! A stiffly accurate, L-stable Rosenbrock method of order 3(2): RODAS3.
//!
//! Coefficients: Sandu, Verwer, Blom, Spee, Carmichael & Potra (1997), *Benchmarking stiff ODE
//! solvers for atmospheric chemistry problems II: Rosenbrock solvers*, Atmos. Environ. 31,
//! as implemented in KPP's `Rosenbrock` integrator (`Rodas3`: 4 stages, 3 new function
//! evaluations, `γ = 1/2`). Form (Hairer & Wanner, *Solving ODEs II*, §IV.7, eq. 7.4'):
//! `(I/(h·γ) − J)·K_i = f(t + α_i·h, y + Σ a_ij·K_j) + Σ (c_ij/h)·K_j`,
//! `y_new = y + Σ m_i·K_i`, error estimate `Σ e_i·K_i`. The form is that of an autonomous
//! system: the `∂f/∂t` term of the non-autonomous one is left out, and the models here do not
//! depend on `t` (a system that does should carry time as a state).
//!
//! The Jacobian `J` is the system's own ([`OdeSystem::jacobian`]) or else taken by forward
//! differences, over the system's leading [`OdeSystem::stiff_dim`] states only; the
//! remaining quadrature states enter the linear
//! system as a block-triangular part (their columns of `J` are zero), so the LU factorisation
//! stays the size of the physical core (2 + number of bags). Dense output is the cubic Hermite
//! interpolant through both step ends and their derivatives, which is third-order like the
//! method, and is stored in the same form as the Dormand–Prince dense output.

use crate::solver::integrator::{DenseStep, IntegratorError, OdeSystem};

/// `γ`, the diagonal coefficient.
const GAMMA: f64 = 0.5;
/// `a_ij` (row i, column j), lower triangle.
const A: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [0.0, 0.0, 0.0],
    [2.0, 0.0, 0.0],
    [2.0, 0.0, 1.0],
];
/// `c_ij`, lower triangle.
const C: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [4.0, 0.0, 0.0],
    [1.0, -1.0, 0.0],
    [1.0, -1.0, -8.0 / 3.0],
];
/// Whether stage i evaluates `f` anew (stage 2 reuses stage 1's).
const NEW_F: [bool; 4] = [true, false, true, true];
/// `α_i`: stage times as fractions of the step.
const ALPHA: [f64; 4] = [0.0, 0.0, 1.0, 1.0];
/// `m_i`: solution weights.
const M: [f64; 4] = [2.0, 0.0, 1.0, 1.0];
/// `e_i`: error weights.
const E: [f64; 4] = [0.0, 0.0, 0.0, 1.0];
/// Order of the error estimate plus one, for step control.
const ELO: f64 = 3.0;
/// Matrix–vector products in [`Rodas3::spectral_radius`].
pub const POWER_ITERATIONS: usize = 12;
/// Largest core block [`Rodas3::spectral_radius`] estimates (larger: infinite, never explicit).
const MAX_POWER_DIM: usize = 64;

/// RODAS3 state: current point, step size, scratch and statistics.
#[derive(Clone, Debug, Default)]
pub struct Rodas3 {
    /// Current time (s).
    pub t: f64,
    /// Current state.
    pub y: Vec<f64>,
    /// Relative tolerance (–).
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: Vec<f64>,
    /// Largest allowed step (s).
    pub h_max: f64,
    /// Smallest allowed step (s).
    pub h_min: f64,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations (Jacobian columns included).
    pub evals: usize,
    /// Dense output of the last accepted step (cubic Hermite).
    pub dense: DenseStep,
    h: f64,
    f0: Vec<f64>,
    f0_valid: bool,
    k: [Vec<f64>; 4],
    fcn: Vec<f64>,
    ytmp: Vec<f64>,
    y_new: Vec<f64>,
    /// Jacobian columns of the core states, column-major `n × nc`.
    jac: Vec<f64>,
    /// Core size `nc`.
    nc: usize,
    /// `W = I/(h·γ) − J_cc`, LU-factorised in place (row-major `nc × nc`), and its pivots.
    lu: Vec<f64>,
    piv: Vec<usize>,
    /// Forward-difference step per core state (state units).
    deltas: Vec<f64>,
}

/// In-place LU factorisation with partial pivoting of the row-major `n × n` matrix `a`
/// (Golub & Van Loan, *Matrix Computations*, Alg. 3.4.1). Returns false when singular.
///
/// Hand-written because the core block is tiny (2 + bags) and is factorised every step:
/// nalgebra's `DMatrix::lu` would allocate each time.
fn lu_factor(a: &mut [f64], piv: &mut [usize], n: usize) -> bool {
    let a = &mut a[..n * n];
    for k in 0..n {
        // The largest |a_ik|, i ≥ k; the last of equals, as `Iterator::max_by` picks.
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for (i, row) in a.chunks_exact(n).enumerate().skip(k + 1) {
            let v = row[k].abs();
            if v.total_cmp(&best).is_ge() {
                best = v;
                p = i;
            }
        }
        piv[k] = p;
        let d = a[p * n + k];
        if d == 0.0 || !d.is_finite() {
            return false;
        }
        if p != k {
            let (top, bottom) = a.split_at_mut(p * n);
            top[k * n..(k + 1) * n].swap_with_slice(&mut bottom[..n]);
        }
        let (top, bottom) = a.split_at_mut((k + 1) * n);
        let pivot_row = &top[k * n + k + 1..(k + 1) * n];
        for row in bottom.chunks_exact_mut(n) {
            let f = row[k] / d;
            row[k] = f;
            for (x, &y) in row[k + 1..].iter_mut().zip(pivot_row) {
                *x -= f * y;
            }
        }
    }
    true
}

/// Solves `A·x = b` in place from [`lu_factor`]'s output.
fn lu_solve(a: &[f64], piv: &[usize], n: usize, b: &mut [f64]) {
    let (a, b) = (&a[..n * n], &mut b[..n]);
    for k in 0..n {
        b.swap(k, piv[k]);
    }
    for i in 1..n {
        let row = &a[i * n..i * n + i];
        let mut s = b[i];
        for (&aij, &bj) in row.iter().zip(&b[..i]) {
            s -= aij * bj;
        }
        b[i] = s;
    }
    for i in (0..n).rev() {
        let row = &a[i * n..(i + 1) * n];
        let mut s = b[i];
        for (&aij, &bj) in row[i + 1..].iter().zip(&b[i + 1..]) {
            s -= aij * bj;
        }
        b[i] = s / row[i];
    }
}

impl Rodas3 {
    /// A new integrator at `(t0, y0)` with first step `h0` (s).
    pub fn new(
        sys: &impl OdeSystem,
        t0: f64,
        y0: &[f64],
        rtol: f64,
        atol: Vec<f64>,
        h0: f64,
        h_max: f64,
    ) -> Self {
        let mut s = Self::default();
        s.reset(sys, t0, y0, rtol, &atol, h0, h_max);
        s
    }

    /// Starts afresh at `(t0, y0)`, as [`Self::new`] does, reusing the buffers: no allocation
    /// once they have the size of `y0`.
    #[allow(clippy::too_many_arguments)]
    pub fn reset(
        &mut self,
        sys: &impl OdeSystem,
        t0: f64,
        y0: &[f64],
        rtol: f64,
        atol: &[f64],
        h0: f64,
        h_max: f64,
    ) {
        let n = y0.len();
        let nc = sys.stiff_dim().min(n);
        let fill = |v: &mut Vec<f64>, len: usize| {
            v.clear();
            v.resize(len, 0.0);
        };
        self.t = t0;
        self.y.clear();
        self.y.extend_from_slice(y0);
        self.rtol = rtol;
        self.atol.clear();
        self.atol.extend_from_slice(atol);
        self.h_max = h_max;
        self.h_min = 1e-14 * h0.max(1e-3);
        self.steps = 0;
        self.rejected = 0;
        self.evals = 0;
        self.h = h0.min(h_max);
        fill(&mut self.f0, n);
        self.f0_valid = false;
        for k in &mut self.k {
            fill(k, n);
        }
        fill(&mut self.fcn, n);
        fill(&mut self.ytmp, n);
        fill(&mut self.y_new, n);
        fill(&mut self.jac, n * nc);
        self.nc = nc;
        fill(&mut self.lu, nc * nc);
        self.piv.clear();
        self.piv.resize(nc, 0);
        fill(&mut self.deltas, nc);
        self.dense.set_hermite(t0, 0.0, y0, y0, &self.f0, &self.f0);
    }

    /// The step size the next step will try (s).
    pub fn next_step(&self) -> f64 {
        self.h
    }

    /// An estimate of the spectral radius of the core Jacobian `J_cc` of the last step
    /// (1/s), for deciding whether an explicit method would be held by stability (Petzold's
    /// LSODA switches between methods on such an estimate; Petzold 1983, *SIAM J. Sci. Stat.
    /// Comput.* 4(1)). Power iteration in the error norm's scaled variables
    /// `x_i = y_i/sk_i`, `sk_i = atol_i + rtol·|y_i|` (the eigenvalues do not depend on the
    /// scaling; the iteration's start does): [`POWER_ITERATIONS`] products from the all-ones
    /// vector, the growth rate taken as the geometric mean of the last half, which also
    /// converges for a dominant complex pair. Zero before the first step.
    pub fn spectral_radius(&self) -> f64 {
        let (n, nc) = (self.y.len(), self.nc);
        if nc == 0 || self.steps == 0 {
            return 0.0;
        }
        if nc > MAX_POWER_DIM {
            return f64::INFINITY;
        }
        let mut sk = [1.0f64; MAX_POWER_DIM];
        for (s, (&a, &y)) in sk.iter_mut().zip(self.atol.iter().zip(&self.y)).take(nc) {
            *s = a + self.rtol * y.abs();
        }
        // x is a unit vector after the first product, so each later product's norm is the
        // growth factor of that iteration.
        let mut x = [1.0f64; MAX_POWER_DIM];
        let mut z = [0.0f64; MAX_POWER_DIM];
        let mut log_growth = 0.0;
        for it in 0..POWER_ITERATIONS {
            // z = D⁻¹·J·D·x, column by column.
            z[..nc].fill(0.0);
            for j in 0..nc {
                let xj = x[j] * sk[j];
                if xj != 0.0 {
                    for (zi, &jv) in z[..nc].iter_mut().zip(&self.jac[j * n..j * n + nc]) {
                        *zi += jv * xj;
                    }
                }
            }
            let mut norm = 0.0;
            for i in 0..nc {
                z[i] /= sk[i];
                norm += z[i] * z[i];
            }
            let norm = norm.sqrt();
            if !(norm > 0.0 && norm.is_finite()) {
                return if norm == 0.0 { 0.0 } else { f64::INFINITY };
            }
            if it >= POWER_ITERATIONS / 2 {
                log_growth += norm.ln();
            }
            for i in 0..nc {
                x[i] = z[i] / norm;
            }
        }
        (log_growth / (POWER_ITERATIONS - POWER_ITERATIONS / 2) as f64).exp()
    }

    /// Sets the state after an event cut the last step at `(t, y)`.
    pub fn restart(&mut self, t: f64, y: &[f64]) {
        self.t = t;
        self.y.copy_from_slice(y);
        self.f0_valid = false;
    }

    /// Jacobian columns of the core states at `(t, y)`: the system's own
    /// ([`OdeSystem::jacobian`]) where it has them, zero for states that never change
    /// ([`OdeSystem::is_constant`]), forward differences for the rest, `f0 = f(t, y)`.
    fn jacobian(&mut self, sys: &impl OdeSystem) {
        let n = self.y.len();
        let nc = self.nc;
        for j in 0..nc {
            let scale = self.atol[j] / self.rtol.max(1e-300);
            self.deltas[j] = (f64::EPSILON.sqrt() * self.y[j].abs().max(scale)).max(1e-300);
        }
        let own = sys.jacobian(self.t, &self.y, &self.deltas, &mut self.jac);
        self.ytmp.copy_from_slice(&self.y);
        for j in (0..nc).filter(|j| !own.contains(j)) {
            let col = &mut self.jac[j * n..(j + 1) * n];
            if sys.is_constant(j) {
                col.fill(0.0);
                continue;
            }
            let yj = self.y[j];
            let delta = self.deltas[j];
            // Perturb one state at a time, restoring it after.
            self.ytmp[j] = yj + delta;
            sys.rhs(self.t, &self.ytmp, &mut self.fcn);
            self.ytmp[j] = yj;
            let col = &mut self.jac[j * n..(j + 1) * n];
            for i in 0..n {
                col[i] = (self.fcn[i] - self.f0[i]) / delta;
            }
            self.evals += 1;
        }
    }

    /// Takes one accepted step, ending no later than `t_end` (s).
    pub fn step(&mut self, sys: &impl OdeSystem, t_end: f64) -> Result<(), IntegratorError> {
        let n = self.y.len();
        let nc = self.nc;
        if !self.f0_valid {
            sys.rhs(self.t, &self.y, &mut self.f0);
            self.evals += 1;
            self.f0_valid = true;
        }
        self.jacobian(sys);
        loop {
            let mut h = self.h.min(self.h_max);
            let mut last = false;
            if self.t + h >= t_end {
                h = t_end - self.t;
                last = true;
            }
            if h < self.h_min || !h.is_finite() {
                return Err(IntegratorError::StepSizeTooSmall { t: self.t, h });
            }
            // W = I/(h·γ) − J_cc, factorised once per try.
            let ghinv = 1.0 / (h * GAMMA);
            for (i, row) in self.lu[..nc * nc].chunks_exact_mut(nc).enumerate() {
                for (x, &jv) in row.iter_mut().zip(self.jac[i..].iter().step_by(n)) {
                    *x = -jv;
                }
                row[i] += ghinv;
            }
            let ok = lu_factor(&mut self.lu, &mut self.piv, nc);
            for s in 0..4 {
                if !ok {
                    break;
                }
                if NEW_F[s] && s > 0 {
                    self.ytmp.copy_from_slice(&self.y);
                    for (j, kj) in self.k[..s].iter().enumerate() {
                        let a = A[s][j];
                        if a != 0.0 {
                            for (t, &kv) in self.ytmp[..n].iter_mut().zip(&kj[..n]) {
                                *t += a * kv;
                            }
                        }
                    }
                    sys.rhs(self.t + ALPHA[s] * h, &self.ytmp, &mut self.fcn);
                    self.evals += 1;
                } else if s == 0 {
                    self.fcn.copy_from_slice(&self.f0);
                }
                // Right-hand side of stage s.
                let (done, rest) = self.k.split_at_mut(s);
                let ks = &mut rest[0];
                ks.copy_from_slice(&self.fcn);
                for (j, kj) in done.iter().enumerate() {
                    let c = C[s][j] / h;
                    if c != 0.0 {
                        for (x, &kv) in ks[..n].iter_mut().zip(&kj[..n]) {
                            *x += c * kv;
                        }
                    }
                }
                // Solve the block-triangular system: core block by LU, then quadratures.
                lu_solve(&self.lu, &self.piv, nc, &mut ks[..nc]);
                let hg = 1.0 / ghinv;
                let (core, quad) = ks[..n].split_at_mut(nc);
                for (i, q) in (nc..n).zip(quad.iter_mut()) {
                    let mut acc = *q;
                    for (&jv, &kc) in self.jac[i..].iter().step_by(n).zip(core.iter()) {
                        acc += jv * kc;
                    }
                    *q = acc * hg;
                }
            }
            let mut err = f64::INFINITY;
            if ok {
                let [k1, k2, k3, k4] = &self.k;
                let (k1, k2, k3, k4) = (&k1[..n], &k2[..n], &k3[..n], &k4[..n]);
                let (y, y_new, atol) = (&self.y[..n], &mut self.y_new[..n], &self.atol[..n]);
                let mut acc = 0.0;
                for i in 0..n {
                    let yn = y[i] + M[0] * k1[i] + M[1] * k2[i] + M[2] * k3[i] + M[3] * k4[i];
                    y_new[i] = yn;
                    let e = E[0] * k1[i] + E[1] * k2[i] + E[2] * k3[i] + E[3] * k4[i];
                    let sk = atol[i] + self.rtol * y[i].abs().max(yn.abs());
                    acc += (e / sk) * (e / sk);
                }
                err = (acc / sys.norm_dim() as f64).sqrt();
            }
            if !err.is_finite() {
                self.rejected += 1;
                self.h = h * 0.2;
                if self.h < self.h_min {
                    return Err(IntegratorError::NonFinite { t: self.t });
                }
                continue;
            }
            let fac = (0.9 * err.powf(-1.0 / ELO)).clamp(0.2, 6.0);
            if err <= 1.0 {
                // f at the new point: the Hermite end slope and the next step's first stage.
                sys.rhs(self.t + h, &self.y_new, &mut self.fcn);
                self.evals += 1;
                self.dense
                    .set_hermite(self.t, h, &self.y, &self.y_new, &self.f0, &self.fcn);
                std::mem::swap(&mut self.y, &mut self.y_new);
                std::mem::swap(&mut self.f0, &mut self.fcn);
                self.t = if last { t_end } else { self.t + h };
                self.steps += 1;
                let h_next = h * fac;
                self.h = if last { self.h.max(h_next) } else { h_next };
                return Ok(());
            }
            self.rejected += 1;
            self.h = h * fac.min(1.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Prothero–Robinson: `y' = λ·(y − sin t) + cos t`, exact `y = sin t`, very stiff.
    struct Pr(f64);
    impl OdeSystem for Pr {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = self.0 * (y[0] - t.sin()) + t.cos();
        }
    }

    /// Linear oscillator with a quadrature: `x'' = −x`, `q' = x²`.
    struct Osc;
    impl OdeSystem for Osc {
        fn dim(&self) -> usize {
            3
        }
        fn stiff_dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -y[0];
            dy[2] = y[0] * y[0];
        }
    }

    /// `x'' + 2ζω·x' + ω²·x = 0` with a fast decoupled relaxation `z' = −κ·z`: eigenvalues
    /// `−ζω ± iω√(1−ζ²)` (modulus ω) and `−κ`.
    struct Modes {
        omega: f64,
        zeta: f64,
        kappa: f64,
    }
    impl OdeSystem for Modes {
        fn dim(&self) -> usize {
            3
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            let Self { omega, zeta, kappa } = *self;
            dy[0] = y[1];
            dy[1] = -omega * omega * y[0] - 2.0 * zeta * omega * y[1];
            dy[2] = -kappa * y[2];
        }
    }

    #[test]
    fn spectral_radius_finds_the_largest_eigenvalue_modulus() {
        // A dominant real eigenvalue, a dominant lightly damped complex pair, and a pair with
        // states scaled very differently (x in mm against its rate).
        for (omega, zeta, kappa, expect) in [
            (10.0, 0.1, 1e4, 1e4),
            (300.0, 0.05, 20.0, 300.0),
            (80.0, 0.3, 1.0, 80.0),
        ] {
            let sys = Modes { omega, zeta, kappa };
            let y0 = [1e-3, 0.0, 1.0];
            let mut s = Rodas3::new(&sys, 0.0, &y0, 1e-6, vec![1e-9, 1e-6, 1e-6], 1e-4, 1.0);
            assert_eq!(
                s.spectral_radius(),
                0.0,
                "no Jacobian before the first step"
            );
            s.step(&sys, 1.0).unwrap();
            let rho = s.spectral_radius();
            assert!(
                (rho / expect - 1.0).abs() < 0.15,
                "ω {omega}, ζ {zeta}, κ {kappa}: ρ {rho}, expected {expect}"
            );
        }
    }

    #[test]
    fn solves_a_very_stiff_problem_in_few_steps() {
        let sys = Pr(-1e6);
        let mut s = Rodas3::new(&sys, 0.0, &[0.0], 1e-6, vec![1e-6], 1e-3, 1.0);
        while s.t < 2.0 {
            s.step(&sys, 2.0).unwrap();
        }
        assert!((s.y[0] - 2f64.sin()).abs() < 1e-5, "{}", s.y[0]);
        assert!(s.steps < 200, "{} steps", s.steps);
    }

    #[test]
    fn third_order_on_a_smooth_problem_with_quadrature() {
        // Fixed steps: error must fall ~8× per halving.
        let err = |h: f64| {
            let mut s = Rodas3::new(&Osc, 0.0, &[1.0, 0.0, 0.0], 1e6, vec![1.0; 3], h, h);
            while s.t < 1.0 - 1e-12 {
                s.step(&Osc, 1.0).unwrap();
            }
            // q(1) = ∫cos² = 1/2 + sin 2/4.
            let q = 0.5 + 2f64.sin() / 4.0;
            (s.y[0] - 1f64.cos()).abs().max((s.y[2] - q).abs())
        };
        let (e1, e2) = (err(0.02), err(0.01));
        let order = (e1 / e2).log2();
        assert!(order > 2.7 && order < 3.5, "order {order} ({e1:e}, {e2:e})");
    }
}
