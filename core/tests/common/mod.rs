//! Helpers shared by the integration tests of the core: a deterministic
//! PRNG and an adaptive Gauss–Kronrod quadrature (independent of the code
//! under test).
#![allow(dead_code)]

/// SplitMix64: a small deterministic PRNG, so the random states are the same
/// on every run.
pub struct SplitMix(pub u64);
impl SplitMix {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 {
            1.0
        } else {
            -1.0
        }
    }
}

// ------------------------------------------------- adaptive quadrature

/// 15-point Kronrod nodes on [−1, 1] (non-negative half, QUADPACK `qk15`).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights for `XGK`.
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// 7-point Gauss weights, for the odd-indexed nodes `XGK[1], XGK[3], XGK[5], XGK[7]`.
const WG: [f64; 4] =
    [0.129_484_966_168_869_7, 0.279_705_391_489_276_7, 0.381_830_050_505_118_9, 0.417_959_183_673_469_4];

/// Adaptive G7/K15 quadrature of an `N`-vector integrand on [a, b] to an
/// absolute tolerance `tol` (max over components of `|K15 − G7|`), bisecting
/// at most `depth` times.
pub fn gauss_kronrod<const N: usize>(f: &dyn Fn(f64) -> [f64; N], a: f64, b: f64, tol: f64, depth: u32) -> [f64; N] {
    let half = 0.5 * (b - a);
    let mid = 0.5 * (a + b);
    let mut k = [0.0; N];
    let mut g = [0.0; N];
    for i in 0..8 {
        let nodes: &[f64] = if i == 7 { &[0.0] } else { &[-XGK[i], XGK[i]] };
        for &x in nodes {
            let v = f(mid + half * x);
            for c in 0..N {
                k[c] += WGK[i] * v[c];
                if i % 2 == 1 {
                    g[c] += WG[i / 2] * v[c];
                }
            }
        }
    }
    let k = k.map(|v| v * half);
    let g = g.map(|v| v * half);
    let err = k.iter().zip(g.iter()).map(|(k, g)| (k - g).abs()).fold(0.0, f64::max);
    if err <= tol || depth == 0 {
        assert!(err <= tol.max(1e-30) * 1e3, "quadrature did not converge: err {err}, tol {tol}");
        return k;
    }
    let l = gauss_kronrod(f, a, mid, 0.5 * tol, depth - 1);
    let r = gauss_kronrod(f, mid, b, 0.5 * tol, depth - 1);
    core::array::from_fn(|c| l[c] + r[c])
}

/// `∫₀^{2π} f(θ) dθ` of an integrand with kinks at the zeros of
/// `a sin θ − b cos θ` (the sign changes of a short-bearing pressure, where
/// the π-film cuts it), by [`gauss_kronrod`] on the pieces between them, to
/// `1e-13` of the integral's scale (a 4096-point midpoint sum of
/// `Σ_c |f_c|`).
pub fn around_the_film<const N: usize>(f: &dyn Fn(f64) -> [f64; N], a: f64, b: f64) -> [f64; N] {
    use std::f64::consts::PI;
    let mut cuts = vec![0.0, 2.0 * PI];
    if a != 0.0 || b != 0.0 {
        let th0 = b.atan2(a).rem_euclid(2.0 * PI);
        cuts.push(th0);
        cuts.push((th0 + PI).rem_euclid(2.0 * PI));
    }
    cuts.sort_by(|p, q| p.partial_cmp(q).unwrap());
    let n = 4096;
    let scale: f64 =
        (0..n).map(|i| f((i as f64 + 0.5) * 2.0 * PI / n as f64).iter().map(|v| v.abs()).sum::<f64>()).sum::<f64>()
            * 2.0
            * PI
            / n as f64;
    let tol = 1e-13 * scale;
    let mut total = [0.0; N];
    for w in cuts.windows(2) {
        if w[1] > w[0] {
            let part = gauss_kronrod(f, w[0], w[1], tol * (w[1] - w[0]) / (2.0 * PI), 40);
            for c in 0..N {
                total[c] += part[c];
            }
        }
    }
    total
}
