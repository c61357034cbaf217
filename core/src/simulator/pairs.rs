//! The model's coordinates as the shaft's complex pairs `z = x + i y`
//! (module `model` says why) and the pedestal's two, with the products of
//! the real one-plane matrices and complex vectors that every step needs.

use nalgebra::SVector;

/// Shaft pairs that carry nonlinear forces: left journal, right journal,
/// node 19 (model pairs 0, 1, 2; the pedestal is model pair 3).
pub(crate) const NL_PAIRS: usize = 3;
/// Model pair of the pedestal.
pub(crate) const PEDESTAL_PAIR: usize = crate::reduced::PEDESTAL / 2;

/// Model pair (coordinates `2p`, `2p + 1`) of shaft pair `k`: the pedestal's
/// pair sits between the nonlinear shaft pairs and the rest.
pub(crate) const fn model_pair(k: usize) -> usize {
    if k < PEDESTAL_PAIR {
        k
    } else {
        k + 1
    }
}

/// Shaft pair of model pair `p` (not the pedestal's).
pub(crate) const fn shaft_pair(p: usize) -> usize {
    if p < PEDESTAL_PAIR {
        p
    } else {
        p - 1
    }
}

/// A complex number `re + i im`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct C {
    pub re: f64,
    pub im: f64,
}

impl C {
    pub const ZERO: Self = Self { re: 0.0, im: 0.0 };

    pub fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }

    /// `self · other`.
    pub fn mul(self, o: Self) -> Self {
        Self::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }

    /// `a · self` for real `a`.
    pub fn scale(self, a: f64) -> Self {
        Self::new(a * self.re, a * self.im)
    }

    /// `i a · self` for real `a`.
    pub fn scale_i(self, a: f64) -> Self {
        Self::new(-a * self.im, a * self.re)
    }

    pub fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }

    pub fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }

    pub fn norm2(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
}

/// The shaft pairs of a model-layout vector of `N = 2H + 2` coordinates.
pub(crate) fn shaft<const N: usize, const H: usize>(v: &SVector<f64, N>) -> [C; H] {
    core::array::from_fn(|k| {
        let p = 2 * model_pair(k);
        C::new(v[p], v[p + 1])
    })
}

/// The pedestal's two coordinates of a model-layout vector.
pub(crate) fn pedestal<const N: usize>(v: &SVector<f64, N>) -> [f64; 2] {
    let p = 2 * PEDESTAL_PAIR;
    [v[p], v[p + 1]]
}

/// The model-layout vector of shaft pairs and pedestal.
pub(crate) fn assemble<const N: usize, const H: usize>(shaft: &[C; H], pedestal: [f64; 2]) -> SVector<f64, N> {
    const { assert!(N == 2 * H + 2, "a model of H pairs has 2H + 2 coordinates") };
    let mut v = SVector::zeros();
    for (k, z) in shaft.iter().enumerate() {
        let p = 2 * model_pair(k);
        (v[p], v[p + 1]) = (z.re, z.im);
    }
    let p = 2 * PEDESTAL_PAIR;
    (v[p], v[p + 1]) = (pedestal[0], pedestal[1]);
    v
}

/// `y += Σⱼ A[:, j] xⱼ` for a real `A` given by its columns (a symmetric
/// one-plane matrix: its rows) and a complex `x`.
pub(crate) fn mul_add<const H: usize>(columns: &[[f64; H]; H], x: &[C; H], y: &mut [C; H]) {
    for (col, xj) in columns.iter().zip(x) {
        for (yi, &a) in y.iter_mut().zip(col) {
            yi.re += a * xj.re;
            yi.im += a * xj.im;
        }
    }
}
