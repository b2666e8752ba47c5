//! Continuous optimisation past the grid: Nelder–Mead (argmin) over the sweep's parameters.
//!
//! The varied parameters of a [`SweepSpec`] (those with more than one value) are mapped to
//! the unit cube of their `[min, max]` bounds; the search starts from the best grid point and
//! honours the criteria by an extreme barrier (an invalid design, a failed run or a run that
//! fails a criterion or oscillates costs `BARRIER` times [`MOST_VIOLATION`]), the usual
//! treatment of hard constraints in derivative-free search (Audet & Dennis 2006, *Mesh
//! adaptive direct search*). A design that passes but breaks the spec's constraints costs
//! `BARRIER·(1 + v)`, `v` its summed relative violation ([`crate::study::measure::Constraint`]):
//! every feasible design ranks above every infeasible one, and among infeasible ones the
//! search is led towards feasibility (a progressive barrier, after Audet & Dennis 2009).
//! Nelder & Mead (1965) with argmin's default coefficients. Deterministic.

use crate::document::design::Design;
use crate::study::sweep::{Grid, Outcome, SweepError, SweepReport, SweepSpec};
use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::neldermead::NelderMead;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Cost of a point that is not a valid design, times `1 +` its violation.
pub const BARRIER: f64 = 1e30;

/// The violation a design that fails to run, fails a criterion or oscillates counts as (–):
/// more than any constraint's (those are capped below it).
pub const MOST_VIOLATION: f64 = 1e6;

/// The cost the search minimises for an outcome: `−score` for a valid design, the barrier
/// (see the module docs) for any other.
pub fn cost(outcome: &Outcome) -> f64 {
    match outcome {
        Outcome::Ran(m) if m.valid => -m.score,
        Outcome::Ran(m) if m.passes && m.violation > 0.0 => {
            BARRIER * (1.0 + m.violation.min(MOST_VIOLATION - 2.0))
        }
        _ => BARRIER * MOST_VIOLATION,
    }
}

/// Settings of the continuous search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OptimizeSettings {
    /// Most Nelder–Mead iterations. Default 300.
    pub max_iters: u64,
    /// Initial simplex edge, as a fraction of each parameter's range. Default 0.1.
    pub initial_step: f64,
    /// Stop when the simplex costs' standard deviation falls below this, relative to the
    /// start's objective. Default 1e-7.
    pub tolerance: f64,
}

impl Default for OptimizeSettings {
    fn default() -> Self {
        Self {
            max_iters: 300,
            initial_step: 0.1,
            tolerance: 1e-7,
        }
    }
}

/// The result of a continuous search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OptimizeReport {
    /// Parameter paths, in order (all of the spec's, fixed ones included).
    pub paths: Vec<String>,
    /// The start: the best grid point's values.
    pub start_values: Vec<f64>,
    /// Objective at the start.
    pub start_objective: f64,
    /// The best point found.
    pub best_values: Vec<f64>,
    /// Its outcome.
    pub best: Outcome,
    /// Objective at the best point.
    pub best_objective: f64,
    /// Relative gain of the objective over the start (positive is better).
    pub gain: f64,
    /// Simulations run.
    pub evaluations: usize,
    /// Nelder–Mead iterations.
    pub iterations: u64,
}

/// Why the search could not run.
#[derive(Debug, thiserror::Error)]
pub enum OptimizeError {
    /// The spec is wrong.
    #[error(transparent)]
    Spec(#[from] SweepError),
    /// No valid grid point to start from.
    #[error("no valid design on the grid to start from")]
    NoStart,
    /// Every parameter has a single value.
    #[error("no parameter has a range to optimise over")]
    NothingToVary,
    /// The optimiser failed.
    #[error("optimiser: {0}")]
    Solver(String),
}

struct Problem<'a> {
    grid: &'a Grid,
    start: Vec<f64>,
    free: Vec<usize>,
    bounds: Vec<(f64, f64)>,
    evaluations: &'a AtomicUsize,
}

impl Problem<'_> {
    /// Full parameter values from unit-cube coordinates (clamped into the bounds).
    fn values(&self, u: &[f64]) -> Vec<f64> {
        let mut v = self.start.clone();
        for (k, &i) in self.free.iter().enumerate() {
            let (lo, hi) = self.bounds[i];
            v[i] = lo + (hi - lo) * u[k].clamp(0.0, 1.0);
        }
        v
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Self::Param) -> Result<f64, ArgminError> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        // Leaving the box costs the barrier too, so the simplex stays inside.
        if u.iter().any(|x| !(0.0..=1.0).contains(x)) {
            return Ok(BARRIER * MOST_VIOLATION);
        }
        Ok(cost(&self.grid.evaluate(&self.values(u))))
    }
}

/// Searches continuously from the best row of a finished sweep.
pub fn optimize(
    base: &Design,
    spec: &SweepSpec,
    sweep: &SweepReport,
    settings: &OptimizeSettings,
) -> Result<OptimizeReport, OptimizeError> {
    let grid = Grid::new(base, spec)?;
    let start_row = sweep.best.first().ok_or(OptimizeError::NoStart)?;
    let start = start_row.values.clone();
    let bounds: Vec<(f64, f64)> = spec.parameters.iter().map(|p| p.values.bounds()).collect();
    let free: Vec<usize> = (0..bounds.len())
        .filter(|&i| bounds[i].1 > bounds[i].0)
        .collect();
    if free.is_empty() {
        return Err(OptimizeError::NothingToVary);
    }
    let evaluations = AtomicUsize::new(0);
    let problem = Problem {
        grid: &grid,
        start: start.clone(),
        free: free.clone(),
        bounds: bounds.clone(),
        evaluations: &evaluations,
    };
    let u0: Vec<f64> = free
        .iter()
        .map(|&i| {
            let (lo, hi) = bounds[i];
            ((start[i] - lo) / (hi - lo)).clamp(0.0, 1.0)
        })
        .collect();
    // Initial simplex: the start and one step along each axis, inward from a face.
    let mut simplex = vec![u0.clone()];
    for k in 0..u0.len() {
        let mut p = u0.clone();
        let step = settings.initial_step.clamp(1e-6, 1.0);
        p[k] = if p[k] + step <= 1.0 {
            p[k] + step
        } else {
            p[k] - step
        };
        simplex.push(p);
    }
    let start_outcome = grid.evaluate(&start);
    let start_objective = match &start_outcome {
        Outcome::Ran(m) => m.objective,
        _ => return Err(OptimizeError::NoStart),
    };
    let start_score = match &start_outcome {
        Outcome::Ran(m) => m.score,
        _ => 0.0,
    };
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(settings.tolerance * start_score.abs().max(1e-12))
        .map_err(|e| OptimizeError::Solver(e.to_string()))?;
    let result = Executor::new(problem, solver)
        .configure(|s| s.max_iters(settings.max_iters))
        .run()
        .map_err(|e| OptimizeError::Solver(e.to_string()))?;
    let state = result.state();
    let iterations = state.get_iter();
    let best_u = state.get_best_param().cloned().unwrap_or(u0);
    let problem = Problem {
        grid: &grid,
        start: start.clone(),
        free,
        bounds,
        evaluations: &evaluations,
    };
    let mut best_values = problem.values(&best_u);
    let mut best = grid.evaluate(&best_values);
    // Never report worse than the start.
    let improved = matches!(&best, Outcome::Ran(m) if m.valid && m.score >= start_score);
    if !improved {
        best_values = start.clone();
        best = start_outcome;
    }
    let (best_objective, best_score) = match &best {
        Outcome::Ran(m) => (m.objective, m.score),
        _ => (start_objective, start_score),
    };
    Ok(OptimizeReport {
        paths: spec.parameters.iter().map(|p| p.path.clone()).collect(),
        start_values: start,
        start_objective,
        best_values,
        best,
        best_objective,
        gain: (best_score - start_score) / start_score.abs().max(1e-300),
        evaluations: evaluations.load(Ordering::Relaxed),
        iterations,
    })
}
