//! Locating on a step's dense output: the running maximum of a quantity refined between
//! steps ([`Peak`], [`peak_max`]) and the time of a crossing ([`locate`]). The run loop's
//! peaks, events and stops, and the rigid-body watch's, are located here.

use crate::solver::integrator::DenseStep;

/// A running maximum of one quantity, refined between steps.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Peak {
    /// The largest value so far.
    pub(crate) best: f64,
    /// Its time (s).
    pub(crate) t_best: f64,
    /// The two latest samples `(t, q)`.
    a: (f64, f64),
    b: (f64, f64),
    samples: u8,
    /// Relative spread (of the value) within which three samples count as one flat value,
    /// not a maximum to refine (0: every local maximum is refined).
    flat: f64,
}

impl Peak {
    /// A maximum that starts at the sample `q` at time `t`.
    pub(crate) fn new(t: f64, q: f64) -> Self {
        Self {
            best: q,
            t_best: t,
            a: (t, q),
            b: (t, q),
            samples: 1,
            flat: 0.0,
        }
    }

    /// [`Self::new`] for a quantity whose rounding noise is not worth refining: a sample that
    /// exceeds its neighbours by no more than [`FLAT`] of itself (a level landing's pitch,
    /// roll and support margin, which move by rounding only) is kept as it is.
    pub(crate) fn resolved(t: f64, q: f64) -> Self {
        Self {
            flat: FLAT,
            ..Self::new(t, q)
        }
    }

    /// Adds a sample; returns true when the previous sample was a new best local maximum that
    /// should be refined over the two segments around it.
    pub(crate) fn push(&mut self, t: f64, q: f64) -> bool {
        let (a, b) = (self.a.1, self.b.1);
        let noise = self.flat * b.abs();
        let refine = self.samples >= 2
            && b >= a
            && b >= q
            && self.t_best == self.b.0
            && (self.flat == 0.0 || b - a > noise || b - q > noise);
        if q > self.best {
            self.best = q;
            self.t_best = t;
        }
        self.a = self.b;
        self.b = (t, q);
        self.samples = self.samples.saturating_add(1);
        refine
    }

    /// Time of the latest sample (s).
    pub(crate) fn last_time(&self) -> f64 {
        self.b.0
    }

    /// The last segment `(t_a, t_b)` between samples when the best is its end, the latest
    /// sample: a maximum that the end of the run may have cut off, to refine there.
    pub(crate) fn open_at_end(&self) -> Option<(f64, f64)> {
        let (ta, tb) = (self.a.0, self.b.0);
        (self.samples >= 2 && self.t_best == tb && tb > ta).then_some((ta, tb))
    }

    /// Takes `q` at `t` as the best when it exceeds it: a refined value between samples.
    pub(crate) fn offer(&mut self, t: f64, q: f64) {
        if q > self.best {
            self.best = q;
            self.t_best = t;
        }
    }
}

/// Relative spread within which the samples of a [`Peak::resolved`] are one flat value (–):
/// a thousand times the rounding of a step's state.
const FLAT: f64 = 1e-12;

/// Relative width (of the searched segment) to which [`peak_max`] locates a maximum (–). The
/// value there is then exact to ~1e-12 of its curvature term, far below the integration error.
const PEAK_XTOL: f64 = 1e-6;

/// Brent's method (parabolic interpolation safeguarded by golden section; Brent 1973,
/// *Algorithms for Minimization without Derivatives*, ch. 5, as `fmin`) for the maximum of
/// `f(y(t))` on `[a, b]` of one dense step, to [`PEAK_XTOL`] of `b − a`: about as many
/// evaluations as the 18 fixed golden-section reductions it replaces (which left the time of
/// the peak uncertain to 1.7e-4 of the step), for a time a hundred times sharper.
pub(crate) fn peak_max(
    dense: &DenseStep,
    a: f64,
    b: f64,
    buf: &mut [f64],
    f: &impl Fn(&[f64]) -> f64,
) -> (f64, f64) {
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    // Minimise g = −f.
    let mut g = |t: f64| {
        dense.eval(t, buf);
        -f(buf)
    };
    let (mut lo, mut hi) = (a.min(b), a.max(b));
    let tol = PEAK_XTOL * (hi - lo) + 4.0 * f64::EPSILON * hi.abs();
    let mut x = lo + CGOLD * (hi - lo);
    let (mut w, mut v) = (x, x);
    let mut fx = g(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..100 {
        let m = 0.5 * (lo + hi);
        if (x - m).abs() <= 2.0 * tol - 0.5 * (hi - lo) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol {
            // Parabola through (v, fv), (w, fw), (x, fx).
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            if p.abs() < (0.5 * q * e).abs() && p > q * (lo - x) && p < q * (hi - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - lo < 2.0 * tol || hi - u < 2.0 * tol {
                    d = if x < m { tol } else { -tol };
                }
                golden = false;
            }
        }
        if golden {
            e = if x < m { hi - x } else { lo - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else if d > 0.0 {
            x + tol
        } else {
            x - tol
        };
        let fu = g(u);
        if fu <= fx {
            if u < x {
                hi = x;
            } else {
                lo = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                lo = u;
            } else {
                hi = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, -fx)
}

/// Illinois false position for the crossing of `g(y(t))` on `[a, b]` of one dense step, where
/// `ga < 0 ≤ gb` (or the reverse). Returns the time at the side of `b`, within 1e-12 s.
pub(crate) fn locate(
    dense: &DenseStep,
    (mut a, mut ga): (f64, f64),
    (mut b, mut gb): (f64, f64),
    buf: &mut [f64],
    g: &impl Fn(&[f64]) -> f64,
) -> f64 {
    let mut side = 0i8;
    for _ in 0..80 {
        if (b - a).abs() <= 1e-12 * (1.0 + b.abs()) {
            break;
        }
        let t = if gb != ga {
            (a * gb - b * ga) / (gb - ga)
        } else {
            0.5 * (a + b)
        };
        let t = if t > a.min(b) && t < a.max(b) {
            t
        } else {
            0.5 * (a + b)
        };
        dense.eval(t, buf);
        let gt = g(buf);
        if (gt >= 0.0) == (gb >= 0.0) {
            b = t;
            gb = gt;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = t;
            ga = gt;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_search_finds_the_maximum_of_a_cubic_step() {
        // Hermite step on [1, 3] through 0 and 0 with slopes 2/h and −1/h: in θ = (t − 1)/2,
        // y = θ·(1 − θ)·(2 − θ), whose maximum is at θ* = 1 − sqrt(12)/6.
        let h = 2.0;
        let d = DenseStep::hermite(1.0, h, &[0.0], &[0.0], &[2.0 / h], &[-1.0 / h]);
        let mut buf = [0.0];
        let th = 1.0 - 12f64.sqrt() / 6.0;
        let (t, q) = peak_max(&d, 1.0, 3.0, &mut buf, &|y: &[f64]| y[0]);
        assert!((t - (1.0 + h * th)).abs() < 2.0 * h * PEAK_XTOL, "{t}");
        let q_star = th * (1.0 - th) * (2.0 - th);
        assert!((q - q_star).abs() < 1e-12, "{q} vs {q_star}");
        // A maximum at the end of the interval.
        let (t, _) = peak_max(&d, 1.0, 1.5, &mut buf, &|y: &[f64]| y[0]);
        assert!((t - 1.5).abs() < 4.0 * 0.5 * PEAK_XTOL, "{t}");
    }
}
