//! Checks of the journal bearings' drag torque (`forces::drive_torque::
//! bearing_drag`) against an independent quadrature of the shear stress on
//! the journal, and against its analytic limits (Petroff; the static short
//! bearing).
//!
//! # The reference quadrature
//!
//! In the film (thickness `h(θ) = c − x cos θ − y sin θ` ≪ R) the
//! circumferential velocity across the gap is Couette plus pressure flow,
//! and the shear stress the oil exerts on the journal surface, against its
//! motion, is
//!
//! ```text
//!   τ_j = η ΩR/h + (h/2) (1/R) ∂p⁺/∂θ,
//! ```
//!
//! with the short-bearing pressure `p = (3η/h³)(z² − L²/4) B(θ)`,
//! `B = Ω ∂h/∂θ + 2 ∂h/∂t`, cut to `p⁺ = max(p, 0)` (π-film). The drag torque
//! is `T = R² ∫₀^{2π} ∫ τ_j dz dθ`; the Couette part over the whole film (oil
//! fills the cavitated arc too), the pressure part where `p > 0`. The axial
//! integral is analytic (`∫ (z² − L²/4) dz = −L³/6`), and
//! `∂(B/h³)/∂θ = B_θ/h³ − 3B h_θ/h⁴` with `B_θ = Ω h_θθ + 2 h_tθ`. The θ
//! integral is adaptive Gauss–Kronrod, split at the zeros of `B` (the kinks
//! of `p⁺`). Nothing of the closed form is used: not the integration by
//! parts that turns the pressure part into `½ r × F`, not the film force, not
//! `∫ dθ/h = 2π/(c√(1 − ε²))`.

use rotorbed_core::forces::drive_torque::bearing_drag;
use rotorbed_core::forces::oil_film::{ShortBearing, FILM_ECCENTRICITY_LIMIT};
use std::f64::consts::PI;

mod common;
use common::{around_the_film, SplitMix};

/// The paper's bearing (docs/model.md).
const B: ShortBearing =
    ShortBearing { length: 10e-3, diameter: 20e-3, clearance: 0.3e-3, viscosity: 0.04, wall_stiffness: 1e9 };

fn polar(radius: f64, angle: f64) -> [f64; 2] {
    [radius * angle.cos(), radius * angle.sin()]
}

/// The drag torque by quadrature of the shear stress (module docs), with
/// its Couette and pressure parts apart.
fn reference_drag(brg: &ShortBearing, pos: [f64; 2], vel: [f64; 2], omega: f64) -> [f64; 2] {
    let (c, l, r, eta) = (brg.clearance, brg.length, 0.5 * brg.diameter, brg.viscosity);
    let [x, y] = pos;
    let [vx, vy] = vel;
    let integrand = move |th: f64| {
        let (s, co) = th.sin_cos();
        let h = c - x * co - y * s;
        let h_th = x * s - y * co;
        let h_thth = x * co + y * s;
        let h_t = -vx * co - vy * s;
        let h_tth = vx * s - vy * co;
        let b = omega * h_th + 2.0 * h_t;
        let couette = r * r * eta * omega * r * l / h;
        // ∫ ∂p/∂θ dz where p > 0 (B < 0), Pa/rad·m.
        let dp = if b < 0.0 {
            let b_th = omega * h_thth + 2.0 * h_tth;
            -(eta * l * l * l / 2.0) * (b_th / (h * h * h) - 3.0 * b * h_th / (h * h * h * h))
        } else {
            0.0
        };
        [couette, r * r * (h / (2.0 * r)) * dp]
    };
    around_the_film(&integrand, omega * x - 2.0 * vy, omega * y + 2.0 * vx)
}

/// Petroff's law for a centred journal: `T = 2π η Ω R³ L / c`.
fn petroff(brg: &ShortBearing, omega: f64) -> f64 {
    let r = 0.5 * brg.diameter;
    2.0 * PI * brg.viscosity * omega * r.powi(3) * brg.length / brg.clearance
}

#[test]
fn centred_journal_follows_petroff() {
    for omega in [1.0, 1047.2, -300.0] {
        let t = bearing_drag(&B, [0.0, 0.0], [0.0, 0.0], omega);
        let p = petroff(&B, omega);
        assert!((t - p).abs() <= 1e-15 * p.abs(), "Ω {omega}: {t} vs Petroff {p}");
        let q = reference_drag(&B, [0.0, 0.0], [0.0, 0.0], omega);
        assert!((q[0] + q[1] - p).abs() <= 1e-12 * p.abs(), "quadrature {q:?} vs Petroff {p}");
    }
    // 8.77e-3 N·m a bearing at 10000 rpm.
    assert!((petroff(&B, 10000.0 * PI / 30.0) - 8.773e-3).abs() < 1e-6);
}

/// A journal at rest at eccentricity ε: the short-bearing friction torque
/// `2π η Ω R³ L /(c √(1 − ε²))` plus `½ ε c F_t`, with Ocvirk's tangential
/// force `F_t = π η Ω R L³ ε / (4 c² (1 − ε²)^{3/2})`:
/// `T = 2π η Ω R³ L /(c √(1 − ε²)) + π η Ω R L³ ε² / (8 c (1 − ε²)^{3/2})`.
#[test]
fn static_eccentric_journal_matches_the_short_bearing_friction() {
    let (c, l, r, eta) = (B.clearance, B.length, 0.5 * B.diameter, B.viscosity);
    for eps in [0.1f64, 0.5, 0.8, 0.95] {
        for omega in [500.0, -500.0] {
            for phi in [-0.5 * PI, 0.4, 2.0] {
                let d = 1.0 - eps * eps;
                let expected = 2.0 * PI * eta * omega * r.powi(3) * l / (c * d.sqrt())
                    + PI * eta * omega * r * l.powi(3) * eps * eps / (8.0 * c * d.powf(1.5));
                let t = bearing_drag(&B, polar(eps * c, phi), [0.0, 0.0], omega);
                assert!((t - expected).abs() <= 1e-12 * expected.abs(), "ε {eps} Ω {omega}: {t} vs {expected}");
            }
        }
    }
}

#[test]
fn closed_form_matches_the_shear_quadrature_at_random_states() {
    let mut rng = SplitMix(0xD1A6_0001);
    let c = B.clearance;
    let mut worst = 0.0f64;
    let n_states = 1000;
    for i in 0..n_states {
        let pos = polar(0.95 * rng.uniform().sqrt() * c, 2.0 * PI * rng.uniform());
        let omega = if i % 10 == 0 { 0.0 } else { rng.sign() * 1200.0 * rng.uniform() };
        let v_max = 3.0 * if omega == 0.0 { 1200.0 } else { omega.abs() } * c;
        let vel = if i % 10 == 5 { [0.0, 0.0] } else { polar(v_max * rng.uniform(), 2.0 * PI * rng.uniform()) };
        let q = reference_drag(&B, pos, vel, omega);
        let t = bearing_drag(&B, pos, vel, omega);
        let scale = q[0].abs() + q[1].abs();
        let err = (t - q[0] - q[1]).abs() / scale.max(1e-300);
        worst = worst.max(err);
        assert!(err < 1e-9, "state {i}: pos {pos:?} vel {vel:?} Ω {omega}: {t} vs quadrature {q:?} ({err:e})");
    }
    println!("worst relative error of the drag torque vs the shear quadrature over {n_states} states: {worst:e}");
}

/// The drag opposes the spin of a centred or statically loaded journal, and
/// reversing the spin of a journal at rest reverses the torque exactly (the
/// mirror of the film).
#[test]
fn drag_opposes_the_spin() {
    let c = B.clearance;
    for eps in [0.0, 0.3, 0.9, 0.97] {
        let pos = polar(eps * c, -1.3);
        let t = bearing_drag(&B, pos, [0.0, 0.0], 700.0);
        assert!(t > 0.0);
        let reversed = bearing_drag(&B, pos, [0.0, 0.0], -700.0);
        assert!((reversed + t).abs() <= 1e-14 * t, "{reversed} vs {t}");
    }
    assert_eq!(bearing_drag(&B, [0.1 * c, -0.5 * c], [0.0, 0.0], 0.0), 0.0);
}

/// Beyond ε_s the film (force and drag) is that of the radially projected
/// position: the torque is continuous at ε_s and at the wall, and finite on
/// the wall, where the journals start a run-up from rest.
#[test]
fn continuous_across_the_film_limit_and_finite_on_the_wall() {
    let mut rng = SplitMix(31);
    let c = B.clearance;
    for _ in 0..300 {
        let phi = 2.0 * PI * rng.uniform();
        let omega = rng.sign() * 1200.0 * rng.uniform();
        let vel = polar(3.0 * 1200.0 * c * rng.uniform(), 2.0 * PI * rng.uniform());
        for eps in [FILM_ECCENTRICITY_LIMIT, 1.0] {
            let delta = 1e-9;
            let below = bearing_drag(&B, polar(eps * (1.0 - delta) * c, phi), vel, omega);
            let above = bearing_drag(&B, polar(eps * (1.0 + delta) * c, phi), vel, omega);
            assert!((above - below).abs() <= 1e-6 * below.abs().max(1e-12), "ε {eps}: {below} vs {above}");
        }
        let on_wall = bearing_drag(&B, polar(1.001 * c, phi), vel, omega);
        let projected = bearing_drag(&B, polar(FILM_ECCENTRICITY_LIMIT * c, phi), vel, omega);
        assert!(on_wall.is_finite() && (on_wall - projected).abs() <= 1e-9 * projected.abs().max(1e-12));
    }
}

/// The film state the drag reads (`ShortBearing::film`) is the force law's:
/// inside the wall its force is `ShortBearing::force` bit for bit; beyond
/// the wall the law's force less the film's is the wall's radial
/// `−k_w (ε − 1) c e_r`; its position is the journal's inside `ε_s` and the
/// radial projection onto `ε_s` beyond, with `1 − ε²` of that position.
#[test]
fn the_film_state_is_the_force_laws() {
    let mut rng = SplitMix(47);
    let c = B.clearance;
    for i in 0..2000 {
        let eps = 1.2 * rng.uniform();
        let (phi, vel_angle) = (2.0 * PI * rng.uniform(), 2.0 * PI * rng.uniform());
        let pos = polar(eps * c, phi);
        let omega = if i % 7 == 0 { 0.0 } else { rng.sign() * 1200.0 * rng.uniform() };
        let vel = polar(3.0 * 1200.0 * c * rng.uniform(), vel_angle);
        let film = B.film(pos, vel, omega);
        let force = B.force(pos, vel, omega);
        let eps_film = eps.min(FILM_ECCENTRICITY_LIMIT);
        let e_r = polar(1.0, phi);
        for k in 0..2 {
            assert!((film.position[k] - eps_film * c * e_r[k]).abs() < 1e-15 * c, "{i}: {:?}", film.position);
        }
        assert!((film.one_minus_eps2 - (1.0 - eps_film * eps_film)).abs() < 1e-14, "{i}");
        if eps < 1.0 {
            assert_eq!(film.force, force, "{i}: ε = {eps}");
        } else {
            let wall = B.wall_stiffness * (eps - 1.0) * c;
            for k in 0..2 {
                let expected = -wall * e_r[k];
                let scale = wall + force[0].abs() + force[1].abs();
                assert!((force[k] - film.force[k] - expected).abs() < 1e-12 * scale, "{i}: ε = {eps}");
            }
        }
    }
}
