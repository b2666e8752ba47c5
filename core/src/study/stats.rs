//! The statistics of a dispersion study: the normal distribution's CDF and quantile, binomial
//! confidence intervals (Wilson score, Clopper–Pearson), the reliability demonstrated at a
//! confidence level, percentiles and Spearman's rank correlation with ties.
//!
//! Every function is pure and deterministic: the same input gives the same bits, which is what
//! lets a merged study reproduce a single run exactly.

/// The standard normal CDF `Φ(x) = ½·erfc(−x/√2)` (–), via `libm::erfc` (relative error
/// ≲ 1e-15 over the whole line, so the lower tail keeps its precision).
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// The standard normal quantile `Φ⁻¹(p)` for `0 < p < 1` (−∞ at 0, +∞ at 1, NaN outside).
///
/// P. J. Acklam's rational approximation (2003, relative error 1.15e-9; published on his web
/// page "An algorithm for computing the inverse normal cumulative distribution function"),
/// refined by two steps of Halley's method on `Φ(x) − p` with [`normal_cdf`], which brings it
/// to within a few ulps (tested against `Φ⁻¹(0.975) = 1.959963984540054`).
pub fn normal_quantile(p: f64) -> f64 {
    if p.is_nan() || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return f64::NEG_INFINITY;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const P_LOW: f64 = 0.02425;
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    let mut x = if p < P_LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p <= 1.0 - P_LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    };
    // Halley: x ← x − u/(1 + x·u/2), u = (Φ(x) − p)·√(2π)·exp(x²/2).
    for _ in 0..2 {
        let e = normal_cdf(x) - p;
        let u = e * (2.0 * std::f64::consts::PI).sqrt() * (x * x / 2.0).exp();
        if !u.is_finite() {
            break;
        }
        x -= u / (1.0 + x * u / 2.0);
    }
    x
}

/// `z` of the two-sided 95 % interval, `Φ⁻¹(0.975)` (–).
pub const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval (–) for `failures` in `n` trials at the normal quantile `z`
/// (E. B. Wilson 1927, *JASA* 22:209; R. G. Newcombe 1998, *Stat. Med.* 17:857, method 3):
///
/// `(p̂ + z²/2n ± z·√(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n)`, `p̂ = failures/n`.
///
/// `(0, 1)` for `n = 0`.
pub fn wilson_interval(failures: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let n_f = n as f64;
    let p = failures as f64 / n_f;
    let z2 = z * z;
    let denom = 1.0 + z2 / n_f;
    let centre = (p + z2 / (2.0 * n_f)) / denom;
    let half = z / denom * (p * (1.0 - p) / n_f + z2 / (4.0 * n_f * n_f)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The regularized incomplete beta function `I_x(a, b)` (–) for `a, b > 0`, `0 ≤ x ≤ 1`:
/// the continued fraction of Numerical Recipes (Press et al. 2007, 3rd ed., §6.4, `betai` /
/// `betacf`, modified Lentz), used on the side where it converges fast
/// (`x < (a+1)/(a+b+2)`, else `1 − I_{1−x}(b, a)`); `ln B(a, b)` from `libm::lgamma`.
pub fn incomplete_beta(x: f64, a: f64, b: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front =
        libm::lgamma(a + b) - libm::lgamma(a) - libm::lgamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(x, a, b) / a
    } else {
        1.0 - front * beta_cf(1.0 - x, b, a) / b
    }
}

/// The continued fraction of `I_x(a, b)` (Numerical Recipes §6.4, modified Lentz).
fn beta_cf(x: f64, a: f64, b: f64) -> f64 {
    const TINY: f64 = 1e-300;
    const EPS: f64 = 1e-16;
    // Enough for a, b up to ~1e12: the fraction needs O(√max(a, b)) terms.
    let max_iter = 20 + 4 * (a.max(b).sqrt() as usize);
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=max_iter {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

/// Solves `I_p(a, b) = target` for `p` by bisection (`I_p` rises monotonically in `p`);
/// converges to the last bit (at most 200 halvings).
fn beta_quantile(target: f64, a: f64, b: f64) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if incomplete_beta(mid, a, b) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The one-sided Clopper–Pearson upper bound (–) on a failure probability at confidence
/// `confidence` after `failures` in `n` trials (Clopper & Pearson 1934, *Biometrika* 26:404):
/// the `p_U` with `P(X ≤ failures | n, p_U) = 1 − confidence`, i.e. (via
/// `P(X ≤ x) = I_{1−p}(n − x, x + 1)`) the `confidence` quantile of Beta(`x + 1`, `n − x`):
/// `I_{p_U}(x + 1, n − x) = confidence`.
///
/// Zero failures: `1 − (1 − confidence)^(1/n)` in closed form (the "success-run" formula;
/// Hanson & Beard 2010, NASA/TP-2010-216447). `1` when `failures = n` or `n = 0`.
pub fn clopper_pearson_upper(failures: u64, n: u64, confidence: f64) -> f64 {
    if n == 0 || failures >= n {
        return 1.0;
    }
    if failures == 0 {
        return 1.0 - (1.0 - confidence).powf(1.0 / n as f64);
    }
    beta_quantile(confidence, failures as f64 + 1.0, (n - failures) as f64)
}

/// The one-sided Clopper–Pearson lower bound (–): `I_{p_L}(x, n − x + 1) = 1 − confidence`,
/// `0` for zero failures (Clopper & Pearson 1934).
pub fn clopper_pearson_lower(failures: u64, n: u64, confidence: f64) -> f64 {
    if n == 0 || failures == 0 {
        return 0.0;
    }
    if failures >= n {
        return (1.0 - confidence).powf(1.0 / n as f64);
    }
    beta_quantile(1.0 - confidence, failures as f64, (n - failures + 1) as f64)
}

/// The reliability demonstrated at `confidence` (–): `1 − p_U`, with `p_U` the one-sided
/// Clopper–Pearson upper bound on the failure probability ([`clopper_pearson_upper`]). With
/// zero failures this is `(1 − confidence)^(1/n)`: 0.99 at 90 % needs `n = 230`.
pub fn demonstrated_reliability(failures: u64, n: u64, confidence: f64) -> f64 {
    1.0 - clopper_pearson_upper(failures, n, confidence)
}

/// Zero-failure runs needed to demonstrate `reliability` at `confidence`:
/// `N = ⌈ln(1 − confidence) / ln(reliability)⌉` (the success-run formula).
pub fn zero_failure_samples(reliability: f64, confidence: f64) -> u64 {
    ((1.0 - confidence).ln() / reliability.ln()).ceil() as u64
}

/// The `p`-quantile (`0 ≤ p ≤ 1`) of sorted values by linear interpolation between order
/// statistics, `x[⌊h⌋] + (h − ⌊h⌋)·(x[⌊h⌋+1] − x[⌊h⌋])` with `h = (n − 1)·p` (Hyndman & Fan
/// 1996, *Am. Stat.* 50:361, definition 7; NumPy's and R's default). `None` for no values.
pub fn percentile_sorted(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

/// Fractional ranks (1-based) of `values`: tied values share the mean of the ranks they span
/// (the convention Spearman's coefficient with ties needs; Kendall & Gibbons 1990, *Rank
/// Correlation Methods*, §3.8). Values must be finite.
pub fn ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]).then(a.cmp(&b)));
    let mut r = vec![0.0; values.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && values[order[j + 1]] == values[order[i]] {
            j += 1;
        }
        // Positions i..=j (0-based) hold ranks i+1..=j+1; their mean is (i + j)/2 + 1.
        let mean = (i + j) as f64 / 2.0 + 1.0;
        for k in i..=j {
            r[order[k]] = mean;
        }
        i = j + 1;
    }
    r
}

/// Pearson's correlation coefficient of two equally long series (–); `None` when either has
/// no spread or fewer than two points.
pub fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len().min(y.len());
    if n < 2 {
        return None;
    }
    let mx = x[..n].iter().sum::<f64>() / n as f64;
    let my = y[..n].iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (dx, dy) = (x[i] - mx, y[i] - my);
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    (sxx > 0.0 && syy > 0.0).then(|| (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}

/// Spearman's rank correlation `ρ_s` (–): Pearson's coefficient of the fractional ranks
/// ([`ranks`]), which is exact with ties (Spearman 1904; the `1 − 6Σd²/(n(n²−1))` shortcut
/// holds only without ties). `None` when either series is constant.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    pearson(&ranks(x), &ranks(y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantile_matches_tables_and_inverts_the_cdf() {
        assert!((normal_quantile(0.975) - Z95).abs() < 1e-15);
        assert!((normal_quantile(0.5)).abs() < 1e-16);
        // Φ⁻¹(0.001) = −3.090232306167813 (Abramowitz & Stegun table 26.5).
        assert!((normal_quantile(0.001) + 3.090_232_306_167_813).abs() < 1e-12);
        for &p in &[1e-12, 1e-6, 0.01, 0.02425, 0.3, 0.7, 0.99, 1.0 - 1e-9] {
            let x = normal_quantile(p);
            assert!((normal_cdf(x) - p).abs() <= 1e-14 * p.max(1e-2), "{p}");
        }
        assert!(normal_quantile(-0.1).is_nan());
        assert_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
    }

    #[test]
    fn wilson_matches_newcombe_1998() {
        // Newcombe (1998), Table I, method 3 (score, no continuity correction).
        let cases = [
            (81, 263, 0.2553, 0.3662),
            (15, 148, 0.0624, 0.1605),
            (0, 20, 0.0, 0.1611),
            (1, 29, 0.0061, 0.1718),
        ];
        for (x, n, lo, hi) in cases {
            let (a, b) = wilson_interval(x, n, Z95);
            assert!(
                (a - lo).abs() < 5e-5 && (b - hi).abs() < 5e-5,
                "{x}/{n}: {a} {b}"
            );
        }
    }

    #[test]
    fn zero_failure_reliability_needs_230_runs_for_0_99_at_90_percent() {
        assert_eq!(zero_failure_samples(0.99, 0.9), 230);
        assert!(demonstrated_reliability(0, 230, 0.9) >= 0.99);
        assert!(demonstrated_reliability(0, 229, 0.9) < 0.99);
        assert!((demonstrated_reliability(0, 230, 0.9) - 0.1f64.powf(1.0 / 230.0)).abs() < 1e-15);
    }

    #[test]
    fn clopper_pearson_upper_solves_the_binomial_tail() {
        // P(X ≤ x | n, p_U) = 1 − c, summed directly.
        let binom_cdf = |x: u64, n: u64, p: f64| {
            let mut s = 0.0;
            let mut term = (1.0 - p).powi(n as i32);
            for k in 0..=x {
                s += term;
                term *= (n - k) as f64 / (k + 1) as f64 * p / (1.0 - p);
            }
            s
        };
        for (x, n) in [(1, 10), (3, 50), (7, 200), (40, 1000)] {
            let pu = clopper_pearson_upper(x, n, 0.9);
            assert!((binom_cdf(x, n, pu) - 0.1).abs() < 1e-10, "{x}/{n}: {pu}");
            let pl = clopper_pearson_lower(x, n, 0.95);
            // P(X ≥ x | p_L) = 0.05.
            assert!(
                (1.0 - binom_cdf(x - 1, n, pl) - 0.05).abs() < 1e-10,
                "{x}/{n}: {pl}"
            );
        }
        // The general path agrees with the closed form at zero failures.
        assert!(
            (beta_quantile(0.9, 1.0, 230.0) - clopper_pearson_upper(0, 230, 0.9)).abs() < 1e-12
        );
        // Large n stays finite and sensible.
        let pu = clopper_pearson_upper(1000, 10_000_000, 0.9);
        assert!(pu > 1e-4 && pu < 1.1e-4, "{pu}");
    }

    #[test]
    fn incomplete_beta_has_closed_forms() {
        // I_x(1, b) = 1 − (1 − x)^b, I_x(a, 1) = x^a, I_x(2, 2) = 3x² − 2x³.
        for &x in &[0.01, 0.3, 0.5, 0.9] {
            assert!((incomplete_beta(x, 1.0, 5.0) - (1.0 - (1.0 - x).powi(5))).abs() < 1e-14);
            assert!((incomplete_beta(x, 3.0, 1.0) - x.powi(3)).abs() < 1e-14);
            assert!((incomplete_beta(x, 2.0, 2.0) - (3.0 * x * x - 2.0 * x * x * x)).abs() < 1e-14);
        }
    }

    #[test]
    fn percentiles_interpolate_like_numpy() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(percentile_sorted(&v, 0.5), Some(2.5));
        assert_eq!(percentile_sorted(&v, 0.0), Some(1.0));
        assert_eq!(percentile_sorted(&v, 1.0), Some(4.0));
        // numpy.percentile([1, 2, 3, 4], 95) = 3.85.
        assert!((percentile_sorted(&v, 0.95).unwrap() - 3.85).abs() < 1e-12);
        assert_eq!(percentile_sorted(&[], 0.5), None);
    }

    #[test]
    fn spearman_handles_ties_and_monotone_maps() {
        assert_eq!(ranks(&[10.0, 20.0, 20.0, 5.0]), vec![2.0, 3.5, 3.5, 1.0]);
        let x: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| v.powi(3) + 1.0).collect();
        assert!((spearman(&x, &y).unwrap() - 1.0).abs() < 1e-12);
        let z: Vec<f64> = x.iter().map(|v| -v.exp()).collect();
        assert!((spearman(&x, &z).unwrap() + 1.0).abs() < 1e-12);
        // A textbook case with ties: x = (1,2,3,4,5), y = (1,2,2,3,5)... ρ = 0.9747 (Pearson of
        // ranks (1,2,3,4,5) and (1,2.5,2.5,4,5)).
        let r = spearman(&[1.0, 2.0, 3.0, 4.0, 5.0], &[1.0, 2.0, 2.0, 3.0, 5.0]).unwrap();
        assert!((r - 0.974_679_434_480_896_4).abs() < 1e-12, "{r}");
        assert_eq!(spearman(&[1.0, 2.0], &[3.0, 3.0]), None);
    }
}
