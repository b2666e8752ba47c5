//! An adaptive, error-controlled Dormand–Prince 5(4) integrator with dense output.
//!
//! Tableau, error estimate, PI step control and the 4th-order continuous extension follow
//! Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I* (2nd ed., 1993),
//! §II.4–II.6 and their code `DOPRI5`. The integrator takes one accepted step at a time so the
//! caller (the simulation) can look for events inside the step with [`Dopri5::dense`] and cut
//! the step there with [`Dopri5::restart`]. Everything is deterministic: no threads, no clocks.

use thiserror::Error;

/// A first-order ODE system `y' = f(t, y)`.
pub trait OdeSystem {
    /// Number of state variables.
    fn dim(&self) -> usize;
    /// Writes `f(t, y)` into `dy`.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
    /// Number of leading states that the right-hand side depends on; the states after them
    /// are quadratures (their derivatives never depend on them), so a stiff solver need only
    /// linearise the leading block. Default: all of them.
    fn stiff_dim(&self) -> usize {
        self.dim()
    }
    /// The count the error norm divides by, `‖e‖ = √(Σ (e_i/sk_i)² / norm_dim)`. Default:
    /// all the states. A model that appends states which stay at rest in a special case (the
    /// rigid-body landing's attitude states in a level landing) may return the count without
    /// them, so that in that case it takes exactly the steps of the model without them.
    fn norm_dim(&self) -> usize {
        self.dim()
    }
    /// States left out of the first-step estimate (Hairer's `HINIT` weighs the sizes of `y0`
    /// and `f(y0)`): the rigid-body landing's attitude states, whose size (a unit
    /// quaternion) says nothing about the step the impact needs. Default: none.
    fn first_step_skip(&self) -> std::ops::Range<usize> {
        0..0
    }
    /// Writes columns of the Jacobian `∂f/∂y` at `(t, y)` over the leading
    /// [`Self::stiff_dim`] states into `jac` (column-major `dim × stiff_dim`, column `j` is
    /// `∂f/∂y_j`) and returns the range of columns it wrote; a stiff solver takes forward
    /// differences for the others. `steps[j]` is the forward-difference step the solver takes
    /// for state `j` (state units), for a system that differences some of its laws itself.
    /// Default: none.
    fn jacobian(
        &self,
        _t: f64,
        _y: &[f64],
        _steps: &[f64],
        _jac: &mut [f64],
    ) -> std::ops::Range<usize> {
        0..0
    }
    /// Whether core state `j` never changes (its derivative is zero whatever the state): a
    /// stiff solver then zeroes its Jacobian column, which only ever multiplies its increment,
    /// zero, so that no pivot of the linear solves swaps its row out and the state stays bit
    /// for bit. Default: none.
    fn is_constant(&self, _j: usize) -> bool {
        false
    }
}

/// Why the integrator could not go on.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum IntegratorError {
    /// The step size fell below the smallest allowed at time `t` (s).
    #[error(
        "step size {h:e} s fell below the minimum at t = {t:.6} s (the problem is too stiff or singular there)"
    )]
    StepSizeTooSmall {
        /// Time (s).
        t: f64,
        /// The rejected step size (s).
        h: f64,
    },
    /// The right-hand side returned NaN or infinity at time `t` (s).
    #[error("the model produced a non-finite value at t = {t:.6} s")]
    NonFinite {
        /// Time (s).
        t: f64,
    },
}

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Step-control constants of Hairer's `DOPRI5`.
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
const BETA: f64 = 0.04;

/// The 4th-order continuous extension of one step, valid on `[t0, t0 + h]`.
#[derive(Clone, Debug, Default)]
pub struct DenseStep {
    /// Start of the step (s).
    pub t0: f64,
    /// Step size (s).
    pub h: f64,
    r: [Vec<f64>; 5],
}

impl DenseStep {
    /// Writes the interpolated state at `t` (clamped to the step) into `out`.
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        let th = if self.h > 0.0 {
            ((t - self.t0) / self.h).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let th1 = 1.0 - th;
        let n = out.len();
        let [r1, r2, r3, r4, r5] = &self.r;
        let (r1, r2, r3, r4, r5) = (&r1[..n], &r2[..n], &r3[..n], &r4[..n], &r5[..n]);
        for i in 0..n {
            out[i] = r1[i] + th * (r2[i] + th1 * (r3[i] + th * (r4[i] + th1 * r5[i])));
        }
    }

    /// Sets this step to the cubic Hermite interpolant of a step of size `h` from `(t0, y0)`
    /// with slope `f0` to `y1` with slope `f1` (the Dormand–Prince form without its quartic
    /// correction), reusing its buffers.
    pub fn set_hermite(&mut self, t0: f64, h: f64, y0: &[f64], y1: &[f64], f0: &[f64], f1: &[f64]) {
        let n = y0.len();
        for r in &mut self.r {
            r.resize(n, 0.0);
        }
        let [r1, r2, r3, r4, r5] = &mut self.r;
        let (y1, f0, f1) = (&y1[..n], &f0[..n], &f1[..n]);
        for i in 0..n {
            let dy = y1[i] - y0[i];
            let b = h * f0[i] - dy;
            r1[i] = y0[i];
            r2[i] = dy;
            r3[i] = b;
            r4[i] = dy - h * f1[i] - b;
            r5[i] = 0.0;
        }
        self.t0 = t0;
        self.h = h;
    }

    /// The cubic Hermite interpolant of [`Self::set_hermite`], newly allocated.
    pub fn hermite(t0: f64, h: f64, y0: &[f64], y1: &[f64], f0: &[f64], f1: &[f64]) -> Self {
        let mut d = Self::default();
        d.set_hermite(t0, h, y0, y1, f0, f1);
        d
    }

    /// Copies `other` into this step, reusing its buffers.
    pub fn copy_from(&mut self, other: &DenseStep) {
        self.t0 = other.t0;
        self.h = other.h;
        for (a, b) in self.r.iter_mut().zip(&other.r) {
            a.clear();
            a.extend_from_slice(b);
        }
    }
}

/// Dormand–Prince 5(4) state: current point, step size, stages and statistics.
#[derive(Clone, Debug, Default)]
pub struct Dopri5 {
    /// Current time (s).
    pub t: f64,
    /// Current state.
    pub y: Vec<f64>,
    /// Relative tolerance (–).
    pub rtol: f64,
    /// Absolute tolerance per component (state units).
    pub atol: Vec<f64>,
    /// Smallest allowed step (s).
    pub h_min: f64,
    /// Largest allowed step (s).
    pub h_max: f64,
    /// Accepted steps so far.
    pub steps: usize,
    /// Rejected steps so far.
    pub rejected: usize,
    /// Right-hand-side evaluations so far.
    pub evals: usize,
    h: f64,
    /// `fac_old^β` of the PI controller, `fac_old = max(err_prev, 1e-4)` (–).
    fac_old_beta: f64,
    fsal: bool,
    /// Accepted steps whose stability estimate `h·|λ|` exceeded 3, since the last run of six
    /// that did not.
    pub stiff_steps: usize,
    calm_steps: usize,
    k: [Vec<f64>; 7],
    y_new: Vec<f64>,
    tmp: Vec<f64>,
    /// Dense output of the last accepted step.
    pub dense: DenseStep,
}

/// `x^e` for `x > 0` as `exp(e·ln x)`, given `ln x` (–): the step controller needs two powers
/// of the same error norm, so it takes one logarithm for both.
#[inline]
fn pow_ln(ln_x: f64, e: f64) -> f64 {
    (e * ln_x).exp()
}

impl Dopri5 {
    /// A new integrator at `(t0, y0)`. `h0 = None` picks the first step with Hairer's
    /// `HINIT` heuristic.
    pub fn new(
        sys: &impl OdeSystem,
        t0: f64,
        y0: &[f64],
        rtol: f64,
        atol: Vec<f64>,
        h0: Option<f64>,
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
        h0: Option<f64>,
        h_max: f64,
    ) {
        let n = y0.len();
        self.t = t0;
        self.y.clear();
        self.y.extend_from_slice(y0);
        self.rtol = rtol;
        self.atol.clear();
        self.atol.extend_from_slice(atol);
        self.h_min = 0.0;
        self.h_max = h_max;
        self.steps = 0;
        self.rejected = 0;
        self.evals = 0;
        self.h = 0.0;
        // fac_old = 1e-4 at the start, as in DOPRI5.
        self.fac_old_beta = 1e-4f64.powf(BETA);
        self.fsal = false;
        self.stiff_steps = 0;
        self.calm_steps = 0;
        for k in &mut self.k {
            k.clear();
            k.resize(n, 0.0);
        }
        for v in [&mut self.y_new, &mut self.tmp] {
            v.clear();
            v.resize(n, 0.0);
        }
        self.dense.t0 = t0;
        self.dense.h = 0.0;
        for (i, r) in self.dense.r.iter_mut().enumerate() {
            r.clear();
            if i == 0 {
                r.extend_from_slice(y0);
            } else {
                r.resize(n, 0.0);
            }
        }
        self.h = match h0 {
            Some(h) if h > 0.0 => h.min(h_max),
            _ => self.initial_step(sys),
        };
        self.h_min = 1e-14 * self.h.max(1e-3);
    }

    /// The step size the next step will try (s).
    pub fn next_step(&self) -> f64 {
        self.h
    }

    /// Hairer's `HINIT`: a first step from the sizes of `y0`, `f(y0)` and `f'` (s).
    fn initial_step(&mut self, sys: &impl OdeSystem) -> f64 {
        let n = self.y.len();
        let nn = sys.norm_dim();
        let [k1, k2, ..] = &mut self.k;
        sys.rhs(self.t, &self.y, k1);
        self.evals += 1;
        let sk = |i: usize, y: &[f64]| self.atol[i] + self.rtol * y[i].abs();
        let skip = sys.first_step_skip();
        let norm = |v: &dyn Fn(usize) -> f64, y: &[f64]| {
            ((0..n)
                .filter(|i| !skip.contains(i))
                .map(|i| (v(i) / sk(i, y)).powi(2))
                .sum::<f64>()
                / nn as f64)
                .sqrt()
        };
        let d0 = norm(&|i| self.y[i], &self.y);
        let d1 = norm(&|i| k1[i], &self.y);
        let mut h0 = if d0 < 1e-10 || d1 < 1e-10 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h0 = h0.min(self.h_max);
        for i in 0..n {
            self.tmp[i] = self.y[i] + h0 * k1[i];
        }
        sys.rhs(self.t + h0, &self.tmp, k2);
        self.evals += 1;
        let d2 = norm(&|i| k2[i] - k1[i], &self.y) / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(0.2)
        };
        self.fsal = true;
        (100.0 * h0).min(h1).min(self.h_max)
    }

    /// Sets the state after an event cut the last step at `(t, y)`; the next step starts there
    /// with a fresh first stage.
    pub fn restart(&mut self, t: f64, y: &[f64]) {
        self.t = t;
        self.y.copy_from_slice(y);
        self.fsal = false;
    }

    /// Takes one accepted step, ending no later than `t_end` (s). Rejected tries are repeated
    /// with a smaller step. On return [`Self::dense`] covers the step just taken.
    pub fn step(&mut self, sys: &impl OdeSystem, t_end: f64) -> Result<(), IntegratorError> {
        let n = self.y.len();
        if !self.fsal {
            sys.rhs(self.t, &self.y, &mut self.k[0]);
            self.evals += 1;
            self.fsal = true;
        }
        loop {
            let mut h = self.h.min(self.h_max);
            let mut last = false;
            if self.t + h >= t_end {
                h = t_end - self.t;
                last = true;
            }
            if h.abs() < self.h_min || !h.is_finite() {
                return Err(IntegratorError::StepSizeTooSmall { t: self.t, h });
            }
            let t = self.t;
            let y = &self.y[..n];
            let atol = &self.atol[..n];
            let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
            let tmp = &mut self.tmp[..n];
            {
                let k1 = &k1[..n];
                for i in 0..n {
                    tmp[i] = y[i] + h * A21 * k1[i];
                }
            }
            sys.rhs(t + C2 * h, tmp, k2);
            {
                let (k1, k2) = (&k1[..n], &k2[..n]);
                for i in 0..n {
                    tmp[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
                }
            }
            sys.rhs(t + C3 * h, tmp, k3);
            {
                let (k1, k2, k3) = (&k1[..n], &k2[..n], &k3[..n]);
                for i in 0..n {
                    tmp[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
                }
            }
            sys.rhs(t + C4 * h, tmp, k4);
            {
                let (k1, k2, k3, k4) = (&k1[..n], &k2[..n], &k3[..n], &k4[..n]);
                for i in 0..n {
                    tmp[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
                }
            }
            sys.rhs(t + C5 * h, tmp, k5);
            {
                let (k1, k2, k3, k4, k5) = (&k1[..n], &k2[..n], &k3[..n], &k4[..n], &k5[..n]);
                for i in 0..n {
                    tmp[i] = y[i]
                        + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
                }
            }
            sys.rhs(t + h, tmp, k6);
            let y_new = &mut self.y_new[..n];
            {
                let (k1, k3, k4, k5, k6) = (&k1[..n], &k3[..n], &k4[..n], &k5[..n], &k6[..n]);
                for i in 0..n {
                    y_new[i] = y[i]
                        + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
                }
            }
            sys.rhs(t + h, y_new, k7);
            self.evals += 6;
            let mut err = 0.0;
            {
                let (k1, k3, k4, k5, k6, k7) =
                    (&k1[..n], &k3[..n], &k4[..n], &k5[..n], &k6[..n], &k7[..n]);
                for i in 0..n {
                    let e = h
                        * (E1 * k1[i]
                            + E3 * k3[i]
                            + E4 * k4[i]
                            + E5 * k5[i]
                            + E6 * k6[i]
                            + E7 * k7[i]);
                    let sk = atol[i] + self.rtol * y[i].abs().max(y_new[i].abs());
                    err += (e / sk) * (e / sk);
                }
            }
            let err = (err / sys.norm_dim() as f64).sqrt();
            if !err.is_finite() {
                // A stage left the model's domain: retry much smaller, or give up.
                self.rejected += 1;
                self.h = h * FAC_MIN;
                if self.h < self.h_min {
                    return Err(IntegratorError::NonFinite { t });
                }
                continue;
            }
            let ln_err = err.ln();
            let fac11 = pow_ln(ln_err, 0.2 - BETA * 0.75);
            if err <= 1.0 {
                // Accepted: PI control (Gustafsson), as in DOPRI5.
                let fac = (fac11 / self.fac_old_beta / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                self.fac_old_beta = pow_ln(ln_err.max(1e-4f64.ln()), BETA);
                // Dense output coefficients.
                let [r1, r2, r3, r4, r5] = &mut self.dense.r;
                let (r1, r2, r3, r4, r5) = (
                    &mut r1[..n],
                    &mut r2[..n],
                    &mut r3[..n],
                    &mut r4[..n],
                    &mut r5[..n],
                );
                let (k1r, k3, k4, k5, k6, k7r) =
                    (&k1[..n], &k3[..n], &k4[..n], &k5[..n], &k6[..n], &k7[..n]);
                for i in 0..n {
                    let dy = y_new[i] - y[i];
                    let bspl = h * k1r[i] - dy;
                    r1[i] = y[i];
                    r2[i] = dy;
                    r3[i] = bspl;
                    r4[i] = dy - h * k7r[i] - bspl;
                    r5[i] = h
                        * (D1 * k1r[i]
                            + D3 * k3[i]
                            + D4 * k4[i]
                            + D5 * k5[i]
                            + D6 * k6[i]
                            + D7 * k7r[i]);
                }
                self.dense.t0 = t;
                self.dense.h = h;
                // Stiffness detection (Hairer & Wanner I, §IV.2 and DOPRI5): the dominant
                // eigenvalue is estimated from the last two stages, which are evaluated at the
                // same time: |λ| ≈ |k7 − k6| / |y_new − y_6|, y_6 = tmp.
                let (mut num, mut den) = (0.0, 0.0);
                for i in 0..n {
                    let sk = atol[i] + self.rtol * y[i].abs();
                    num += ((k7r[i] - k6[i]) / sk).powi(2);
                    den += ((y_new[i] - tmp[i]) / sk).powi(2);
                }
                // Steps held at the edge of the stability region (|hλ| ≈ 3.3 on the real
                // axis) count; six unflagged steps in a row clear the count (as DOPRI5).
                if den > 0.0 && h * h * num > 3.0 * 3.0 * den {
                    self.stiff_steps += 1;
                    self.calm_steps = 0;
                } else {
                    self.calm_steps += 1;
                    if self.calm_steps >= 6 {
                        self.stiff_steps = 0;
                    }
                }
                std::mem::swap(k1, k7);
                std::mem::swap(&mut self.y, &mut self.y_new);
                self.t = if last { t_end } else { t + h };
                self.steps += 1;
                let h_next = h / fac;
                // Do not let a step clipped to t_end shrink the next one.
                self.h = if last { self.h.max(h_next) } else { h_next };
                return Ok(());
            }
            self.rejected += 1;
            self.h = h / (1.0 / FAC_MIN).min(fac11 / SAFETY);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator `x'' = −x`.
    struct Osc;
    impl OdeSystem for Osc {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -y[0];
        }
    }

    fn run(rtol: f64) -> (f64, usize) {
        let mut s = Dopri5::new(&Osc, 0.0, &[1.0, 0.0], rtol, vec![rtol; 2], None, 1.0);
        while s.t < 10.0 {
            s.step(&Osc, 10.0).unwrap();
        }
        (
            (s.y[0] - 10f64.cos())
                .abs()
                .max((s.y[1] + 10f64.sin()).abs()),
            s.steps,
        )
    }

    #[test]
    fn error_falls_with_tolerance() {
        let (e6, n6) = run(1e-6);
        let (e10, n10) = run(1e-10);
        assert!(e6 < 1e-4, "{e6}");
        assert!(e10 < 1e-8, "{e10}");
        assert!(n10 > n6);
    }

    #[test]
    fn dense_output_is_fourth_order_inside_steps() {
        let mut s = Dopri5::new(&Osc, 0.0, &[1.0, 0.0], 1e-9, vec![1e-9; 2], None, 1.0);
        let mut out = [0.0; 2];
        let mut worst: f64 = 0.0;
        while s.t < 5.0 {
            s.step(&Osc, 5.0).unwrap();
            for k in 1..10 {
                let t = s.dense.t0 + s.dense.h * k as f64 / 10.0;
                s.dense.eval(t, &mut out);
                worst = worst.max((out[0] - t.cos()).abs());
            }
        }
        assert!(worst < 1e-7, "{worst}");
    }

    #[test]
    fn deterministic() {
        assert_eq!(run(1e-7), run(1e-7));
    }
}
