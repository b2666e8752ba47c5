//! Automatic stiffness switching: Dormand–Prince 5(4) while the problem is non-stiff, RODAS3
//! once the explicit method's step is held by stability rather than accuracy.
//!
//! A payload sinking on nearly empty bags makes the gas equations stiff: the vents relax the
//! pressure at a rate `≈ (|v|/h)·γ·p/(2·(p − p_atm))`, far faster than the motion, so an
//! explicit method needs steps proportional to the bag height. Dormand–Prince's own stiffness
//! test (Hairer & Wanner I, §IV.2) flags it; after [`SWITCH_AFTER`] flagged steps in a row the
//! run continues with the L-stable Rosenbrock method, whose steps follow the accuracy alone.

use crate::solver::integrator::{DenseStep, Dopri5, IntegratorError, OdeSystem};
use crate::solver::rosenbrock::Rodas3;

/// Consecutive stiff-flagged explicit steps before switching to RODAS3.
pub const SWITCH_AFTER: usize = 4;

/// The active method.
#[derive(Clone, Debug)]
enum Method {
    Explicit(Dopri5),
    Implicit(Rodas3),
}

/// An integrator that starts explicit and switches to implicit when the problem turns stiff.
#[derive(Clone, Debug)]
pub struct Stepper {
    method: Method,
    /// Statistics of the methods used before the current one: (steps, rejected, evals).
    earlier: (usize, usize, usize),
}

impl Stepper {
    /// Starts with Dormand–Prince at `(t0, y0)`.
    pub fn new(
        sys: &impl OdeSystem,
        t0: f64,
        y0: &[f64],
        rtol: f64,
        atol: Vec<f64>,
        h_max: f64,
    ) -> Self {
        Self {
            method: Method::Explicit(Dopri5::new(sys, t0, y0, rtol, atol, None, h_max)),
            earlier: (0, 0, 0),
        }
    }

    /// Current time (s).
    pub fn t(&self) -> f64 {
        match &self.method {
            Method::Explicit(m) => m.t,
            Method::Implicit(m) => m.t,
        }
    }

    /// Current state.
    pub fn y(&self) -> &[f64] {
        match &self.method {
            Method::Explicit(m) => &m.y,
            Method::Implicit(m) => &m.y,
        }
    }

    /// Dense output of the last accepted step.
    pub fn dense(&self) -> &DenseStep {
        match &self.method {
            Method::Explicit(m) => &m.dense,
            Method::Implicit(m) => &m.dense,
        }
    }

    /// Accepted steps, all methods.
    pub fn steps(&self) -> usize {
        self.earlier.0
            + match &self.method {
                Method::Explicit(m) => m.steps,
                Method::Implicit(m) => m.steps,
            }
    }

    /// Rejected steps, all methods.
    pub fn rejected(&self) -> usize {
        self.earlier.1
            + match &self.method {
                Method::Explicit(m) => m.rejected,
                Method::Implicit(m) => m.rejected,
            }
    }

    /// Right-hand-side evaluations, all methods.
    pub fn evals(&self) -> usize {
        self.earlier.2
            + match &self.method {
                Method::Explicit(m) => m.evals,
                Method::Implicit(m) => m.evals,
            }
    }

    /// One accepted step ending no later than `t_end` (s).
    pub fn step(&mut self, sys: &impl OdeSystem, t_end: f64) -> Result<(), IntegratorError> {
        match &mut self.method {
            Method::Explicit(m) => m.step(sys, t_end),
            Method::Implicit(m) => m.step(sys, t_end),
        }
    }

    /// Restarts at `(t, y)` after an event; switches to RODAS3 first if the explicit method
    /// has been flagging stiffness.
    pub fn restart(&mut self, sys: &impl OdeSystem, t: f64, y: &[f64]) {
        self.maybe_switch(sys, t, y);
        match &mut self.method {
            Method::Explicit(m) => m.restart(t, y),
            Method::Implicit(m) => m.restart(t, y),
        }
    }

    /// Called after each accepted step that was not cut: switches when stiff.
    pub fn after_step(&mut self, sys: &impl OdeSystem) {
        if let Method::Explicit(m) = &self.method
            && m.stiff_steps >= SWITCH_AFTER
        {
            let (t, y) = (m.t, m.y.clone());
            self.maybe_switch(sys, t, &y);
        }
    }

    fn maybe_switch(&mut self, sys: &impl OdeSystem, t: f64, y: &[f64]) {
        let Method::Explicit(m) = &self.method else {
            return;
        };
        if m.stiff_steps < SWITCH_AFTER {
            return;
        }
        self.earlier = (m.steps, m.rejected, m.evals);
        // The explicit step was held by stability; the implicit one may be several times larger.
        let h0 = 2.0 * m.next_step();
        let r = Rodas3::new(sys, t, y, m.rtol, m.atol.clone(), h0, m.h_max);
        self.method = Method::Implicit(r);
    }
}
