//! Distributions of dispersed inputs and the sampler that draws them, one random stream per
//! sample.
//!
//! # Streams
//!
//! Sample `i` of a study with seed `s` draws its uniforms from `ChaCha8Rng::seed_from_u64(s)`
//! with its stream set to `i` (`set_stream(i)`: the 64-bit nonce of the ChaCha block function,
//! Bernstein 2008), one `u64` per dimension in the spec's order, mapped to the open interval
//! `(0, 1)` as `(⌊x/2¹¹⌋ + ½)·2⁻⁵³`. So sample `i` has the same values whether it is drawn
//! alone, in a shard, on any thread, or as part of the whole study.
//!
//! # Latin hypercube
//!
//! With `N` samples, dimension `k` is cut into `N` equal-probability strata and sample `i` lies
//! in stratum `π_k(i)`, at `u = (π_k(i) + v)/N` with `v` the sample's own uniform (McKay,
//! Beckman & Conover 1979, *Technometrics* 21:239). The permutation `π_k` is never stored: it
//! is a keyed bijection of `[0, N)` computed per sample, a six-round balanced Feistel network
//! on `[0, 4^b)` with `4^b ≥ N` (a bijection whatever its round function, Luby & Rackoff 1988)
//! restricted to `[0, N)` by cycle walking (Black & Rogaway 2002, *Ciphers with arbitrary
//! finite domains*): apply it again until the value falls below `N`, which maps `[0, N)` onto
//! itself one to one. The round function is SplitMix64 (Steele, Lea & Flood 2014) of the half
//! block xor a round key; the six round keys of dimension `k` are the first six `u64` of
//! `ChaCha8Rng::seed_from_u64(s ^ LHS_KEY_SALT)` on stream `k`. Each stratum of each dimension
//! is therefore hit exactly once, and any subset of samples is reproducible alone.
//!
//! Every value is drawn by inversion, `x = F⁻¹(u)`, so a Latin hypercube is stratified in each
//! input's own distribution.

use crate::document::validate::fmt_value;
use crate::study::stats::{normal_cdf, normal_quantile};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use serde::{Deserialize, Serialize};

/// The distribution of one dispersed input, in the input's own unit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Distribution {
    /// Normal with mean `mean` and standard deviation `std_dev` (> 0): `x = μ + σ·Φ⁻¹(u)`.
    Normal {
        /// Mean `μ`.
        mean: f64,
        /// Standard deviation `σ` (> 0).
        std_dev: f64,
    },
    /// Normal `N(μ, σ)` restricted to `[lower, upper]` (renormalised, not clipped):
    /// `x = μ + σ·Φ⁻¹(Φ(α) + u·(Φ(β) − Φ(α)))`, `α = (lower − μ)/σ`, `β = (upper − μ)/σ`.
    /// The interval must keep at least 1e-12 of the normal's probability.
    TruncatedNormal {
        /// Mean of the parent normal `μ`.
        mean: f64,
        /// Standard deviation of the parent normal `σ` (> 0).
        std_dev: f64,
        /// Lower bound.
        lower: f64,
        /// Upper bound (> lower).
        upper: f64,
    },
    /// Uniform on `[lower, upper]`: `x = lower + u·(upper − lower)`; mean `(a+b)/2`, variance
    /// `(b−a)²/12`.
    Uniform {
        /// Lower bound.
        lower: f64,
        /// Upper bound (> lower).
        upper: f64,
    },
    /// Log-normal: `ln x ~ N(mu, sigma)`, `x = exp(μ + σ·Φ⁻¹(u))`; median `e^μ`, mean
    /// `e^(μ + σ²/2)`. `mu` is in the log of the input's unit.
    LogNormal {
        /// Mean of `ln x`, `μ`.
        mu: f64,
        /// Standard deviation of `ln x`, `σ` (> 0).
        sigma: f64,
    },
    /// Triangular on `[lower, upper]` with its peak at `mode`: `x = a + √(u·(b−a)(c−a))` for
    /// `u < (c−a)/(b−a)`, else `b − √((1−u)(b−a)(b−c))`.
    Triangular {
        /// Lower bound `a`.
        lower: f64,
        /// Most likely value `c` (`a ≤ c ≤ b`).
        mode: f64,
        /// Upper bound `b` (> a).
        upper: f64,
    },
    /// Weibull with scale `λ` and shape `k`: `F(x) = 1 − exp(−(x/λ)^k)` for `x ≥ 0`,
    /// `x = λ·(−ln(1 − u))^(1/k)`; mean `λ·Γ(1 + 1/k)`. The usual law of a site's wind speed
    /// (Justus, Hargraves, Mikhail & Graber 1978, *J. Appl. Meteor.* 17:350); `k = 2` is the
    /// Rayleigh law.
    Weibull {
        /// Scale `λ` (> 0), in the input's unit.
        scale: f64,
        /// Shape `k` (> 0, dimensionless).
        shape: f64,
    },
    /// One of these values, each equally likely: `x = values[⌊u·n⌋]`.
    List(Vec<f64>),
}

/// The least probability a truncated normal's interval may hold.
const MIN_TRUNCATED_MASS: f64 = 1e-12;

impl Distribution {
    /// Checks the parameters: finite, spreads positive, bounds ordered. The error says which
    /// field is wrong (a path below `distribution`).
    pub fn check(&self) -> Result<(), (String, String)> {
        let finite = |name: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err((
                    name.to_owned(),
                    format!("{} is not a finite number", fmt_value(v)),
                ))
            }
        };
        let positive = |name: &str, v: f64| {
            finite(name, v)?;
            if v > 0.0 {
                Ok(())
            } else {
                Err((
                    name.to_owned(),
                    format!("must be positive, is {}", fmt_value(v)),
                ))
            }
        };
        let ordered = |lower: f64, upper: f64| {
            finite("lower", lower)?;
            finite("upper", upper)?;
            if lower < upper {
                Ok(())
            } else {
                Err((
                    "upper".to_owned(),
                    format!(
                        "must be above lower ({}), is {}",
                        fmt_value(lower),
                        fmt_value(upper)
                    ),
                ))
            }
        };
        match self {
            Distribution::Normal { mean, std_dev } => {
                finite("mean", *mean)?;
                positive("std_dev", *std_dev)
            }
            Distribution::TruncatedNormal {
                mean,
                std_dev,
                lower,
                upper,
            } => {
                finite("mean", *mean)?;
                positive("std_dev", *std_dev)?;
                ordered(*lower, *upper)?;
                let (a, b) = ((lower - mean) / std_dev, (upper - mean) / std_dev);
                let mass = normal_cdf(b) - normal_cdf(a);
                if mass < MIN_TRUNCATED_MASS {
                    return Err((
                        "lower".to_owned(),
                        format!(
                            "[{}, {}] holds {} of N({}, {}); at least {} is needed",
                            fmt_value(*lower),
                            fmt_value(*upper),
                            fmt_value(mass),
                            fmt_value(*mean),
                            fmt_value(*std_dev),
                            fmt_value(MIN_TRUNCATED_MASS)
                        ),
                    ));
                }
                Ok(())
            }
            Distribution::Uniform { lower, upper } => ordered(*lower, *upper),
            Distribution::LogNormal { mu, sigma } => {
                finite("mu", *mu)?;
                positive("sigma", *sigma)
            }
            Distribution::Triangular { lower, mode, upper } => {
                ordered(*lower, *upper)?;
                finite("mode", *mode)?;
                if (*lower..=*upper).contains(mode) {
                    Ok(())
                } else {
                    Err((
                        "mode".to_owned(),
                        format!(
                            "must lie in [{}, {}], is {}",
                            fmt_value(*lower),
                            fmt_value(*upper),
                            fmt_value(*mode)
                        ),
                    ))
                }
            }
            Distribution::Weibull { scale, shape } => {
                positive("scale", *scale)?;
                positive("shape", *shape)
            }
            Distribution::List(v) => {
                if v.is_empty() {
                    return Err(("0".to_owned(), "the list is empty".to_owned()));
                }
                for (i, x) in v.iter().enumerate() {
                    finite(&i.to_string(), *x)?;
                }
                Ok(())
            }
        }
    }

    /// The inverse CDF `F⁻¹(u)` for `0 < u < 1` (see each variant for its formula).
    pub fn quantile(&self, u: f64) -> f64 {
        match self {
            Distribution::Normal { mean, std_dev } => mean + std_dev * normal_quantile(u),
            Distribution::TruncatedNormal {
                mean,
                std_dev,
                lower,
                upper,
            } => {
                let (fa, fb) = (
                    normal_cdf((lower - mean) / std_dev),
                    normal_cdf((upper - mean) / std_dev),
                );
                (mean + std_dev * normal_quantile(fa + u * (fb - fa))).clamp(*lower, *upper)
            }
            Distribution::Uniform { lower, upper } => lower + u * (upper - lower),
            Distribution::LogNormal { mu, sigma } => (mu + sigma * normal_quantile(u)).exp(),
            Distribution::Triangular { lower, mode, upper } => {
                let (a, b, c) = (*lower, *upper, *mode);
                let fc = (c - a) / (b - a);
                if u < fc {
                    a + (u * (b - a) * (c - a)).sqrt()
                } else {
                    b - ((1.0 - u) * (b - a) * (b - c)).sqrt()
                }
            }
            Distribution::Weibull { scale, shape } => scale * (-(-u).ln_1p()).powf(1.0 / shape),
            Distribution::List(v) => {
                let k = ((u * v.len() as f64) as usize).min(v.len().saturating_sub(1));
                v.get(k).copied().unwrap_or(f64::NAN)
            }
        }
    }

    /// The distribution's mean (in the input's unit): `μ`; the truncated normal's
    /// `μ + σ·(φ(α) − φ(β))/(Φ(β) − Φ(α))`; `(a+b)/2`; `e^(μ+σ²/2)`; `(a+b+c)/3`;
    /// `λ·Γ(1 + 1/k)`; the list's average.
    pub fn mean(&self) -> f64 {
        let phi = |x: f64| (-x * x / 2.0).exp() / (2.0 * std::f64::consts::PI).sqrt();
        match self {
            Distribution::Normal { mean, .. } => *mean,
            Distribution::TruncatedNormal {
                mean,
                std_dev,
                lower,
                upper,
            } => {
                let (a, b) = ((lower - mean) / std_dev, (upper - mean) / std_dev);
                mean + std_dev * (phi(a) - phi(b)) / (normal_cdf(b) - normal_cdf(a))
            }
            Distribution::Uniform { lower, upper } => 0.5 * (lower + upper),
            Distribution::LogNormal { mu, sigma } => (mu + sigma * sigma / 2.0).exp(),
            Distribution::Triangular { lower, mode, upper } => (lower + mode + upper) / 3.0,
            Distribution::Weibull { scale, shape } => scale * libm::tgamma(1.0 + 1.0 / shape),
            Distribution::List(v) => v.iter().sum::<f64>() / v.len().max(1) as f64,
        }
    }
}

impl Distribution {
    /// The standard deviation of the Weibull law of `scale` λ and `shape` k:
    /// `λ·√(Γ(1 + 2/k) − Γ(1 + 1/k)²)`.
    pub fn weibull_std_dev(scale: f64, shape: f64) -> f64 {
        let g1 = libm::tgamma(1.0 + 1.0 / shape);
        scale * (libm::tgamma(1.0 + 2.0 / shape) - g1 * g1).max(0.0).sqrt()
    }

    /// The Weibull law with this `mean` and `std_dev` (both > 0): its coefficient of variation
    /// `σ/μ = √(Γ(1 + 2/k)/Γ(1 + 1/k)² − 1)` falls monotonically with the shape `k`, which is
    /// found by bisection on `ln k` over `[0.2, 200]` (clamped there), then
    /// `λ = μ/Γ(1 + 1/k)`. `None` unless both are positive and finite.
    pub fn weibull_with(mean: f64, std_dev: f64) -> Option<Self> {
        if !(mean > 0.0 && std_dev > 0.0 && mean.is_finite() && std_dev.is_finite()) {
            return None;
        }
        let cv = std_dev / mean;
        let cv_of = |k: f64| Self::weibull_std_dev(1.0, k) / libm::tgamma(1.0 + 1.0 / k);
        let (mut lo, mut hi) = (0.2f64.ln(), 200f64.ln());
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if cv_of(mid.exp()) > cv {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let shape = (0.5 * (lo + hi)).exp();
        Some(Distribution::Weibull {
            scale: mean / libm::tgamma(1.0 + 1.0 / shape),
            shape,
        })
    }
}

/// How the samples fill the input space.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Sampling {
    /// Independent draws (plain Monte Carlo). Default.
    #[default]
    MonteCarlo,
    /// Latin hypercube over the study's sample count (see the module doc).
    LatinHypercube,
}

/// Xored into the seed for the Latin-hypercube permutation keys, so that they come from
/// streams other than the samples' ones.
pub const LHS_KEY_SALT: u64 = 0x4c48_535f_5045_524d;

/// Rounds of the Feistel permutation.
const FEISTEL_ROUNDS: usize = 6;

/// SplitMix64's output function (Steele, Lea & Flood 2014).
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A keyed permutation of `[0, n)` (see the module doc).
#[derive(Clone, Debug)]
struct Permutation {
    n: u64,
    half_bits: u32,
    keys: [u64; FEISTEL_ROUNDS],
}

impl Permutation {
    fn new(n: u64, seed: u64, dimension: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ LHS_KEY_SALT);
        rng.set_stream(dimension);
        let mut keys = [0; FEISTEL_ROUNDS];
        for k in &mut keys {
            *k = rng.next_u64();
        }
        // Smallest b with 4^b ≥ n (b ≥ 1).
        let bits = 64 - n.saturating_sub(1).leading_zeros();
        let half_bits = bits.div_ceil(2).max(1);
        Self { n, half_bits, keys }
    }

    fn feistel(&self, x: u64) -> u64 {
        let mask = (1u64 << self.half_bits) - 1;
        let (mut l, mut r) = (x >> self.half_bits, x & mask);
        for k in self.keys {
            let f = splitmix64(r ^ k) & mask;
            (l, r) = (r, l ^ f);
        }
        (l << self.half_bits) | r
    }

    /// `π(i)` for `i < n`, by cycle walking.
    fn apply(&self, i: u64) -> u64 {
        let mut x = self.feistel(i);
        while x >= self.n {
            x = self.feistel(x);
        }
        x
    }
}

/// Draws the inputs of any sample of a study.
#[derive(Clone, Debug)]
pub struct Sampler {
    distributions: Vec<Distribution>,
    samples: u64,
    seed: u64,
    sampling: Sampling,
    permutations: Vec<Permutation>,
}

impl Sampler {
    /// A sampler of `samples` samples (the LHS strata count) with the given seed. The
    /// distributions must have passed [`Distribution::check`].
    pub fn new(
        distributions: Vec<Distribution>,
        samples: u64,
        seed: u64,
        sampling: Sampling,
    ) -> Self {
        let permutations = match sampling {
            Sampling::MonteCarlo => Vec::new(),
            Sampling::LatinHypercube => (0..distributions.len() as u64)
                .map(|k| Permutation::new(samples.max(1), seed, k))
                .collect(),
        };
        Self {
            distributions,
            samples,
            seed,
            sampling,
            permutations,
        }
    }

    /// Sample `index`'s uniforms in `(0, 1)`, one per dimension (the values before `F⁻¹`).
    pub fn uniforms(&self, index: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(index);
        (0..self.distributions.len())
            .map(|k| {
                let v = ((rng.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64);
                match self.sampling {
                    Sampling::MonteCarlo => v,
                    Sampling::LatinHypercube => {
                        let stratum = self.permutations[k].apply(index % self.samples.max(1));
                        (stratum as f64 + v) / self.samples.max(1) as f64
                    }
                }
            })
            .collect()
    }

    /// Sample `index`'s input values, in the spec's order.
    pub fn values(&self, index: u64) -> Vec<f64> {
        self.uniforms(index)
            .into_iter()
            .zip(&self.distributions)
            .map(|(u, d)| d.quantile(u))
            .collect()
    }

    /// Number of dimensions.
    pub fn dimensions(&self) -> usize {
        self.distributions.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn moments(v: &[f64]) -> (f64, f64) {
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        (
            m,
            v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0),
        )
    }

    #[test]
    fn uniform_sample_mean_and_variance_match_the_formulas() {
        let d = Distribution::Uniform {
            lower: 2.0,
            upper: 5.0,
        };
        let s = Sampler::new(vec![d], 100_000, 42, Sampling::MonteCarlo);
        let v: Vec<f64> = (0..100_000).map(|i| s.values(i)[0]).collect();
        let (m, var) = moments(&v);
        // Mean 3.5, variance 9/12 = 0.75; the sample mean's standard error is 0.0027.
        assert!((m - 3.5).abs() < 0.011, "{m}");
        assert!((var - 0.75).abs() < 0.01, "{var}");
        assert!(v.iter().all(|x| (2.0..=5.0).contains(x)));
    }

    #[test]
    fn every_distribution_has_its_mean() {
        let ds = [
            Distribution::Normal {
                mean: 10.0,
                std_dev: 2.0,
            },
            Distribution::TruncatedNormal {
                mean: 0.0,
                std_dev: 1.0,
                lower: -0.5,
                upper: 2.0,
            },
            Distribution::LogNormal {
                mu: 0.1,
                sigma: 0.3,
            },
            Distribution::Triangular {
                lower: 1.0,
                mode: 1.5,
                upper: 4.0,
            },
            Distribution::Weibull {
                scale: 4.0,
                shape: 2.0,
            },
            Distribution::List(vec![1.0, 2.0, 6.0]),
        ];
        for d in ds {
            d.check().unwrap();
            let s = Sampler::new(vec![d.clone()], 20_000, 7, Sampling::LatinHypercube);
            let v: Vec<f64> = (0..20_000).map(|i| s.values(i)[0]).collect();
            let (m, _) = moments(&v);
            assert!(
                (m - d.mean()).abs() < 2e-3 * d.mean().abs().max(1.0),
                "{d:?}: {m}"
            );
        }
        let tn = Distribution::TruncatedNormal {
            mean: 0.0,
            std_dev: 1.0,
            lower: -0.5,
            upper: 2.0,
        };
        assert!((tn.quantile(1e-300) + 0.5).abs() < 1e-12);
        assert!((tn.quantile(1.0 - 1e-16) - 2.0).abs() < 1e-9);
        // The Rayleigh law (k = 2): mean λ·√π/2, median λ·√(ln 2).
        let w = Distribution::Weibull {
            scale: 4.0,
            shape: 2.0,
        };
        assert!((w.mean() - 2.0 * std::f64::consts::PI.sqrt()).abs() < 1e-12);
        assert!((w.quantile(0.5) - 4.0 * std::f64::consts::LN_2.sqrt()).abs() < 1e-12);
        let e = Distribution::Weibull {
            scale: 4.0,
            shape: -1.0,
        };
        assert_eq!(e.check().unwrap_err().0, "shape");
        let Some(Distribution::Weibull { scale, shape }) = Distribution::weibull_with(3.0, 1.2)
        else {
            panic!("no fit");
        };
        let fitted = Distribution::Weibull { scale, shape };
        assert!((fitted.mean() - 3.0).abs() < 1e-9, "{fitted:?}");
        assert!((Distribution::weibull_std_dev(scale, shape) - 1.2).abs() < 1e-9);
    }

    #[test]
    fn latin_hypercube_hits_every_stratum_once_per_dimension() {
        let d = Distribution::Uniform {
            lower: 0.0,
            upper: 1.0,
        };
        for n in [1u64, 2, 3, 17, 1000, 4097] {
            let s = Sampler::new(
                vec![d.clone(), d.clone(), d.clone()],
                n,
                3,
                Sampling::LatinHypercube,
            );
            for k in 0..3 {
                let mut hit = vec![0u32; n as usize];
                for i in 0..n {
                    let u = s.uniforms(i)[k];
                    hit[(u * n as f64) as usize] += 1;
                }
                assert!(hit.iter().all(|&h| h == 1), "n {n}, dimension {k}");
            }
        }
        // The dimensions are permuted differently.
        let s = Sampler::new(vec![d.clone(), d], 100, 3, Sampling::LatinHypercube);
        let same = (0..100)
            .filter(|&i| {
                let u = s.uniforms(i);
                (u[0] * 100.0) as u64 == (u[1] * 100.0) as u64
            })
            .count();
        assert!(same < 10, "{same}");
    }

    #[test]
    fn samples_are_reproducible_alone_and_seeds_differ() {
        let d = Distribution::Normal {
            mean: 0.0,
            std_dev: 1.0,
        };
        let a = Sampler::new(
            vec![d.clone(), d.clone()],
            1000,
            9,
            Sampling::LatinHypercube,
        );
        let b = Sampler::new(
            vec![d.clone(), d.clone()],
            1000,
            9,
            Sampling::LatinHypercube,
        );
        assert_eq!(a.values(731), b.values(731));
        let c = Sampler::new(vec![d.clone(), d], 1000, 10, Sampling::LatinHypercube);
        assert_ne!(a.values(731), c.values(731));
    }

    #[test]
    fn bad_parameters_name_their_field() {
        let e = Distribution::Normal {
            mean: 1.0,
            std_dev: 0.0,
        }
        .check()
        .unwrap_err();
        assert_eq!(e.0, "std_dev");
        let e = Distribution::Triangular {
            lower: 0.0,
            mode: 3.0,
            upper: 2.0,
        }
        .check()
        .unwrap_err();
        assert_eq!(e.0, "mode");
        let e = Distribution::TruncatedNormal {
            mean: 0.0,
            std_dev: 1.0,
            lower: 40.0,
            upper: 41.0,
        }
        .check()
        .unwrap_err();
        assert_eq!(e.0, "lower");
        assert!(Distribution::List(vec![]).check().is_err());
        assert!(Distribution::List(vec![1.0, f64::NAN]).check().is_err());
        assert!(
            Distribution::Uniform {
                lower: 1.0,
                upper: f64::INFINITY
            }
            .check()
            .is_err()
        );
    }
}
