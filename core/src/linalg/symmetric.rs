//! Real symmetric matrices as plain row arrays: Cholesky factorisation,
//! the cyclic Jacobi eigenvalue method, and the symmetric pencil `(A, G)`
//! with `A` positive definite. Plain loops in a fixed order, so every
//! target computes the same bits.

use libm::{fabs, sqrt};

/// `A = L Lᵀ` of a symmetric positive definite matrix, for solves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cholesky<const H: usize> {
    /// `L`, lower triangular (the upper triangle is zero).
    lower: [[f64; H]; H],
}

impl<const H: usize> Cholesky<H> {
    /// Factorises `a` in place (only its lower triangle is read); `None`
    /// when it is not positive definite.
    pub fn new(mut a: [[f64; H]; H]) -> Option<Self> {
        for i in 0..H {
            for j in 0..=i {
                let mut sum = a[i][j];
                for k in 0..j {
                    sum -= a[i][k] * a[j][k];
                }
                if i == j {
                    if !(sum > 0.0 && sum.is_finite()) {
                        return None;
                    }
                    a[i][i] = sqrt(sum);
                } else {
                    a[i][j] = sum / a[j][j];
                }
            }
            for v in a[i][i + 1..].iter_mut() {
                *v = 0.0;
            }
        }
        Some(Self { lower: a })
    }

    /// Solves `L x = b` in place.
    pub fn solve_lower(&self, x: &mut [f64; H]) {
        let l = &self.lower;
        for i in 0..H {
            let mut sum = x[i];
            for k in 0..i {
                sum -= l[i][k] * x[k];
            }
            x[i] = sum / l[i][i];
        }
    }

    /// Solves `Lᵀ x = b` in place.
    pub fn solve_upper(&self, x: &mut [f64; H]) {
        let l = &self.lower;
        for i in (0..H).rev() {
            let mut sum = x[i];
            for k in i + 1..H {
                sum -= l[k][i] * x[k];
            }
            x[i] = sum / l[i][i];
        }
    }

    /// Solves `A x = b` in place.
    pub fn solve(&self, x: &mut [f64; H]) {
        self.solve_lower(x);
        self.solve_upper(x);
    }
}

/// Sweeps after which the cyclic Jacobi method gives up (it converges
/// quadratically; a dozen sweeps are plenty for the sizes here).
const JACOBI_MAX_SWEEPS: usize = 60;

/// Eigenvalues and eigenvectors of the symmetric `a` by the cyclic Jacobi
/// method, in place: `a = Q diag(λ) Qᵀ` with `Q` orthogonal; on return the
/// diagonal of `a` holds `λ` (the rest is zero) and `qt` holds `Qᵀ` (row `k`
/// is the eigenvector of `λ_k`). Rotations whose angle would not change the
/// diagonal in double precision are skipped (the usual threshold), and the
/// sweeps stop when every off-diagonal entry is zero.
pub fn symmetric_eigen<const H: usize>(a: &mut [[f64; H]; H], qt: &mut [[f64; H]; H]) {
    for (i, row) in qt.iter_mut().enumerate() {
        *row = [0.0; H];
        row[i] = 1.0;
    }
    for sweep in 0..JACOBI_MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..H {
            for r in p + 1..H {
                let apr = a[p][r];
                if apr == 0.0 {
                    continue;
                }
                let g = 100.0 * fabs(apr);
                if sweep > 3 && fabs(a[p][p]) + g == fabs(a[p][p]) && fabs(a[r][r]) + g == fabs(a[r][r]) {
                    a[p][r] = 0.0;
                    a[r][p] = 0.0;
                    continue;
                }
                rotated = true;
                // The rotation that zeroes a[p][r]: t = tan φ, the smaller root.
                let theta = (a[r][r] - a[p][p]) / (2.0 * apr);
                let t = 1.0 / (fabs(theta) + sqrt(theta * theta + 1.0));
                let t = if theta < 0.0 { -t } else { t };
                let c = 1.0 / sqrt(t * t + 1.0);
                let s = t * c;
                for row in a.iter_mut() {
                    let (kp, kr) = (row[p], row[r]);
                    row[p] = c * kp - s * kr;
                    row[r] = s * kp + c * kr;
                }
                for k in 0..H {
                    let (pk, rk) = (a[p][k], a[r][k]);
                    a[p][k] = c * pk - s * rk;
                    a[r][k] = s * pk + c * rk;
                }
                a[p][r] = 0.0;
                a[r][p] = 0.0;
                for k in 0..H {
                    let (pk, rk) = (qt[p][k], qt[r][k]);
                    qt[p][k] = c * pk - s * rk;
                    qt[r][k] = s * pk + c * rk;
                }
            }
        }
        if !rotated {
            break;
        }
    }
}

/// The pencil of two symmetric matrices, `A` positive definite: the
/// generalised eigenvectors `v_k` and eigenvalues `λ_k` of `G v = λ A v`,
/// normalised so that `Vᵀ A V = I` and `Vᵀ G V = diag(λ)`. Then for every
/// complex `σ` with `I + σΛ` regular
///
/// ```text
///   (A + σ G)⁻¹ = V (I + σ Λ)⁻¹ Vᵀ,
/// ```
///
/// one diagonal for any `σ`: the step operator of a spinning rotor,
/// `A − i s G` with `s = a₁Ω + Ω̇`, inverted exactly at every speed and
/// acceleration without refactorising. Computed as `A = L Lᵀ`,
/// `L⁻¹ G L⁻ᵀ = Q Λ Qᵀ` (Jacobi), `V = L⁻ᵀ Q`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pencil<const H: usize> {
    /// `Vᵀ`: row `k` is `v_k`.
    pub vt: [[f64; H]; H],
    /// `λ_k`.
    pub lambda: [f64; H],
}

impl<const H: usize> Pencil<H> {
    /// An empty pencil, to be [`Pencil::assign`]ed.
    pub const EMPTY: Self = Self { vt: [[0.0; H]; H], lambda: [0.0; H] };

    /// The pencil `(a, g)`; `None` when `a` is not positive definite.
    pub fn new(a: &[[f64; H]; H], g: &[[f64; H]; H]) -> Option<Self> {
        let mut p = Self::EMPTY;
        p.assign(a, g).then_some(p)
    }

    /// Makes `self` the pencil `(a, g)` in place; `false` (and `self`
    /// unspecified) when `a` is not positive definite.
    pub fn assign(&mut self, a: &[[f64; H]; H], g: &[[f64; H]; H]) -> bool {
        let Some(l) = Cholesky::new(*a) else { return false };
        // Rows of c: first the columns of X = L⁻¹ G (G is symmetric, so its
        // rows are its columns), transposed to the rows of X, then L⁻¹ of
        // each: the columns of L⁻¹ Xᵀ = L⁻¹ G L⁻ᵀ = C.
        let mut c = *g;
        for row in c.iter_mut() {
            l.solve_lower(row);
        }
        for i in 0..H {
            for j in 0..i {
                (c[i][j], c[j][i]) = (c[j][i], c[i][j]);
            }
        }
        for row in c.iter_mut() {
            l.solve_lower(row);
        }
        for i in 0..H {
            for j in 0..i {
                let m = 0.5 * (c[i][j] + c[j][i]);
                c[i][j] = m;
                c[j][i] = m;
            }
        }
        symmetric_eigen(&mut c, &mut self.vt);
        for (k, v) in self.vt.iter_mut().enumerate() {
            self.lambda[k] = c[k][k];
            l.solve_upper(v);
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rnd(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    /// A random symmetric positive definite and a random symmetric matrix.
    fn pair<const H: usize>(seed: &mut u64) -> ([[f64; H]; H], [[f64; H]; H]) {
        let b: [[f64; H]; H] = core::array::from_fn(|_| core::array::from_fn(|_| rnd(seed)));
        let mut a = [[0.0; H]; H];
        let mut g = [[0.0; H]; H];
        for i in 0..H {
            for j in 0..H {
                a[i][j] = (0..H).map(|k| b[i][k] * b[j][k]).sum::<f64>() + if i == j { 0.5 } else { 0.0 };
            }
            for j in 0..=i {
                let v = rnd(seed) * 10f64.powi((i % 3) as i32);
                g[i][j] = v;
                g[j][i] = v;
            }
        }
        (a, g)
    }

    /// `Vᵀ A V = I`, `Vᵀ G V = Λ`, and `(A + σG)⁻¹b` by the pencil equals the
    /// solution of the complex system `(A + σG) x = b` written as a real
    /// one of twice the size and solved by LU.
    #[test]
    fn pencil_diagonalises_both_and_inverts_every_combination() {
        const H: usize = 7;
        let mut seed = 0x9e37_79b9_7f4a_7c15;
        let (a, g) = pair::<H>(&mut seed);
        let p = Pencil::new(&a, &g).unwrap();
        let form = |m: &[[f64; H]; H], k: usize, l: usize| {
            (0..H).map(|i| (0..H).map(|j| p.vt[k][i] * m[i][j] * p.vt[l][j]).sum::<f64>()).sum::<f64>()
        };
        for k in 0..H {
            for l in 0..H {
                let id = if k == l { 1.0 } else { 0.0 };
                assert!((form(&a, k, l) - id).abs() < 1e-12, "VᵀAV at {k},{l}");
                let lam = if k == l { p.lambda[k] } else { 0.0 };
                assert!((form(&g, k, l) - lam).abs() < 1e-11 * p.lambda.iter().map(|x| x.abs()).fold(1.0, f64::max));
            }
        }
        let (sr, si) = (0.3, -1.7);
        let b: [f64; H] = core::array::from_fn(|_| rnd(&mut seed));
        // x = V (I + σΛ)⁻¹ Vᵀ b, σ = sr + i si.
        let (mut xr, mut xi) = ([0.0; H], [0.0; H]);
        for k in 0..H {
            let beta: f64 = (0..H).map(|i| p.vt[k][i] * b[i]).sum();
            let (dr, di) = (1.0 + sr * p.lambda[k], si * p.lambda[k]);
            let n = dr * dr + di * di;
            let (er, ei) = (beta * dr / n, -beta * di / n);
            for i in 0..H {
                xr[i] += p.vt[k][i] * er;
                xi[i] += p.vt[k][i] * ei;
            }
        }
        let big = nalgebra::DMatrix::from_fn(2 * H, 2 * H, |r, c| {
            let (i, j) = (r % H, c % H);
            let re = a[i][j] + sr * g[i][j];
            let im = si * g[i][j];
            match (r < H, c < H) {
                (true, true) | (false, false) => re,
                (true, false) => -im,
                (false, true) => im,
            }
        });
        let rhs = nalgebra::DVector::from_fn(2 * H, |r, _| if r < H { b[r] } else { 0.0 });
        let x = big.lu().solve(&rhs).unwrap();
        for i in 0..H {
            assert!((x[i] - xr[i]).abs() < 1e-10 && (x[H + i] - xi[i]).abs() < 1e-10, "{i}");
        }
    }

    #[test]
    fn cholesky_refuses_an_indefinite_matrix_and_jacobi_finds_a_known_spectrum() {
        assert!(Cholesky::new([[1.0, 2.0], [2.0, 1.0]]).is_none());
        let (mut a, mut qt) = ([[2.0, 1.0], [1.0, 2.0]], [[0.0; 2]; 2]);
        symmetric_eigen(&mut a, &mut qt);
        let mut l = [a[0][0], a[1][1]];
        l.sort_by(f64::total_cmp);
        assert!((l[0] - 1.0).abs() < 1e-15 && (l[1] - 3.0).abs() < 1e-15);
        for k in 0..2 {
            let n: f64 = qt[k].iter().map(|v| v * v).sum();
            assert!((n - 1.0).abs() < 1e-15);
        }
    }
}
