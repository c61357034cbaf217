//! The model's coordinates as the shaft's complex pairs `z = x + i y`
//! (module `model` says why) and the pedestal's two, with the products of
//! the real one-plane matrices and complex vectors that every step needs.

use nalgebra::SVector;

/// Where the pairs of a model of `H` shaft pairs sit among its
/// coordinates: the `p` nonlinear shaft pairs first, then the `q`
/// pedestals, then the other shaft pairs ([`crate::layout`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Pairs {
    /// Shaft pairs a nonlinear force acts on.
    pub p: usize,
    /// Pedestals.
    pub q: usize,
}

impl Pairs {
    /// The pairs of a model of `N` coordinates, `H` shaft pairs and `NL`
    /// nonlinear coordinates (`N = 2(H + q)`, `NL = 2(p + q)`): constants of
    /// the sizes, so that loops over them unroll as over literals.
    #[inline(always)]
    pub const fn of<const N: usize, const H: usize, const NL: usize>() -> Self {
        let q = (N - 2 * H) / 2;
        Self { p: NL / 2 - q, q }
    }

    /// Model pair (coordinates `2m`, `2m + 1`) of shaft pair `k`.
    #[inline(always)]
    pub const fn model(self, k: usize) -> usize {
        if k < self.p {
            k
        } else {
            k + self.q
        }
    }

    /// Shaft pair of model pair `m` (not a pedestal's).
    #[inline(always)]
    pub const fn shaft(self, m: usize) -> usize {
        if m < self.p {
            m
        } else {
            m - self.q
        }
    }

    /// Model index of pedestal `j`'s x (y follows).
    #[inline(always)]
    pub const fn pedestal(self, j: usize) -> usize {
        2 * (self.p + j)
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

/// The shaft pairs of a model-layout vector of `N = 2(H + q)` coordinates.
pub(crate) fn shaft<const N: usize, const H: usize>(v: &SVector<f64, N>, pairs: Pairs) -> [C; H] {
    core::array::from_fn(|k| {
        let m = 2 * pairs.model(k);
        C::new(v[m], v[m + 1])
    })
}

/// Pedestal `j`'s two coordinates of a model-layout vector.
pub(crate) fn pedestal<const N: usize>(v: &SVector<f64, N>, pairs: Pairs, j: usize) -> [f64; 2] {
    let m = pairs.pedestal(j);
    [v[m], v[m + 1]]
}

/// The model-layout vector of shaft pairs and pedestals.
pub(crate) fn assemble<const N: usize, const H: usize>(
    shaft: &[C; H],
    pedestals: &[[f64; 2]],
    pairs: Pairs,
) -> SVector<f64, N> {
    let mut v = SVector::zeros();
    for (k, z) in shaft.iter().enumerate() {
        let m = 2 * pairs.model(k);
        (v[m], v[m + 1]) = (z.re, z.im);
    }
    for (j, p) in pedestals.iter().enumerate().take(pairs.q) {
        let m = pairs.pedestal(j);
        (v[m], v[m + 1]) = (p[0], p[1]);
    }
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
