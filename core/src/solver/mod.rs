//! Generic ODE integration: the [`integrator::OdeSystem`] trait, Dormand–Prince 5(4) with dense
//! output, RODAS3, and the stepper that switches between them when the problem turns stiff.
//!
//! Knows nothing of airbags; uses nothing else of this crate.

pub mod integrator;
pub mod rosenbrock;
pub mod stepper;
