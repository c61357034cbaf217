//! Checks of the closed-form short-bearing force (`forces::oil_film`) against
//! an independent numerical quadrature of the Reynolds pressure, against the
//! textbook (Ocvirk) static force, and for its symmetries, continuity,
//! finiteness and tangent.
//!
//! # The reference quadrature (independent of the closed form)
//!
//! Short-bearing Reynolds equation (circumferential pressure flow neglected),
//! in SI units, journal centre `(x, y)`, velocity `(ẋ, ẏ)`, spin `Ω`, angle `θ`
//! from `+x` towards `+y`:
//!
//! ```text
//!   h(θ, t) = c − x cosθ − y sinθ,
//!   ∂/∂z (h³ ∂p/∂z) = 6ηΩ ∂h/∂θ + 12η ∂h/∂t,     p(±L/2) = 0.
//! ```
//!
//! The right-hand side does not depend on `z`; integrating twice with the two
//! boundary conditions gives
//!
//! ```text
//!   p(θ, z) = (3η / h³) (z² − L²/4) (Ω ∂h/∂θ + 2 ∂h/∂t),
//!   ∂h/∂θ = x sinθ − y cosθ,     ∂h/∂t = −ẋ cosθ − ẏ sinθ.
//! ```
//!
//! The half-Sommerfeld (π-film) condition replaces `p` by `p⁺ = max(p, 0)`.
//! The sign of `p` does not depend on `z`, so the axial integral is taken
//! analytically: `∫_{−L/2}^{L/2} (z² − L²/4) dz = −L³/6`, hence
//!
//! ```text
//!   ∫ p⁺ dz = max( −(η L³ / (2h³)) (Ω ∂h/∂θ + 2 ∂h/∂t), 0 ).
//! ```
//!
//! The pressure acts on the journal surface along the inward normal
//! `−(cosθ, sinθ)`, on the area element `R dθ dz`, so the force on the journal is
//!
//! ```text
//!   F = −R ∫_0^{2π} (∫ p⁺ dz) (cosθ, sinθ) dθ.
//! ```
//!
//! The bracket `Ω ∂h/∂θ + 2 ∂h/∂t = (Ωx − 2ẏ) sinθ − (Ωy + 2ẋ) cosθ` is a
//! sinusoid in `θ`: it vanishes at `θ₀ = atan2(Ωy + 2ẋ, Ωx − 2ẏ)` and `θ₀ + π`.
//! The integrand is smooth between these two points and has a kink (the
//! cut-off) at them, so `[0, 2π]` is split there and each piece is integrated
//! with adaptive Gauss–Kronrod (G7/K15, bisection until `|K15 − G7|` is below
//! the piece's share of an absolute tolerance of `1e-13` times the scale
//! of the integrand, `tests/common`). Nothing of the closed form (`σ₀`, nondimensional `P`, `Q`,
//! the start angle `α`, `Φ`) is used. The quadrature itself is checked against
//! Ocvirk's static solution to `1e-11`.

use rotorbed_core::forces::oil_film::{ForceTangent, ShortBearing, FILM_ECCENTRICITY_LIMIT};
use std::f64::consts::PI;

mod common;
use common::{around_the_film, SplitMix};

/// The paper's bearing (docs/model.md) with a wall stiffness of the order of a
/// steel contact.
const B: ShortBearing =
    ShortBearing { length: 10e-3, diameter: 20e-3, clearance: 0.3e-3, viscosity: 0.04, wall_stiffness: 1e9 };

// ---------------------------------------------------------------- helpers

fn norm(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}
fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
fn rotate(v: [f64; 2], angle: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}
fn polar(radius: f64, angle: f64) -> [f64; 2] {
    [radius * angle.cos(), radius * angle.sin()]
}
fn mat_norm(m: [[f64; 2]; 2]) -> f64 {
    (m[0][0].powi(2) + m[0][1].powi(2) + m[1][0].powi(2) + m[1][1].powi(2)).sqrt()
}
fn mat_sub(a: [[f64; 2]; 2], b: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
    [[a[0][0] - b[0][0], a[0][1] - b[0][1]], [a[1][0] - b[1][0], a[1][1] - b[1][1]]]
}

// ------------------------------------------------- reference quadrature

/// Which film the reference integrates.
#[derive(Clone, Copy, PartialEq)]
enum Film {
    /// Half-Sommerfeld: negative pressures set to zero.
    Cavitated,
    /// Full (2π) film, negative pressures kept (for the reversal identity).
    Full,
}

/// The short-bearing force on the journal by numerical quadrature (module docs).
fn reference_force(brg: &ShortBearing, pos: [f64; 2], vel: [f64; 2], omega: f64, film: Film) -> [f64; 2] {
    let (c, l, r, eta) = (brg.clearance, brg.length, 0.5 * brg.diameter, brg.viscosity);
    let [x, y] = pos;
    let [vx, vy] = vel;
    // ∫ p dz along a generator at θ (before the cut-off), Pa·m.
    let axial = move |th: f64| {
        let (s, co) = th.sin_cos();
        let h = c - x * co - y * s;
        let dh_dth = x * s - y * co;
        let dh_dt = -vx * co - vy * s;
        -(eta * l * l * l / (2.0 * h * h * h)) * (omega * dh_dth + 2.0 * dh_dt)
    };
    let integrand = move |th: f64| {
        let p = axial(th);
        let p = if film == Film::Cavitated { p.max(0.0) } else { p };
        [-r * p * th.cos(), -r * p * th.sin()]
    };
    // The zeros of Ω ∂h/∂θ + 2 ∂h/∂t, where the cut-off puts its kinks.
    let a = omega * x - 2.0 * vy;
    let b = omega * y + 2.0 * vx;
    if a == 0.0 && b == 0.0 {
        return [0.0, 0.0];
    }
    around_the_film(&integrand, a, b)
}

/// Ocvirk's static short-bearing force (π-film, journal at rest at
/// eccentricity ratio `ε` in direction `e_r`, spin `Ω`), as radial (along
/// `e_r`) and tangential (along `ẑ × e_r`) components, N:
///
/// ```text
///   F_r = −η |Ω| R L³ ε² / (c² (1 − ε²)²),     F_t = π η Ω R L³ ε / (4 c² (1 − ε²)^{3/2}).
/// ```
///
/// Source: F. W. Ocvirk, NACA TN 2808 (1952); the same expressions, with load
/// `W = √(F_r² + F_t²)` and attitude `tan φ = π√(1 − ε²)/(4ε)`, are in
/// Hamrock, Schmid & Jacobson, *Fundamentals of Fluid Film Lubrication*
/// (short-width journal bearings) and in Childs, *Turbomachinery
/// Rotordynamics* (1993, ch. 3). Re-derived here: with `ψ` measured from
/// `e_r`, `h = c(1 − ε cosψ)` and `Ω ∂h/∂θ = cΩε sinψ`, the positive pressure
/// lies on `sinψ·Ω < 0`; `∫_{−π}^{0} sinψ cosψ/(1 − ε cosψ)³ dψ = −2ε/(1 − ε²)²` and
/// `∫_{−π}^{0} sin²ψ/(1 − ε cosψ)³ dψ = π/(2(1 − ε²)^{3/2})`, times
/// `−R ηL³/(2c²)·cΩε/c`. Signs: the radial part pushes the journal back to
/// the centre whatever the sign of `Ω`; the tangential part turns with `Ω`.
fn ocvirk(brg: &ShortBearing, eps: f64, omega: f64) -> (f64, f64) {
    let (c, l, r, eta) = (brg.clearance, brg.length, 0.5 * brg.diameter, brg.viscosity);
    let d = 1.0 - eps * eps;
    let f_r = -eta * omega.abs() * r * l.powi(3) * eps * eps / (c * c * d * d);
    let f_t = PI * eta * omega * r * l.powi(3) * eps / (4.0 * c * c * d.powf(1.5));
    (f_r, f_t)
}

// ------------------------------------------------------------------ tests

#[test]
fn quadrature_reproduces_ocvirk() {
    for &eps in &[0.05, 0.3, 0.6, 0.8, 0.9, 0.95] {
        for &omega in &[1000.0, -250.0] {
            for &phi in &[-0.5 * PI, 0.3, 2.5] {
                let (f_r, f_t) = ocvirk(&B, eps, omega);
                let (er, et) = (polar(1.0, phi), polar(1.0, phi + 0.5 * PI));
                let expected = [f_r * er[0] + f_t * et[0], f_r * er[1] + f_t * et[1]];
                let q = reference_force(&B, polar(eps * B.clearance, phi), [0.0, 0.0], omega, Film::Cavitated);
                let err = norm(sub(q, expected)) / norm(expected);
                assert!(err < 1e-11, "ε {eps}, Ω {omega}, φ {phi}: quadrature {q:?} vs Ocvirk {expected:?} ({err:e})");
            }
        }
    }
}

/// A journal pushed down at Ω > 0 is held up and pushed towards +x (it
/// settles in the lower right quadrant, carried in the direction of rotation);
/// a journal squeezing towards the wall at Ω = 0 is pushed back.
#[test]
fn signs_of_load_capacity_and_squeeze() {
    let f = B.force([0.0, -0.5 * B.clearance], [0.0, 0.0], 300.0);
    assert!(f[1] > 0.0 && f[0] > 0.0, "{f:?}");
    let f = B.force([0.0, -0.5 * B.clearance], [0.0, -0.01], 0.0);
    assert!(f[1] > 0.0 && f[0].abs() < 1e-12 * f[1], "{f:?}");
}

#[test]
fn closed_form_matches_quadrature_at_random_states() {
    let mut rng = SplitMix(0x5EED_0001);
    let c = B.clearance;
    let mut worst = 0.0f64;
    let n_states = 2000;
    for i in 0..n_states {
        let pos = polar(0.95 * rng.uniform().sqrt() * c, 2.0 * PI * rng.uniform());
        let omega = match i % 10 {
            0 | 1 => 0.0, // pure squeeze
            _ => rng.sign() * 1200.0 * rng.uniform(),
        };
        // Velocity magnitudes up to 3|Ω|c, or up to 3·1200·c for pure squeeze;
        // every tenth state has no velocity at all (pure spin).
        let v_max = 3.0 * if omega == 0.0 { 1200.0 } else { omega.abs() } * c;
        let vel = if i % 10 == 5 { [0.0, 0.0] } else { polar(v_max * rng.uniform(), 2.0 * PI * rng.uniform()) };
        let closed = B.force(pos, vel, omega);
        let quad = reference_force(&B, pos, vel, omega, Film::Cavitated);
        let scale = norm(quad);
        assert!(scale > 0.0 || (omega == 0.0 && vel == [0.0, 0.0]));
        let err = norm(sub(closed, quad)) / scale.max(1e-300);
        worst = worst.max(err);
        assert!(
            err < 1e-6,
            "state {i}: pos {pos:?} vel {vel:?} Ω {omega}: closed {closed:?} vs quadrature {quad:?} ({err:e})"
        );
    }
    println!("worst relative error of the closed form vs quadrature over {n_states} states: {worst:e}");
}

#[test]
fn static_force_matches_ocvirk() {
    let c = B.clearance;
    for &eps in &[0.0, 1e-6, 0.01, 0.2, 0.5, 0.7, 0.9, 0.95, 0.97, FILM_ECCENTRICITY_LIMIT] {
        for &omega in &[1e-3, 100.0, 1200.0, -700.0, -1e4] {
            for &phi in &[0.0, -0.5 * PI, 1.0, 3.0, -2.2] {
                let (f_r, f_t) = ocvirk(&B, eps, omega);
                let (er, et) = (polar(1.0, phi), polar(1.0, phi + 0.5 * PI));
                let expected = [f_r * er[0] + f_t * et[0], f_r * er[1] + f_t * et[1]];
                let f = B.force(polar(eps * c, phi), [0.0, 0.0], omega);
                let err = norm(sub(f, expected));
                assert!(
                    err <= 1e-12 * norm(expected) || (eps == 0.0 && norm(f) == 0.0),
                    "ε {eps}, Ω {omega}, φ {phi}: {f:?} vs {expected:?}"
                );
            }
        }
    }
}

/// The paper's Sommerfeld coefficient is σ = η Ω R L (R/c)² (L/D)² = σ₀ Ω.
#[test]
fn squeeze_coefficient_is_the_papers_sigma_per_speed() {
    let (r, l, c) = (0.5 * B.diameter, B.length, B.clearance);
    let sigma_paper = |omega: f64| B.viscosity * omega * r * l * (r / c).powi(2) * (l / B.diameter).powi(2);
    assert!((B.squeeze_coefficient() * 314.0 - sigma_paper(314.0)).abs() < 1e-14 * sigma_paper(314.0));
}

/// Mirror symmetry: reflecting the state in the x axis (y → −y, ẏ → −ẏ) and
/// reversing the spin reflects the force. (Reversing spin and velocities
/// alone does *not* reverse the force: the other half of the film carries the
/// pressure; see `reversal_differs_by_the_full_film_force`.)
#[test]
fn mirror_symmetry_with_reversed_spin() {
    let mut rng = SplitMix(7);
    let c = B.clearance;
    for _ in 0..500 {
        let pos = polar(1.2 * rng.uniform() * c, 2.0 * PI * rng.uniform());
        let omega = rng.sign() * 1200.0 * rng.uniform();
        let vel = polar(3.0 * 1200.0 * c * rng.uniform(), 2.0 * PI * rng.uniform());
        let f = B.force(pos, vel, omega);
        let m = B.force([pos[0], -pos[1]], [vel[0], -vel[1]], -omega);
        assert!(norm(sub(m, [f[0], -f[1]])) <= 1e-12 * norm(f), "{f:?} vs mirrored {m:?}");
    }
}

/// Isotropy: rotating the frame rotates the force, in the film, in the
/// regularised zone and against the wall.
#[test]
fn rotation_of_the_frame_rotates_the_force() {
    let mut rng = SplitMix(11);
    let c = B.clearance;
    for _ in 0..500 {
        let pos = polar(1.5 * rng.uniform() * c, 2.0 * PI * rng.uniform());
        let omega = rng.sign() * 1200.0 * rng.uniform();
        let vel = polar(3.0 * 1200.0 * c * rng.uniform(), 2.0 * PI * rng.uniform());
        let angle = 2.0 * PI * rng.uniform();
        let f = B.force(pos, vel, omega);
        let g = B.force(rotate(pos, angle), rotate(vel, angle), omega);
        assert!(norm(sub(g, rotate(f, angle))) <= 1e-11 * norm(f), "{f:?} rotated vs {g:?}");
    }
}

/// Reversing Ω and the velocities swaps the cavitated and the loaded half of
/// the film: `F(Ω, v) − F(−Ω, −v)` is the force of the full (uncavitated)
/// 2π film, which the quadrature integrates without the cut-off. The radial
/// part of the static force stays restoring under the reversal.
#[test]
fn reversal_differs_by_the_full_film_force() {
    let mut rng = SplitMix(13);
    let c = B.clearance;
    for _ in 0..200 {
        let pos = polar(0.95 * rng.uniform().sqrt() * c, 2.0 * PI * rng.uniform());
        let omega = rng.sign() * 1200.0 * rng.uniform();
        let vel = polar(3.0 * 1200.0 * c * rng.uniform(), 2.0 * PI * rng.uniform());
        let diff = sub(B.force(pos, vel, omega), B.force(pos, [-vel[0], -vel[1]], -omega));
        let full = reference_force(&B, pos, vel, omega, Film::Full);
        let scale = norm(B.force(pos, vel, omega)).max(norm(full));
        assert!(norm(sub(diff, full)) <= 1e-8 * scale, "{diff:?} vs full film {full:?}");
    }
    let pos = [0.0, -0.6 * c];
    for &omega in &[500.0, -500.0] {
        assert!(B.force(pos, [0.0, 0.0], omega)[1] > 0.0, "static radial force restoring at Ω = {omega}");
    }
}

/// At Ω = 0 the squeeze film only dissipates: F·v < 0 for any v ≠ 0, also in
/// the regularised zone short of the wall.
#[test]
fn pure_squeeze_dissipates() {
    let mut rng = SplitMix(17);
    let c = B.clearance;
    for _ in 0..1000 {
        let pos = polar(rng.uniform() * c, 2.0 * PI * rng.uniform());
        let vel = polar(10f64.powf(-6.0 + 8.0 * rng.uniform()), 2.0 * PI * rng.uniform());
        let f = B.force(pos, vel, 0.0);
        assert!(f[0] * vel[0] + f[1] * vel[1] < 0.0, "pos {pos:?}, vel {vel:?}: {f:?}");
    }
}

fn assert_finite(t: &ForceTangent, what: &str) {
    let all = t.force.iter().chain(t.d_position.iter().flatten()).chain(t.d_velocity.iter().flatten());
    for v in all {
        assert!(v.is_finite(), "{what}: {t:?}");
    }
}

#[test]
fn finite_everywhere_on_a_grid() {
    let c = B.clearance;
    let eps_grid = [0.0, 1e-12, 0.1, 0.5, 0.9, 0.97, 0.98, 0.980_000_001, 0.99, 1.0, 1.000_001, 1.01, 1.5, 2.0, 3.0];
    let vel_grid = [0.0, 1e-9, -1e-3, 1.0, -1.0, 100.0, -100.0];
    let speed_grid = [0.0, 1e-9, -1e-9, 1.0, -1.0, 1200.0, -1200.0, 1e4, -1e4];
    let mut count = 0;
    for &eps in &eps_grid {
        for k in 0..8 {
            let pos = polar(eps * c, k as f64 * PI / 4.0 + 0.1);
            for &vx in &vel_grid {
                for &vy in &vel_grid {
                    for &omega in &speed_grid {
                        let t = B.force_and_tangent(pos, [vx, vy], omega);
                        let what = format!("ε {eps}, pos {pos:?}, v [{vx}, {vy}], Ω {omega}");
                        assert_finite(&t, &what);
                        assert_eq!(t.force, B.force(pos, [vx, vy], omega), "{what}");
                        count += 1;
                    }
                }
            }
        }
    }
    // Exact zeros and the exact axes (α quadrant edge cases of the paper).
    for pos in [[0.0, 0.0], [0.0, 0.5 * c], [0.5 * c, 0.0], [-0.5 * c, 0.0], [0.0, -2.0 * c]] {
        for vel in [[0.0, 0.0], [0.1, 0.0], [0.0, -0.1]] {
            for omega in [0.0, 100.0, -100.0] {
                assert_finite(&B.force_and_tangent(pos, vel, omega), "axes");
            }
        }
    }
    assert!(count > 40_000);
}

#[test]
fn at_rest_only_the_wall_acts() {
    let c = B.clearance;
    for &eps in &[0.0, 0.5, 0.99, 1.0] {
        assert_eq!(B.force(polar(eps * c, 0.7), [0.0, 0.0], 0.0), [0.0, 0.0]);
    }
    // A journal lying on the wall at rest (run-up from rest): the wall pushes
    // it back radially with k_w (ε − 1) c.
    let pos = [0.0, -1.001 * c];
    let f = B.force(pos, [0.0, 0.0], 0.0);
    let expected = B.wall_stiffness * 0.001 * c;
    assert!(f[0] == 0.0 && (f[1] - expected).abs() <= 1e-9 * expected, "{f:?}");
}

#[test]
fn continuous_across_the_film_limit_and_the_wall() {
    let mut rng = SplitMix(19);
    let c = B.clearance;
    for _ in 0..300 {
        let phi = 2.0 * PI * rng.uniform();
        let omega = rng.sign() * 1200.0 * rng.uniform();
        let vel = polar(3.0 * 1200.0 * c * rng.uniform(), 2.0 * PI * rng.uniform());
        for &eps in &[FILM_ECCENTRICITY_LIMIT, 1.0] {
            let delta = 1e-9;
            let below = B.force(polar(eps * (1.0 - delta) * c, phi), vel, omega);
            let above = B.force(polar(eps * (1.0 + delta) * c, phi), vel, omega);
            // Film: relative slope |∂F/∂ε|/|F| ≲ 10²·ε_s at ε_s; wall: k_w c Δε.
            let bound = 1e-6 * norm(below) + B.wall_stiffness * c * 2.0 * delta;
            assert!(norm(sub(above, below)) <= bound, "ε {eps}: {below:?} vs {above:?}");
        }
    }
}

#[test]
fn continuous_as_speed_tends_to_zero() {
    let mut rng = SplitMix(23);
    let c = B.clearance;
    for _ in 0..300 {
        let pos = polar(1.2 * rng.uniform() * c, 2.0 * PI * rng.uniform());
        let vel = polar(1e-3 * rng.uniform(), 2.0 * PI * rng.uniform());
        let f0 = B.force(pos, vel, 0.0);
        for &omega in &[1e-9, -1e-9] {
            let f = B.force(pos, vel, omega);
            assert!(norm(sub(f, f0)) <= 1e-6 * norm(f0) + 1e-12, "Ω {omega}: {f:?} vs {f0:?}");
        }
    }
    // No velocity: the film force vanishes with the speed (inside the film).
    let f = B.force([0.1 * c, -0.5 * c], [0.0, 0.0], 1e-9);
    let f_ref = B.force([0.1 * c, -0.5 * c], [0.0, 0.0], 1.0);
    assert!(norm(f) <= 1.000_001e-9 * norm(f_ref) && norm(f) > 0.0);
}

/// Fourth-order (five-point) central differences of `force` in each position
/// and velocity component: `f'(0) ≈ [f(−2h) − 8f(−h) + 8f(h) − f(2h)]/(12h)`.
/// Fourth order because, in the regularised zone, the force is sharply peaked
/// in the direction of w (width ~ 1 − ε_s): a second-order difference needs
/// steps so small that the round-off of a large wall force shows. For the same
/// reason the velocity differences are taken on `brg` without its wall (the
/// wall force does not depend on the velocity; the caller checks that the
/// analytic velocity tangent is the same with and without the wall).
fn finite_difference(brg: &ShortBearing, pos: [f64; 2], vel: [f64; 2], omega: f64, dx: f64, dv: f64) -> ForceTangent {
    let no_wall = ShortBearing { wall_stiffness: 0.0, ..*brg };
    let stencil = [(-2.0, 1.0), (-1.0, -8.0), (1.0, 8.0), (2.0, -1.0)];
    let mut d_position = [[0.0; 2]; 2];
    let mut d_velocity = [[0.0; 2]; 2];
    for j in 0..2 {
        for &(k, weight) in &stencil {
            let mut p = pos;
            p[j] += k * dx;
            let fp = brg.force(p, vel, omega);
            let mut v = vel;
            v[j] += k * dv;
            let fv = no_wall.force(pos, v, omega);
            for i in 0..2 {
                d_position[i][j] += weight * fp[i] / (12.0 * dx);
                d_velocity[i][j] += weight * fv[i] / (12.0 * dv);
            }
        }
    }
    ForceTangent { force: brg.force(pos, vel, omega), d_position, d_velocity }
}

#[test]
fn tangent_matches_central_differences() {
    let mut rng = SplitMix(29);
    let c = B.clearance;
    let mut worst = 0.0f64;
    let mut checked = 0;
    for i in 0..3000 {
        // Film states (ε ≤ 0.95) and states in the regularised zone and
        // against the wall, kept clear of the kinks at ε_s and 1.
        let eps = match i % 4 {
            0 => 0.985 + 0.01 * rng.uniform(),
            1 => 1.05 + 2.0 * rng.uniform(),
            _ => 0.95 * rng.uniform().sqrt(),
        };
        let pos = polar(eps * c, 2.0 * PI * rng.uniform());
        let omega = if i % 7 == 0 { 0.0 } else { rng.sign() * 1200.0 * rng.uniform() };
        let v_max = 3.0 * if omega == 0.0 { 1200.0 } else { omega.abs() } * c;
        let vel = if i % 9 == 4 { [0.0, 0.0] } else { polar(v_max * rng.uniform(), 2.0 * PI * rng.uniform()) };
        // Keep away from w = (P, Q) = 0, where the force is not differentiable.
        let eps_film = eps.min(FILM_ECCENTRICITY_LIMIT) / eps.max(1e-300);
        let (p, q) =
            (omega * pos[0] * eps_film / c - 2.0 * vel[1] / c, omega * pos[1] * eps_film / c + 2.0 * vel[0] / c);
        let w = p.hypot(q);
        if w < 1.0 {
            continue;
        }
        // Steps: 1e-5 of the clearance for positions; for velocities 1e-4 of
        // the velocity that moves w = (P, Q) by its own size, W c/2 (the force
        // is homogeneous in w, so that relative step sets the truncation error,
        // and it is large enough for the round-off of a big wall force).
        let dx = 1e-5 * c;
        let dv = 1e-4 * 0.5 * w * c;
        let t = B.force_and_tangent(pos, vel, omega);
        let fd = finite_difference(&B, pos, vel, omega, dx, dv);
        assert_eq!(t.force, fd.force);
        let no_wall = ShortBearing { wall_stiffness: 0.0, ..B };
        assert_eq!(t.d_velocity, no_wall.force_and_tangent(pos, vel, omega).d_velocity);
        let ep = mat_norm(mat_sub(t.d_position, fd.d_position)) / mat_norm(fd.d_position);
        let ev = mat_norm(mat_sub(t.d_velocity, fd.d_velocity)) / mat_norm(fd.d_velocity);
        worst = worst.max(ep).max(ev);
        assert!(ep < 1e-5 && ev < 1e-5, "state {i}: pos {pos:?} vel {vel:?} Ω {omega}: {t:?} vs {fd:?}");
        checked += 1;
    }
    assert!(checked > 2000);
    println!("worst relative Jacobian error vs central differences over {checked} states: {worst:e}");
}

/// At w = 0 (rest) the film force is not differentiable in the velocity; the
/// tangent returned there is the mean of the one-sided tangents along any
/// pair of opposite directions.
#[test]
fn tangent_at_rest_is_the_mean_of_the_one_sided_tangents() {
    let c = B.clearance;
    for &eps in &[0.0, 0.4, 0.9, 0.99] {
        let pos = polar(eps * c, -1.2);
        let at_rest = B.force_and_tangent(pos, [0.0, 0.0], 0.0);
        assert_eq!(at_rest.force, [0.0, 0.0]);
        for k in 0..6 {
            let v = polar(1e-3, k as f64 * 0.9);
            let plus = B.force_and_tangent(pos, v, 0.0).d_velocity;
            let minus = B.force_and_tangent(pos, [-v[0], -v[1]], 0.0).d_velocity;
            let mut mean = [[0.0; 2]; 2];
            for i in 0..2 {
                for j in 0..2 {
                    mean[i][j] = 0.5 * (plus[i][j] + minus[i][j]);
                }
            }
            let err = mat_norm(mat_sub(at_rest.d_velocity, mean)) / mat_norm(mean);
            assert!(err < 1e-12, "ε {eps}: {:?} vs {mean:?}", at_rest.d_velocity);
        }
    }
    // At the centre the squeeze film is linear: damping 2πσ₀/c in every direction.
    let t = B.force_and_tangent([0.0, 0.0], [0.0, 0.0], 0.0);
    let damping = 2.0 * PI * B.squeeze_coefficient() / c;
    let expected = [[-damping, 0.0], [0.0, -damping]];
    assert!(mat_norm(mat_sub(t.d_velocity, expected)) < 1e-12 * damping, "{:?}", t.d_velocity);
}
