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

/// An integrator that starts explicit and switches to implicit when the problem turns stiff.
///
/// Both methods are kept, with their buffers, so that a stepper can be [`Self::reset`] and
/// rerun without allocating.
#[derive(Clone, Debug, Default)]
pub struct Stepper {
    explicit: Dopri5,
    implicit: Rodas3,
    /// True once the run has switched to RODAS3.
    stiff: bool,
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
        let mut s = Self::default();
        s.reset(sys, t0, y0, rtol, &atol, h_max);
        s
    }

    /// Starts afresh with Dormand–Prince at `(t0, y0)`, reusing the buffers.
    pub fn reset(
        &mut self,
        sys: &impl OdeSystem,
        t0: f64,
        y0: &[f64],
        rtol: f64,
        atol: &[f64],
        h_max: f64,
    ) {
        self.explicit.reset(sys, t0, y0, rtol, atol, None, h_max);
        self.stiff = false;
        self.earlier = (0, 0, 0);
    }

    /// Current time (s).
    pub fn t(&self) -> f64 {
        if self.stiff {
            self.implicit.t
        } else {
            self.explicit.t
        }
    }

    /// Current state.
    pub fn y(&self) -> &[f64] {
        if self.stiff {
            &self.implicit.y
        } else {
            &self.explicit.y
        }
    }

    /// Dense output of the last accepted step.
    pub fn dense(&self) -> &DenseStep {
        if self.stiff {
            &self.implicit.dense
        } else {
            &self.explicit.dense
        }
    }

    fn counts(&self) -> (usize, usize, usize) {
        if self.stiff {
            let m = &self.implicit;
            (m.steps, m.rejected, m.evals)
        } else {
            let m = &self.explicit;
            (m.steps, m.rejected, m.evals)
        }
    }

    /// Accepted steps, all methods.
    pub fn steps(&self) -> usize {
        self.earlier.0 + self.counts().0
    }

    /// Rejected steps, all methods.
    pub fn rejected(&self) -> usize {
        self.earlier.1 + self.counts().1
    }

    /// Right-hand-side evaluations, all methods.
    pub fn evals(&self) -> usize {
        self.earlier.2 + self.counts().2
    }

    /// One accepted step ending no later than `t_end` (s).
    pub fn step(&mut self, sys: &impl OdeSystem, t_end: f64) -> Result<(), IntegratorError> {
        if self.stiff {
            self.implicit.step(sys, t_end)
        } else {
            self.explicit.step(sys, t_end)
        }
    }

    /// Restarts at `(t, y)` after an event; switches to RODAS3 first if the explicit method
    /// has been flagging stiffness.
    pub fn restart(&mut self, sys: &impl OdeSystem, t: f64, y: &[f64]) {
        self.maybe_switch(sys, t, y);
        if self.stiff {
            self.implicit.restart(t, y)
        } else {
            self.explicit.restart(t, y)
        }
    }

    /// Called after each accepted step that was not cut: switches when stiff.
    pub fn after_step(&mut self, sys: &impl OdeSystem) {
        if !self.stiff && self.explicit.stiff_steps >= SWITCH_AFTER {
            self.switch(sys, None);
        }
    }

    fn maybe_switch(&mut self, sys: &impl OdeSystem, t: f64, y: &[f64]) {
        if !self.stiff && self.explicit.stiff_steps >= SWITCH_AFTER {
            self.switch(sys, Some((t, y)));
        }
    }

    /// Continues with RODAS3 from `(t, y)`, or from the explicit method's point.
    fn switch(&mut self, sys: &impl OdeSystem, at: Option<(f64, &[f64])>) {
        let m = &self.explicit;
        self.earlier = (m.steps, m.rejected, m.evals);
        // The explicit step was held by stability; the implicit one may be several times larger.
        let h0 = 2.0 * m.next_step();
        let (t, y) = at.unwrap_or((m.t, &m.y));
        self.implicit.reset(sys, t, y, m.rtol, &m.atol, h0, m.h_max);
        self.stiff = true;
    }
}
