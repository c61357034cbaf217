//! Linear analyses of `M ü + (C + Ω G) u̇ + K u = f`: the generalised
//! eigenproblem, natural frequencies, damped modes with their whirl, and the
//! steady unbalance response.
//!
//! The bottom of the harness's chain: plain matrices in, numbers out, no
//! knowledge of the rotor, so that the model (`full`), the reduction and
//! the analyses built on them can all use it.

use nalgebra::linalg::balancing::balance_parlett_reinsch;
use nalgebra::linalg::Hessenberg;
use nalgebra::{Complex, DMatrix, DVector, SymmetricEigen};

/// Symmetric-definite generalised eigenproblem `K φ = ω² M φ` by Cholesky
/// of `M`: eigenvalues ascending, mass-normalised vectors with their largest
/// component positive (a deterministic sign).
pub fn generalized_eigen(k: &DMatrix<f64>, m: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let l = m.clone().cholesky().expect("mass matrix is positive definite").l();
    let l_inv = l.clone().try_inverse().expect("Cholesky factor is invertible");
    let a = &l_inv * k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&x, &y| eig.eigenvalues[x].total_cmp(&eig.eigenvalues[y]));
    let vectors = l_inv.transpose() * &eig.eigenvectors;
    let mut sorted = DMatrix::zeros(k.nrows(), order.len());
    let mut values = Vec::with_capacity(order.len());
    for (c, &o) in order.iter().enumerate() {
        let mut v = vectors.column(o).into_owned();
        let imax = v.iamax();
        if v[imax] < 0.0 {
            v = -v;
        }
        sorted.set_column(c, &v);
        values.push(eig.eigenvalues[o]);
    }
    (values, sorted)
}

/// Undamped natural frequencies at rest, Hz, ascending (`K φ = ω² M φ`).
pub fn natural_frequencies_hz(mass: &DMatrix<f64>, stiffness: &DMatrix<f64>) -> Vec<f64> {
    generalized_eigen(stiffness, mass).0.into_iter().map(|w2| w2.max(0.0).sqrt() / std::f64::consts::TAU).collect()
}

/// Distinct values of an ascending list: values within `rel` of the previous
/// kept one are taken as the same (the x and y twins of an isotropic rotor).
pub fn distinct(values: &[f64], rel: f64) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for &v in values {
        if out.last().is_none_or(|&last| (v - last).abs() > rel * v.abs().max(1e-300)) {
            out.push(v);
        }
    }
    out
}

/// A damped mode of the linear rotor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode {
    /// Damped natural frequency, Hz (≥ 0).
    pub frequency_hz: f64,
    /// Damping ratio `−Re λ / |λ|`.
    pub damping_ratio: f64,
}

/// Damped modes at speed `speed` (rad/s), one per conjugate pair, ascending
/// in frequency. The eigenvalues `λ` of the first-order form are found as
/// the reciprocals of those of its inverse,
/// `B = [[−K⁻¹(C + ΩG), −K⁻¹M], [I, 0]]` (`B x = x/λ`): the low modes that
/// matter are then the *largest* eigenvalues, which the QR algorithm gets to
/// full relative precision, instead of the smallest of a matrix whose range
/// spans the mesh's highest frequencies. Needs a regular (supported) `K`.
pub fn damped_modes(m: &DMatrix<f64>, c: &DMatrix<f64>, g: &DMatrix<f64>, k: &DMatrix<f64>, speed: f64) -> Vec<Mode> {
    let mut modes: Vec<Mode> = eigenvalues(&inverse_first_order(m, c, g, k, speed))
        .iter()
        .filter(|mu| mu.norm() > 0.0)
        .map(|mu| mu.inv())
        .filter(|l| l.im > 1e-9 * l.norm())
        .map(|l| Mode { frequency_hz: l.im / std::f64::consts::TAU, damping_ratio: -l.re / l.norm() })
        .collect();
    modes.sort_by(|x, y| x.frequency_hz.total_cmp(&y.frequency_hz));
    modes
}

/// QR iterations allowed for each eigenvalue, per row of the matrix (at
/// least 10 rows), as LAPACK's `dlahqr` allows: `30 · max(10, n)`.
pub const QR_ITERATIONS_PER_ROW: usize = 30;

/// The eigenvalues of `b`: balanced (a diagonal similarity that gives its
/// rows and columns comparable norms, as LAPACK's `dgeev` does), reduced to
/// Hessenberg form, then [`hessenberg_eigenvalues`]. Panics, naming the
/// size, in the unlikely case that the QR iteration does not converge.
fn eigenvalues(b: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let n = b.nrows();
    let mut balanced = b.clone();
    // Balancing scales by powers of two until the norms settle: only for
    // finite entries (an infinite norm never settles).
    if balanced.iter().all(|v| v.is_finite()) {
        balance_parlett_reinsch(&mut balanced);
    }
    let h = Hessenberg::new(balanced).unpack_h();
    hessenberg_eigenvalues(h).unwrap_or_else(|| {
        panic!(
            "the QR iteration found no eigenvalue of the {n} × {n} first-order matrix in {} iterations",
            QR_ITERATIONS_PER_ROW * n.max(10)
        )
    })
}

/// The eigenvalues of the upper Hessenberg matrix `a` by the implicit
/// double-shift QR iteration of EISPACK's `hqr` (Francis; Wilkinson and
/// Reinsch, *Handbook for Automatic Computation* II/14), with an exceptional
/// shift after every 10 iterations without a deflation and LAPACK's budget
/// of [`QR_ITERATIONS_PER_ROW`] `· max(10, n)` iterations an eigenvalue
/// (`None` beyond). A subdiagonal entry is neglected when it is below the
/// rounding of its diagonal neighbours or of the matrix's norm (a backward
/// error of `ε ‖A‖` either way).
///
/// nalgebra's `Schur` has no exceptional shifts (and `complex_eigenvalues`
/// no bound on its iterations): it cycled for ever on the first-order
/// matrices of rotors whose films and elements span many decades, where the
/// high modes are a cluster of eigenvalues of `B` near zero.
pub fn hessenberg_eigenvalues(mut a: DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let n = a.nrows();
    let mut out = vec![Complex::new(0.0, 0.0); n];
    let norm: f64 = (0..n).map(|i| (i.saturating_sub(1)..n).map(|j| a[(i, j)].abs()).sum::<f64>()).sum();
    let (mut t, mut its) = (0.0, 0);
    let mut nn = n as isize - 1;
    while nn >= 0 {
        let e = nn as usize;
        // The lowest l above which the subdiagonal is negligible.
        let mut l = e;
        while l >= 1 {
            let mut s = a[(l - 1, l - 1)].abs() + a[(l, l)].abs();
            if s == 0.0 {
                s = norm;
            }
            if a[(l, l - 1)].abs() + s == s || a[(l, l - 1)].abs() <= f64::EPSILON * norm {
                a[(l, l - 1)] = 0.0;
                break;
            }
            l -= 1;
        }
        let x = a[(e, e)];
        if l == e {
            out[e] = Complex::new(x + t, 0.0);
            (nn, its) = (nn - 1, 0);
            continue;
        }
        let y = a[(e - 1, e - 1)];
        let w = a[(e, e - 1)] * a[(e - 1, e)];
        if l == e - 1 {
            // A 2 × 2 block: two real roots or a conjugate pair.
            let p = 0.5 * (y - x);
            let q = p * p + w;
            let z = q.abs().sqrt();
            let x = x + t;
            if q >= 0.0 {
                let z = p + z.copysign(p);
                out[e - 1] = Complex::new(x + z, 0.0);
                out[e] = Complex::new(if z != 0.0 { x - w / z } else { x + z }, 0.0);
            } else {
                out[e - 1] = Complex::new(x + p, z);
                out[e] = Complex::new(x + p, -z);
            }
            (nn, its) = (nn - 2, 0);
            continue;
        }
        if its == QR_ITERATIONS_PER_ROW * n.max(10) {
            return None;
        }
        let (mut x, mut y, mut w) = (x, y, w);
        if its > 0 && its % 10 == 0 {
            // Exceptional shift.
            t += x;
            for i in 0..=e {
                a[(i, i)] -= x;
            }
            let s = a[(e, e - 1)].abs() + a[(e - 1, e - 2)].abs();
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
        }
        its += 1;
        // Two consecutive small subdiagonal entries: where the step starts.
        let mut m = e - 2;
        let (mut p, mut q, mut r);
        loop {
            let z = a[(m, m)];
            let (rr, ss) = (x - z, y - z);
            p = (rr * ss - w) / a[(m + 1, m)] + a[(m, m + 1)];
            q = a[(m + 1, m + 1)] - z - rr - ss;
            r = a[(m + 2, m + 1)];
            let s = p.abs() + q.abs() + r.abs();
            (p, q, r) = (p / s, q / s, r / s);
            if m == l {
                break;
            }
            let u = a[(m, m - 1)].abs() * (q.abs() + r.abs());
            let v = p.abs() * (a[(m - 1, m - 1)].abs() + z.abs() + a[(m + 1, m + 1)].abs());
            if u + v == v {
                break;
            }
            m -= 1;
        }
        for i in m + 2..=e {
            a[(i, i - 2)] = 0.0;
            if i != m + 2 {
                a[(i, i - 3)] = 0.0;
            }
        }
        // The double QR step on rows and columns l..=e.
        for k in m..e {
            if k != m {
                p = a[(k, k - 1)];
                q = a[(k + 1, k - 1)];
                r = if k != e - 1 { a[(k + 2, k - 1)] } else { 0.0 };
                x = p.abs() + q.abs() + r.abs();
                if x != 0.0 {
                    (p, q, r) = (p / x, q / x, r / x);
                }
            }
            let s = (p * p + q * q + r * r).sqrt().copysign(p);
            if s == 0.0 {
                continue;
            }
            if k == m {
                if l != m {
                    a[(k, k - 1)] = -a[(k, k - 1)];
                }
            } else {
                a[(k, k - 1)] = -s * x;
            }
            p += s;
            x = p / s;
            y = q / s;
            let z = r / s;
            q /= p;
            r /= p;
            for j in k..=e {
                let mut p = a[(k, j)] + q * a[(k + 1, j)];
                if k != e - 1 {
                    p += r * a[(k + 2, j)];
                    a[(k + 2, j)] -= p * z;
                }
                a[(k + 1, j)] -= p * y;
                a[(k, j)] -= p * x;
            }
            for i in l..=e.min(k + 3) {
                let mut p = x * a[(i, k)] + y * a[(i, k + 1)];
                if k != e - 1 {
                    p += z * a[(i, k + 2)];
                    a[(i, k + 2)] -= p * r;
                }
                a[(i, k + 1)] -= p * q;
                a[(i, k)] -= p;
            }
        }
    }
    Some(out)
}

/// `B = [[−K⁻¹(C + ΩG), −K⁻¹M], [I, 0]]`, the inverse of the first-order
/// form: `B x = x/λ` for each eigenvalue `λ` of the rotor, with `x = [u; u̇]`.
fn inverse_first_order(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    g: &DMatrix<f64>,
    k: &DMatrix<f64>,
    speed: f64,
) -> DMatrix<f64> {
    let n = m.nrows();
    let k_lu = k.clone().lu();
    let d = c + g * speed;
    let mut b = DMatrix::zeros(2 * n, 2 * n);
    b.view_mut((0, 0), (n, n)).copy_from(&-k_lu.solve(&d).expect("supported stiffness is regular"));
    b.view_mut((0, n), (n, n)).copy_from(&-k_lu.solve(m).expect("supported stiffness is regular"));
    b.view_mut((n, 0), (n, n)).fill_with_identity();
    b
}

/// Steady response amplitude to a synchronous load: solves
/// `(K − Ω² M + iΩ (C + ΩG)) U = F` for the complex amplitude `U`.
pub fn synchronous_response(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    g: &DMatrix<f64>,
    k: &DMatrix<f64>,
    speed: f64,
    force: &DVector<Complex<f64>>,
) -> DVector<Complex<f64>> {
    let n = m.nrows();
    let d = c + g * speed;
    let a = DMatrix::from_fn(n, n, |i, j| Complex::new(k[(i, j)] - speed * speed * m[(i, j)], speed * d[(i, j)]));
    a.lu().solve(force).expect("dynamic stiffness is regular off resonance")
}

/// Direction of a mode's whirl relative to the spin (x towards y).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Whirl {
    /// Whirling with the spin.
    Forward,
    /// Whirling against the spin.
    Backward,
}

impl Whirl {
    /// `"forward"` or `"backward"`.
    pub fn name(self) -> &'static str {
        match self {
            Whirl::Forward => "forward",
            Whirl::Backward => "backward",
        }
    }
}

/// A damped mode with its whirl direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WhirlingMode {
    /// Damped natural frequency, Hz.
    pub frequency_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// Whirl direction, from the mode shape.
    pub whirl: Whirl,
}

/// Damped modes below `max_hz` with damping ratio below `max_damping`, and
/// the whirl of each: the mode shape `U` (from inverse iteration on the
/// first-order form) traces `Re(U e^{iωt})`; at a node with complex
/// amplitudes `(X, Y)` the orbit turns from x towards y (forward) when
/// `Im(X̄ Y) < 0` (e.g. `X = 1`, `Y = −i`: `(cos ωt, sin ωt)`). The sum over
/// the translational `(x, y)` index pairs `nodes` decides.
#[allow(clippy::too_many_arguments)]
pub fn whirling_modes(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    g: &DMatrix<f64>,
    k: &DMatrix<f64>,
    speed: f64,
    nodes: &[(usize, usize)],
    max_hz: f64,
    max_damping: f64,
) -> Vec<WhirlingMode> {
    let n = m.nrows();
    let b = inverse_first_order(m, c, g, k, speed);
    let bc: DMatrix<Complex<f64>> = b.map(|v| Complex::new(v, 0.0));
    let mut modes = Vec::new();
    for mu in eigenvalues(&b).iter().filter(|mu| mu.norm() > 0.0) {
        let l = mu.inv();
        let (f, zeta) = (l.im / std::f64::consts::TAU, -l.re / l.norm());
        if !(l.im > 1e-9 * l.norm() && f < max_hz && zeta < max_damping) {
            continue;
        }
        // Inverse iteration with a shift a hair off the eigenvalue.
        let shift = *mu * Complex::new(1.0 + 1e-9, 1e-9);
        let lu = (&bc - DMatrix::from_diagonal_element(2 * n, 2 * n, shift)).lu();
        let mut x = DVector::from_fn(2 * n, |i, _| Complex::new(1.0 + (i % 7) as f64 * 0.1, 0.3 * (i % 3) as f64));
        for _ in 0..3 {
            x = lu.solve(&x).expect("shifted operator is regular");
            let norm = x.norm();
            x /= Complex::new(norm, 0.0);
        }
        let orientation: f64 = nodes.iter().map(|&(i, j)| (x[i].conj() * x[j]).im).sum();
        let whirl = if orientation < 0.0 { Whirl::Forward } else { Whirl::Backward };
        modes.push(WhirlingMode { frequency_hz: f, damping_ratio: zeta, whirl });
    }
    modes.sort_by(|x, y| x.frequency_hz.total_cmp(&y.frequency_hz));
    modes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The eigenvalues of a dense matrix `S D S⁻¹` are those of its blocks
    /// `D`: real ones, a conjugate pair, a double root, and a cluster near
    /// zero 1e-12 of the largest.
    #[test]
    fn hessenberg_qr_finds_the_eigenvalues_of_a_similar_matrix() {
        let n = 8;
        let mut d = DMatrix::zeros(n, n);
        for (i, v) in [(0, 2.0), (1, -5.0), (4, 1.0), (5, 1.0), (6, 1e-12), (7, -2e-12)] {
            d[(i, i)] = v;
        }
        // 3 ± 4i.
        d[(2, 2)] = 3.0;
        d[(3, 3)] = 3.0;
        d[(2, 3)] = 4.0;
        d[(3, 2)] = -4.0;
        let s =
            DMatrix::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.3 * (((3 * i + 5 * j) % 7) as f64 - 3.0) / 3.0 });
        let a = &s * d * s.clone().try_inverse().unwrap();
        let mut got = eigenvalues(&a);
        got.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        let expected =
            [(-5.0, 0.0), (-2e-12, 0.0), (1e-12, 0.0), (1.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, -4.0), (3.0, 4.0)];
        for (g, (re, im)) in got.iter().zip(expected) {
            assert!((g - Complex::new(re, im)).norm() < 1e-9, "{got:?}");
        }
    }
}
