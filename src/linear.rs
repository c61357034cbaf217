//! Linear analyses of `M ü + (C + Ω G) u̇ + K u = f`: the generalised
//! eigenproblem, natural frequencies, damped modes with their whirl, and the
//! steady unbalance response.
//!
//! The bottom of the harness's chain: plain matrices in, numbers out, no
//! knowledge of the rotor, so that the model (`full`), the reduction and
//! the analyses built on them can all use it.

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
    let mut modes: Vec<Mode> = inverse_first_order(m, c, g, k, speed)
        .complex_eigenvalues()
        .iter()
        .filter(|mu| mu.norm() > 0.0)
        .map(|mu| mu.inv())
        .filter(|l| l.im > 1e-9 * l.norm())
        .map(|l| Mode { frequency_hz: l.im / std::f64::consts::TAU, damping_ratio: -l.re / l.norm() })
        .collect();
    modes.sort_by(|x, y| x.frequency_hz.total_cmp(&y.frequency_hz));
    modes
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
    for mu in b.complex_eigenvalues().iter().filter(|mu| mu.norm() > 0.0) {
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
