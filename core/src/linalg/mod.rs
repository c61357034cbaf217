//! Dense linear algebra for fixed-size matrices of any const size
//! (nalgebra's own decompositions need `typenum` sizes in generic code):
//! LU with partial pivoting here, the symmetric factorisations in
//! [`symmetric`]. Plain loops in a fixed order: the same bits on every
//! target, and no bounds checks in the inner loops.

pub mod symmetric;

pub use symmetric::{symmetric_eigen, Cholesky, Pencil};

use nalgebra::{SMatrix, SVector};

/// `P A = L U`, stored in place (unit lower `L` below the diagonal).
#[derive(Clone, Copy, Debug)]
pub struct Lu<const N: usize> {
    lu: SMatrix<f64, N, N>,
    pivot: [usize; N],
    /// `1/U_kk`: one division a pivot, multiplications elsewhere.
    inverse_pivot: [f64; N],
}

impl<const N: usize> Lu<N> {
    /// Factorises `a`; `None` when a pivot is zero or not finite.
    pub fn new(a: SMatrix<f64, N, N>) -> Option<Self> {
        let mut lu = Self { lu: a, pivot: [0; N], inverse_pivot: [0.0; N] };
        lu.factor().then_some(lu)
    }

    /// Storage to [`Lu::refactor`] in place (all zeros: not a factorisation
    /// to solve with).
    pub const STORAGE: Self = Self {
        lu: SMatrix::from_array_storage(nalgebra::ArrayStorage([[0.0; N]; N])),
        pivot: [0; N],
        inverse_pivot: [0.0; N],
    };

    /// Factorises, in place, the matrix that `fill` writes over the present
    /// one; `false` (and `self` unusable) when a pivot is zero or not finite.
    pub fn refactor(&mut self, fill: impl FnOnce(&mut SMatrix<f64, N, N>)) -> bool {
        fill(&mut self.lu);
        self.factor()
    }

    fn factor(&mut self) -> bool {
        // Column j of the matrix is `a[j]`, entry (i, j) is `a[j][i]`.
        let a = &mut self.lu.data.0;
        for k in 0..N {
            let (mut p, mut best) = (k, 0.0);
            for i in k..N {
                let v = a[k][i].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return false;
            }
            self.pivot[k] = p;
            if p != k {
                for col in a.iter_mut() {
                    col.swap(p, k);
                }
            }
            let r = 1.0 / a[k][k];
            self.inverse_pivot[k] = r;
            for i in k + 1..N {
                a[k][i] *= r;
            }
            // The multipliers of column k, zero at and above the pivot, so
            // that the update runs over whole columns (a loop of fixed
            // length the compiler unrolls and vectorises): above the pivot it
            // subtracts 0 · a_kj, which leaves every entry as it was (but a
            // −0 that may turn +0: the same factorisation to the sign of a
            // zero entry).
            let mut l = a[k];
            l[..=k].fill(0.0);
            for col in a[k + 1..].iter_mut() {
                let akj = col[k];
                if akj != 0.0 {
                    for (c, li) in col.iter_mut().zip(&l) {
                        *c -= li * akj;
                    }
                }
            }
        }
        true
    }

    /// Solves `A x = b`.
    pub fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let mut x = *b;
        self.solve_in_place(&mut x);
        x
    }

    /// Solves `A x = b` in place of `b`.
    pub fn solve_in_place(&self, x: &mut SVector<f64, N>) {
        let a = &self.lu.data.0;
        let v = &mut x.data.0[0];
        for k in 0..N {
            v.swap(k, self.pivot[k]);
        }
        // Forward (unit lower), column by column.
        for j in 0..N {
            let xj = v[j];
            if xj != 0.0 {
                for i in j + 1..N {
                    v[i] -= a[j][i] * xj;
                }
            }
        }
        // Backward (upper), column by column.
        for j in (0..N).rev() {
            v[j] *= self.inverse_pivot[j];
            let xj = v[j];
            for i in 0..j {
                v[i] -= a[j][i] * xj;
            }
        }
    }

    /// `A⁻¹`.
    pub fn inverse(&self) -> SMatrix<f64, N, N> {
        let mut inv = SMatrix::<f64, N, N>::zeros();
        for j in 0..N {
            let mut e = SVector::<f64, N>::zeros();
            e[j] = 1.0;
            inv.set_column(j, &self.solve(&e));
        }
        inv
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_inverts_a_pivoting_system() {
        // Zero leading pivot forces a row exchange.
        let a = SMatrix::<f64, 3, 3>::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0);
        let lu = Lu::new(a).unwrap();
        let x = SVector::<f64, 3>::new(1.0, -2.0, 0.5);
        assert!((lu.solve(&(a * x)) - x).amax() < 1e-14);
        assert!((lu.inverse() * a - SMatrix::<f64, 3, 3>::identity()).amax() < 1e-14);
        assert!(Lu::new(SMatrix::<f64, 2, 2>::new(1.0, 2.0, 2.0, 4.0)).is_none());
    }

    /// A larger, badly scaled system against nalgebra's own LU.
    #[test]
    fn agrees_with_nalgebra_on_a_random_system() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let a = SMatrix::<f64, 9, 9>::from_fn(|i, j| rnd() * 10f64.powi((i + j) as i32 % 5));
        let b = SVector::<f64, 9>::from_fn(|_, _| rnd());
        let ours = Lu::new(a).unwrap().solve(&b);
        let theirs = nalgebra::DMatrix::from_column_slice(9, 9, a.as_slice())
            .lu()
            .solve(&nalgebra::DVector::from_column_slice(b.as_slice()))
            .unwrap();
        for i in 0..9 {
            assert!((ours[i] - theirs[i]).abs() < 1e-9 * theirs.amax(), "{i}: {} vs {}", ours[i], theirs[i]);
        }
    }
}

/// `y += A x`, column by column over the contiguous column-major storage,
/// so the inner loop is a plain `axpy` the compiler can vectorise.
pub fn mul_add<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, x: &SVector<f64, C>, y: &mut SVector<f64, R>) {
    let out = &mut y.data.0[0];
    for (col, &xj) in a.data.0.iter().zip(&x.data.0[0]) {
        for (yi, aij) in out.iter_mut().zip(col) {
            *yi += aij * xj;
        }
    }
}

#[cfg(test)]
mod mul_tests {
    use super::*;

    #[test]
    fn mul_add_is_the_matrix_product() {
        let a = SMatrix::<f64, 3, 2>::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
        let x = SVector::<f64, 2>::new(0.5, -1.0);
        let mut y = SVector::<f64, 3>::new(1.0, 1.0, 1.0);
        mul_add(&a, &x, &mut y);
        assert_eq!(y, SVector::<f64, 3>::new(1.0, 1.0, 1.0) + a * x);
    }
}
