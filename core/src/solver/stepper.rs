//! Automatic stiffness switching: Dormand–Prince 5(4) while the problem is non-stiff, RODAS3
//! once the explicit method's step is held by stability rather than accuracy.
//!
//! A payload sinking on nearly empty bags makes the gas equations stiff: the vents relax the
//! pressure at a rate `≈ (|v|/h)·γ·p/(2·(p − p_atm))`, far faster than the motion, so an
//! explicit method needs steps proportional to the bag height. Dormand–Prince's own stiffness
//! test (Hairer & Wanner I, §IV.2) flags it; after [`SWITCH_AFTER`] flagged steps in a row the
//! run continues with the L-stable Rosenbrock method, whose steps follow the accuracy alone.
//! Where a run allows it ([`Stepper::set_switch_back`]: a rigid-body landing after its
//! stroke), the Rosenbrock method also hands back to Dormand–Prince once its Jacobian's
//! spectral radius says the explicit steps would no longer be held by stability
//! ([`SWITCH_BACK_BELOW`]), as Petzold's LSODA does between its Adams and BDF methods.

use crate::solver::integrator::{DenseStep, Dopri5, IntegratorError, OdeSystem};
use crate::solver::rosenbrock::Rodas3;

/// Consecutive stiff-flagged explicit steps before switching to RODAS3.
pub const SWITCH_AFTER: usize = 4;
/// With switching back on ([`Stepper::set_switch_back`]): RODAS3 hands back to
/// Dormand–Prince once `h·ρ(J)` is at most this, `h` its next step and `ρ(J)` its Jacobian's
/// spectral radius ([`Rodas3::spectral_radius`]). Dormand–Prince's stability boundary is
/// `|h·λ| ≈ 3.3` and its stiffness test flags `|h·λ| > 3`; half of that leaves the explicit
/// steps room to grow before they are held again.
pub const SWITCH_BACK_BELOW: f64 = 1.5;
/// ...after at least this many RODAS3 steps since the last switch, so that the methods do
/// not alternate step by step.
pub const STAY_STIFF: usize = 4;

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
    /// Whether RODAS3 may hand back to Dormand–Prince (off after [`Self::reset`]).
    switch_back: bool,
    /// Switches from RODAS3 back to Dormand–Prince so far.
    back_switches: usize,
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
        self.switch_back = false;
        self.back_switches = 0;
    }

    /// From now on, also switch back from RODAS3 to Dormand–Prince when the problem is no
    /// longer stiff ([`SWITCH_BACK_BELOW`]), as LSODA does (Petzold 1983). Off after
    /// [`Self::reset`], so that a run's results up to the call do not depend on it.
    pub fn set_switch_back(&mut self, on: bool) {
        self.switch_back = on;
    }

    /// Switches from RODAS3 back to Dormand–Prince so far.
    pub fn back_switches(&self) -> usize {
        self.back_switches
    }

    /// Whether the current method is RODAS3.
    pub fn is_stiff(&self) -> bool {
        self.stiff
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
        if self.back_is_due() {
            self.switch_to_explicit(sys, Some((t, y)));
            return;
        }
        if self.stiff {
            self.implicit.restart(t, y)
        } else {
            self.explicit.restart(t, y)
        }
    }

    /// Called after each accepted step that was not cut: switches when stiff, and back when
    /// no longer stiff if [`Self::set_switch_back`] is on.
    pub fn after_step(&mut self, sys: &impl OdeSystem) {
        if !self.stiff && self.explicit.stiff_steps >= SWITCH_AFTER {
            self.switch(sys, None);
        } else if self.back_is_due() {
            self.switch_to_explicit(sys, None);
        }
    }

    /// Whether RODAS3 should hand back to Dormand–Prince now.
    fn back_is_due(&self) -> bool {
        if !(self.switch_back && self.stiff) || self.implicit.steps < STAY_STIFF {
            return false;
        }
        let m = &self.implicit;
        m.next_step() * m.spectral_radius() <= SWITCH_BACK_BELOW
    }

    /// Continues with Dormand–Prince from `(t, y)`, or from RODAS3's point, trying RODAS3's
    /// next step first.
    fn switch_to_explicit(&mut self, sys: &impl OdeSystem, at: Option<(f64, &[f64])>) {
        let m = &self.implicit;
        self.earlier.0 += m.steps;
        self.earlier.1 += m.rejected;
        self.earlier.2 += m.evals;
        let (t, y) = at.unwrap_or((m.t, &m.y));
        let h0 = Some(m.next_step());
        self.explicit.reset(sys, t, y, m.rtol, &m.atol, h0, m.h_max);
        self.stiff = false;
        self.back_switches += 1;
    }

    fn maybe_switch(&mut self, sys: &impl OdeSystem, t: f64, y: &[f64]) {
        if !self.stiff && self.explicit.stiff_steps >= SWITCH_AFTER {
            self.switch(sys, Some((t, y)));
        }
    }

    /// Continues with RODAS3 from `(t, y)`, or from the explicit method's point.
    fn switch(&mut self, sys: &impl OdeSystem, at: Option<(f64, &[f64])>) {
        let m = &self.explicit;
        self.earlier.0 += m.steps;
        self.earlier.1 += m.rejected;
        self.earlier.2 += m.evals;
        // The explicit step was held by stability; the implicit one may be several times larger.
        let h0 = 2.0 * m.next_step();
        let (t, y) = at.unwrap_or((m.t, &m.y));
        self.implicit.reset(sys, t, y, m.rtol, &m.atol, h0, m.h_max);
        self.stiff = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `y' = −λ(τ)·(y − cos τ) − sin τ`, `τ' = 1` (time as a state, so that the Rosenbrock
    /// method's Jacobian sees the time dependence), exact `y = cos t` from `y(0) = 1` for any
    /// `λ`; `λ = 10⁵·e^(−20 τ)` is stiff at first and not at all after `t ≈ 0.6`.
    struct Fading;
    impl OdeSystem for Fading {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            let tau = y[1];
            let lambda = 1e5 * (-20.0 * tau).exp();
            dy[0] = -lambda * (y[0] - tau.cos()) - tau.sin();
            dy[1] = 1.0;
        }
    }

    /// Runs [`Fading`] to `t = 3` with switching back on or off from the start; returns the
    /// stepper and the largest error against `cos t` at the accepted steps.
    fn fading(switch_back: bool) -> (Stepper, f64) {
        let mut s = Stepper::new(&Fading, 0.0, &[1.0, 0.0], 1e-8, vec![1e-8; 2], 1.0);
        s.set_switch_back(switch_back);
        let mut worst: f64 = 0.0;
        while s.t() < 3.0 {
            s.step(&Fading, 3.0).unwrap();
            worst = worst.max((s.y()[0] - s.t().cos()).abs());
            s.after_step(&Fading);
        }
        (s, worst)
    }

    #[test]
    fn switches_back_to_the_explicit_method_once_the_problem_is_no_longer_stiff() {
        let (on, err_on) = fading(true);
        let (off, err_off) = fading(false);
        // Both went implicit for the stiff start; only the first came back.
        assert!(off.is_stiff() && off.back_switches() == 0);
        assert!(
            !on.is_stiff() && on.back_switches() >= 1,
            "{}",
            on.back_switches()
        );
        // The tolerance holds either way (a few times rtol, as error per step accumulates).
        assert!(err_on < 1e-6 && err_off < 1e-6, "{err_on:e}, {err_off:e}");
        // Dormand–Prince's fifth order takes fewer steps on the smooth tail.
        assert!(
            on.steps() < off.steps(),
            "{} against {}",
            on.steps(),
            off.steps()
        );
    }

    #[test]
    fn switching_back_is_off_after_a_reset() {
        let (mut s, _) = fading(true);
        s.reset(&Fading, 0.0, &[1.0, 0.0], 1e-8, &[1e-8; 2], 1.0);
        assert_eq!(s.back_switches(), 0);
        while s.t() < 3.0 {
            s.step(&Fading, 3.0).unwrap();
            s.after_step(&Fading);
        }
        assert!(s.is_stiff() && s.back_switches() == 0);
    }
}
