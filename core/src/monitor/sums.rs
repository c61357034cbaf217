//! The synchronous sums of one revolution: each signal's integral against
//! the orders' cosines and sines in the rotor's angle, by the trapezoidal
//! rule over the samples.
//!
//! For a signal `v(θ)` over revolutions of the rotor angle `θ` (rad, the
//! keyphasor at `θ = 0`), the monitor keeps
//!
//! ```text
//!   S_0 = ∫ v dθ,    S_c(k) = ∫ v cos kθ dθ,    S_s(k) = ∫ v sin kθ dθ,
//!   k = ½, 1, 2, 3,
//! ```
//!
//! each revolution's share apart. Over `n` whole revolutions (`n` even,
//! so that ½X has whole periods too) the orders are orthogonal, and
//! `v = a_0 + Σ_k A_k cos(kθ − φ_k)` has `a_0 = S_0 / (2π n)`,
//! `A_k cos φ_k = S_c(k) / (π n)`, `A_k sin φ_k = S_s(k) / (π n)`. The
//! integral is over angle, not time: a revolution is a revolution however
//! fast it turns, which is what makes the sum follow a run-up (computed
//! order tracking).
//!
//! The trapezoidal rule on the product `v w` is exact to the sampling for a
//! periodic signal over whole periods (its end corrections cancel); at a
//! keyphasor between two samples the signal is interpolated linearly, an
//! error of `O(Δθ³)` a revolution.

/// The basis functions `1, cos ½θ, sin ½θ, cos θ, sin θ, cos 2θ, sin 2θ,
/// cos 3θ, sin 3θ` at one angle.
pub(crate) type Basis = [f64; TERMS];

/// Terms of the basis.
pub(crate) const TERMS: usize = 9;

/// The orders, in the basis's order (after the mean).
pub const ORDERS: [f64; 4] = [0.5, 1.0, 2.0, 3.0];

/// The basis at `theta` in the two-revolution cycle `[0, 4π)`, from one
/// `sincos` of the half angle and the double- and sum-angle formulas.
pub(crate) fn basis(theta: f64) -> Basis {
    let (s, c) = libm::sincos(0.5 * theta);
    basis_from_half(s, c)
}

/// The basis at a keyphasor: `θ = 0` (`odd` false) or `θ = 2π` (`odd`
/// true), exactly.
pub(crate) fn basis_at_keyphasor(odd: bool) -> Basis {
    basis_from_half(0.0, if odd { -1.0 } else { 1.0 })
}

fn basis_from_half(s: f64, c: f64) -> Basis {
    let (c1, s1) = (c * c - s * s, 2.0 * s * c);
    let (c2, s2) = (c1 * c1 - s1 * s1, 2.0 * s1 * c1);
    let (c3, s3) = (c2 * c1 - s2 * s1, s2 * c1 + c2 * s1);
    [1.0, c, s, c1, s1, c2, s2, c3, s3]
}

/// The integrals of one signal against the basis, `S_0, S_c(½), S_s(½), …`.
pub(crate) type Terms<T> = [T; TERMS];

/// Adds the trapezoid `½ Δθ (v_a w_a + v_b w_b)` of one segment to `sums`.
#[inline]
pub(crate) fn add_segment(sums: &mut Terms<f64>, step: f64, a: (f64, &Basis), b: (f64, &Basis)) {
    let (half, (va, wa), (vb, wb)) = (0.5 * step, a, b);
    for ((s, wa), wb) in sums.iter_mut().zip(wa).zip(wb) {
        *s += half * (va * wa + vb * wb);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    #[test]
    fn the_basis_is_the_functions_it_names() {
        for theta in [0.0, 0.3, 1.0, PI, 4.0, 2.0 * PI, 9.0, 12.5] {
            let w = basis(theta);
            let want = [
                1.0,
                libm::cos(0.5 * theta),
                libm::sin(0.5 * theta),
                libm::cos(theta),
                libm::sin(theta),
                libm::cos(2.0 * theta),
                libm::sin(2.0 * theta),
                libm::cos(3.0 * theta),
                libm::sin(3.0 * theta),
            ];
            for (a, b) in w.iter().zip(&want) {
                assert!((a - b).abs() < 1e-14, "θ = {theta}: {w:?} against {want:?}");
            }
        }
        for (odd, theta) in [(false, 0.0), (true, 2.0 * PI)] {
            let (a, b) = (basis_at_keyphasor(odd), basis(theta));
            assert!(a.iter().zip(&b).all(|(a, b)| (a - b).abs() < 1e-15), "{a:?} against {b:?}");
        }
    }

    /// The trapezoid over two whole revolutions of a signal sampled at 17
    /// points a revolution recovers each order to rounding: orthogonality
    /// holds on the samples for orders below half the sampling.
    #[test]
    fn the_trapezoid_over_whole_periods_is_exact_for_the_orders() {
        let v =
            |t: f64| 0.3 + 2.0 * libm::cos(0.5 * t - 1.0) + 1.5 * libm::cos(t - 0.4) + 0.7 * libm::cos(3.0 * t + 2.0);
        let n = 34;
        let h = 4.0 * PI / n as f64;
        let mut sums = [0.0; TERMS];
        for i in 0..n {
            let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
            add_segment(&mut sums, h, (v(a), &basis(a)), (v(b), &basis(b)));
        }
        let mean = sums[0] / (4.0 * PI);
        let vector = |k: usize| {
            let (c, s) = (sums[1 + 2 * k] / (2.0 * PI), sums[2 + 2 * k] / (2.0 * PI));
            (libm::hypot(c, s), libm::atan2(s, c))
        };
        assert!((mean - 0.3).abs() < 1e-13);
        let (a, p) = vector(0);
        assert!((a - 2.0).abs() < 1e-13 && (p - 1.0).abs() < 1e-13, "{a} {p}");
        let (a, p) = vector(1);
        assert!((a - 1.5).abs() < 1e-13 && (p - 0.4).abs() < 1e-13, "{a} {p}");
        assert!(vector(2).0 < 1e-13);
        let (a, p) = vector(3);
        assert!((a - 0.7).abs() < 1e-13 && (p + 2.0).abs() < 1e-13, "{a} {p}");
    }
}
