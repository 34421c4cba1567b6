//! A deterministic CMA-ES: the covariance-matrix-adaptation evolution strategy with weighted
//! recombination, cumulative step-size adaptation and rank-one plus rank-μ covariance updates,
//! as given in Hansen, "The CMA Evolution Strategy: A Tutorial" (2016, arXiv:1604.00772),
//! Table 1 and Fig. 7 (the default strategy parameters are taken from there unchanged).
//!
//! The search runs in the unit box `[0, 1]ⁿ`. A sample outside the box is evaluated at its
//! projection onto the box plus a quadratic penalty on its distance from it (the "repair and
//! penalise" handling of the tutorial's appendix), so the best point found is always inside.
//! Random numbers come from SplitMix64 (Steele, Lea & Flood 2014) with a fixed seed and
//! Box–Muller normals; the eigen-decomposition of the covariance matrix is by cyclic Jacobi
//! rotations; all transcendental math goes through `libm`. The same seed and objective give the
//! same search, bit for bit, on every run and on any number of threads: a generation's samples
//! are drawn before any is evaluated and their values are gathered by index.

// The matrix updates are written by row and column index, as the tutorial writes them.
#![allow(clippy::needless_range_loop)]

/// SplitMix64: a 64-bit state, one multiply-xorshift mix per output.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    spare: Option<f64>,
}

impl Rng {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Rng {
            state: seed,
            spare: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in the open interval (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal, by the Box–Muller transform (the second value of a pair is kept).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = libm::sqrt(-2.0 * libm::log(self.uniform()));
        let phi = 2.0 * core::f64::consts::PI * self.uniform();
        self.spare = Some(r * libm::sin(phi));
        r * libm::cos(phi)
    }
}

/// Settings of one search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Initial step size σ, in box units. Default 0.3.
    pub sigma0: f64,
    /// Population size λ; 0 for the default `4 + ⌊3 ln n⌋`.
    pub population: usize,
    /// Stop after this many objective evaluations. Default 2000.
    pub max_evals: usize,
    /// Stop when σ times the largest axis of the covariance falls below this (box units).
    /// Default 1e-3.
    pub tol_x: f64,
    /// Stop when the best value of the last 10 + ⌈30 n / λ⌉ generations spans less than this.
    /// Default 1e-6.
    pub tol_fun: f64,
    /// Seed of the random numbers.
    pub seed: u64,
    /// Evaluate each generation on this many threads (1: in the caller's thread).
    pub threads: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            sigma0: 0.3,
            population: 0,
            max_evals: 2000,
            tol_x: 1e-3,
            tol_fun: 1e-6,
            seed: 1,
            threads: 1,
        }
    }
}

/// The result of a search.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Best point found, inside the unit box.
    pub x: Vec<f64>,
    /// Objective value there.
    pub value: f64,
    /// Objective evaluations used.
    pub evals: usize,
    /// Generations run.
    pub generations: usize,
}

/// Weight of the penalty on a sample's squared distance outside the box.
const BOX_PENALTY: f64 = 10.0;

/// Evaluates `f` at every point, on up to `threads` threads, values in point order.
pub fn evaluate_all<F>(f: &F, points: &[Vec<f64>], threads: usize) -> Vec<f64>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    let threads = threads.clamp(1, points.len().max(1));
    if threads == 1 {
        return points.iter().map(|p| f(p)).collect();
    }
    let mut values = vec![0.0; points.len()];
    let chunk = points.len().div_ceil(threads);
    std::thread::scope(|s| {
        for (ps, vs) in points.chunks(chunk).zip(values.chunks_mut(chunk)) {
            s.spawn(move || {
                for (p, v) in ps.iter().zip(vs.iter_mut()) {
                    *v = f(p);
                }
            });
        }
    });
    values
}

/// Minimises `f` over the unit box from `x0` (see the module doc).
pub fn minimize<F>(f: &F, x0: &[f64], s: &Settings) -> Outcome
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    let n = x0.len();
    let mut rng = Rng::new(s.seed);
    let lambda = if s.population > 0 {
        s.population.max(2)
    } else {
        4 + libm::floor(3.0 * libm::log(n as f64)) as usize
    };
    let mu = lambda / 2;
    let raw: Vec<f64> = (0..mu)
        .map(|i| libm::log(mu as f64 + 0.5) - libm::log(i as f64 + 1.0))
        .collect();
    let wsum: f64 = raw.iter().sum();
    let w: Vec<f64> = raw.iter().map(|v| v / wsum).collect();
    let mu_eff = 1.0 / w.iter().map(|v| v * v).sum::<f64>();
    let nf = n as f64;
    let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
    let d_sigma = 1.0 + 2.0 * (libm::sqrt((mu_eff - 1.0) / (nf + 1.0)) - 1.0).max(0.0) + c_sigma;
    let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
    let c_1 = 2.0 / ((nf + 1.3) * (nf + 1.3) + mu_eff);
    let c_mu =
        (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0) * (nf + 2.0) + mu_eff));
    let chi_n = libm::sqrt(nf) * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));

    let mut mean: Vec<f64> = x0.iter().map(|v| v.clamp(0.0, 1.0)).collect();
    let mut sigma = s.sigma0;
    let mut p_sigma = vec![0.0; n];
    let mut p_c = vec![0.0; n];
    let mut c = identity(n);
    let mut b = identity(n);
    let mut d = vec![1.0; n];
    let mut inv_sqrt_c = identity(n);
    let mut eigen_age = 0usize;

    let project = |x: &[f64]| -> (Vec<f64>, f64) {
        let mut out = 0.0;
        let p = x
            .iter()
            .map(|&v| {
                let q = v.clamp(0.0, 1.0);
                out += (v - q) * (v - q);
                q
            })
            .collect();
        (p, out)
    };
    let mut best_x = mean.clone();
    let mut best = f(&best_x);
    let mut evals = 1;
    let mut history: Vec<f64> = Vec::new();
    let window = 10 + (30 * n).div_ceil(lambda);
    let mut generation = 0;
    while evals + lambda <= s.max_evals {
        generation += 1;
        // Sample: y = B D z, x = m + σ y.
        let mut ys = Vec::with_capacity(lambda);
        let mut xs = Vec::with_capacity(lambda);
        let mut inside = Vec::with_capacity(lambda);
        let mut outside = Vec::with_capacity(lambda);
        for _ in 0..lambda {
            let z: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
            let y: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| b[i][j] * d[j] * z[j]).sum())
                .collect();
            let x: Vec<f64> = (0..n).map(|i| mean[i] + sigma * y[i]).collect();
            let (p, o) = project(&x);
            ys.push(y);
            xs.push(x);
            inside.push(p);
            outside.push(o);
        }
        let values = evaluate_all(f, &inside, s.threads);
        evals += lambda;
        let mut order: Vec<usize> = (0..lambda).collect();
        let fitness: Vec<f64> = values
            .iter()
            .zip(&outside)
            .map(|(v, o)| v + BOX_PENALTY * o)
            .collect();
        order.sort_by(|&i, &j| fitness[i].total_cmp(&fitness[j]).then(i.cmp(&j)));
        for (k, v) in values.iter().enumerate() {
            if *v < best {
                best = *v;
                best_x = inside[k].clone();
            }
        }
        history.push(fitness[order[0]]);

        // Recombination: m ← m + σ Σ wᵢ y_{i:λ}.
        let mut y_w = vec![0.0; n];
        for (k, &i) in order.iter().take(mu).enumerate() {
            for (a, y) in y_w.iter_mut().zip(&ys[i]) {
                *a += w[k] * y;
            }
        }
        for (m, y) in mean.iter_mut().zip(&y_w) {
            *m += sigma * y;
        }
        // Step-size path: p_σ ← (1 − c_σ) p_σ + √(c_σ (2 − c_σ) μ_eff) C^(−1/2) y_w.
        let cs = libm::sqrt(c_sigma * (2.0 - c_sigma) * mu_eff);
        for i in 0..n {
            let v: f64 = (0..n).map(|j| inv_sqrt_c[i][j] * y_w[j]).sum();
            p_sigma[i] = (1.0 - c_sigma) * p_sigma[i] + cs * v;
        }
        let ps_norm = libm::sqrt(p_sigma.iter().map(|v| v * v).sum());
        let g = generation as f64;
        let h_sigma = ps_norm / libm::sqrt(1.0 - libm::pow(1.0 - c_sigma, 2.0 * g))
            < (1.4 + 2.0 / (nf + 1.0)) * chi_n;
        let cc = libm::sqrt(c_c * (2.0 - c_c) * mu_eff);
        for i in 0..n {
            p_c[i] = (1.0 - c_c) * p_c[i] + if h_sigma { cc * y_w[i] } else { 0.0 };
        }
        // Covariance: rank-one and rank-μ updates.
        let delta_h = if h_sigma { 0.0 } else { c_c * (2.0 - c_c) };
        for i in 0..n {
            for j in 0..=i {
                let mut rank_mu = 0.0;
                for (k, &idx) in order.iter().take(mu).enumerate() {
                    rank_mu += w[k] * ys[idx][i] * ys[idx][j];
                }
                let v = (1.0 - c_1 - c_mu) * c[i][j]
                    + c_1 * (p_c[i] * p_c[j] + delta_h * c[i][j])
                    + c_mu * rank_mu;
                c[i][j] = v;
                c[j][i] = v;
            }
        }
        // Step size: σ ← σ exp((c_σ / d_σ)(‖p_σ‖ / E‖N(0, I)‖ − 1)).
        sigma *= libm::exp((c_sigma / d_sigma) * (ps_norm / chi_n - 1.0)).min(1e3);
        // Decompose C every few generations (the tutorial's lazy update).
        eigen_age += 1;
        if eigen_age as f64 >= lambda as f64 / ((c_1 + c_mu) * nf * 10.0) {
            eigen_age = 0;
            let (vals, vecs) = jacobi_eigen(&c);
            b = vecs;
            d = vals.iter().map(|&v| libm::sqrt(v.max(1e-20))).collect();
            for i in 0..n {
                for j in 0..n {
                    inv_sqrt_c[i][j] = (0..n).map(|k| b[i][k] * b[j][k] / d[k]).sum();
                }
            }
        }
        let axis = d.iter().fold(0.0f64, |m, &v| m.max(v));
        if sigma * axis < s.tol_x {
            break;
        }
        if history.len() >= window {
            let recent = &history[history.len() - window..];
            let hi = recent.iter().fold(f64::MIN, |m, &v| m.max(v));
            let lo = recent.iter().fold(f64::MAX, |m, &v| m.min(v));
            if hi - lo < s.tol_fun {
                break;
            }
        }
    }
    Outcome {
        x: best_x,
        value: best,
        evals,
        generations: generation,
    }
}

fn identity(n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect()
}

/// Eigenvalues and eigenvectors (columns) of the symmetric matrix `a` by cyclic Jacobi
/// rotations (Golub & Van Loan, "Matrix Computations", §8.5).
pub fn jacobi_eigen(a: &[Vec<f64>]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = a.len();
    let mut m: Vec<Vec<f64>> = a.to_vec();
    let mut v = identity(n);
    for _sweep in 0..50 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i][j] * m[i][j])
            .sum();
        let scale: f64 = (0..n).map(|i| m[i][i] * m[i][i]).sum::<f64>().max(1e-300);
        if off <= 1e-30 * scale {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if m[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                let t = theta.signum() / (theta.abs() + libm::sqrt(theta * theta + 1.0));
                let t = if theta == 0.0 { 1.0 } else { t };
                let cs = 1.0 / libm::sqrt(t * t + 1.0);
                let sn = t * cs;
                for k in 0..n {
                    let (mkp, mkq) = (m[k][p], m[k][q]);
                    m[k][p] = cs * mkp - sn * mkq;
                    m[k][q] = sn * mkp + cs * mkq;
                }
                for k in 0..n {
                    let (mpk, mqk) = (m[p][k], m[q][k]);
                    m[p][k] = cs * mpk - sn * mqk;
                    m[q][k] = sn * mpk + cs * mqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k][p], v[k][q]);
                    v[k][p] = cs * vkp - sn * vkq;
                    v[k][q] = sn * vkp + cs * vkq;
                }
            }
        }
    }
    ((0..n).map(|i| m[i][i]).collect(), v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normals_have_unit_variance_and_zero_mean() {
        let mut r = Rng::new(7);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| r.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        // atol of a sample mean and variance of 20 000 draws: about 4 standard errors.
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 1.0).abs() < 0.04, "{var}");
    }

    #[test]
    fn jacobi_diagonalises_a_symmetric_matrix() {
        let a = vec![
            vec![4.0, 1.0, 0.5],
            vec![1.0, 3.0, -0.7],
            vec![0.5, -0.7, 2.0],
        ];
        let (vals, vecs) = jacobi_eigen(&a);
        for k in 0..3 {
            for i in 0..3 {
                let av: f64 = (0..3).map(|j| a[i][j] * vecs[j][k]).sum();
                assert!((av - vals[k] * vecs[i][k]).abs() < 1e-10);
            }
        }
        let trace: f64 = vals.iter().sum();
        assert!((trace - 9.0).abs() < 1e-10);
    }

    /// A rotated, badly scaled ellipsoid with its minimum inside the box.
    fn ellipsoid(x: &[f64]) -> f64 {
        let u = x[0] - 0.3 + 0.5 * (x[1] - 0.6);
        let v = x[1] - 0.6;
        let w = x[2] - 0.45;
        u * u + 100.0 * v * v + 10.0 * w * w
    }

    #[test]
    fn finds_the_minimum_of_an_ellipsoid_and_respects_the_box() {
        let s = Settings {
            max_evals: 3000,
            tol_x: 1e-7,
            tol_fun: 1e-14,
            ..Settings::default()
        };
        let out = minimize(&ellipsoid, &[0.9, 0.1, 0.9], &s);
        assert!(out.value < 1e-8, "{out:?}");
        assert!((out.x[0] - 0.3).abs() < 1e-3 && (out.x[1] - 0.6).abs() < 1e-3);
        // A minimum outside the box is found on its face.
        let outside = |x: &[f64]| (x[0] - 1.5) * (x[0] - 1.5) + (x[1] - 0.2) * (x[1] - 0.2);
        let out = minimize(&outside, &[0.5, 0.5], &s);
        assert!((out.x[0] - 1.0).abs() < 1e-4 && (out.x[1] - 0.2).abs() < 1e-3);
        assert!(out.x.iter().all(|v| (0.0..=1.0).contains(v)));
    }

    #[test]
    fn the_same_seed_gives_the_same_search_on_any_number_of_threads() {
        let one = minimize(&ellipsoid, &[0.5; 3], &Settings::default());
        let two = minimize(
            &ellipsoid,
            &[0.5; 3],
            &Settings {
                threads: 2,
                ..Settings::default()
            },
        );
        assert_eq!(one, two);
        let other = minimize(
            &ellipsoid,
            &[0.5; 3],
            &Settings {
                seed: 2,
                ..Settings::default()
            },
        );
        assert_ne!(one.x, other.x);
    }
}
