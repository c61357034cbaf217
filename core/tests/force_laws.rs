//! Property tests of the force laws over their whole parameter ranges
//! (proptest: random cases, shrunk to a minimal one on failure).
//!
//! Each property is a law of the physics that a plausible bug breaks:
//!
//! * **Isotropy of the film** (`ShortBearing`): the bearing is round, so
//!   rotating the journal's position and velocity by any angle rotates the
//!   force by that angle and its tangents by `R D Rᵀ`. A sign error or a
//!   wrong branch in one quadrant (the paper's `α` formula has one) breaks
//!   it. Reflecting the state in the x axis while reversing the spin
//!   reflects the force (`M F`, `M D M`): a wrong sign of `Ω` somewhere
//!   breaks that.
//! * **Continuity of the film** across the regularisation `ε_s = 0.98` and
//!   the wall `ε = 1`: the limits from both sides, each extrapolated
//!   linearly from two points on its side, agree. A projection onto the
//!   wrong radius or a wall force with an offset jumps by `O(|F|)` there.
//! * **Friction at the casing dissipates** (`Rub`): its power on the slip of
//!   the disc's surface over the casing, `(F·t) v_t` with
//!   `v_t = v·t + Ω R_d`, is never positive, for either sign of `Ω`, any
//!   whirl and any multiplier; and the normal part pushes the disc back
//!   with exactly `F_n`.
//! * **The looseness law** (`Looseness`, paper eqs. (1)–(2)) is monotone
//!   (a support only pushes back), restoring, zero at the seat and
//!   Lipschitz with the larger stiffness: continuous at the seat and at the
//!   gap, where the literal reading `F = −k_f(y) y` jumps by `(k_f3 − k_f2) δ`.
//!
//! The states are drawn in the units the laws are written in (clearances,
//! rates `|v|/c`), parameters log-uniformly across their physical decades.

use proptest::prelude::*;
use rotorbed_core::forces::looseness::Looseness;
use rotorbed_core::forces::oil_film::{ShortBearing, FILM_ECCENTRICITY_LIMIT};
use rotorbed_core::forces::rub::Rub;
use std::f64::consts::{FRAC_PI_2, TAU};

type Vec2 = [f64; 2];
type Mat2 = [[f64; 2]; 2];

fn norm(v: Vec2) -> f64 {
    v[0].hypot(v[1])
}
fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}
fn dot(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn polar(radius: f64, angle: f64) -> Vec2 {
    [radius * angle.cos(), radius * angle.sin()]
}
/// `Q v` for the orthogonal matrix `q`.
fn apply(q: Mat2, v: Vec2) -> Vec2 {
    [q[0][0] * v[0] + q[0][1] * v[1], q[1][0] * v[0] + q[1][1] * v[1]]
}
/// `Q D Qᵀ`.
fn conjugate(q: Mat2, d: Mat2) -> Mat2 {
    let mut out = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            out[i][j] =
                (0..2).flat_map(|k| (0..2).map(move |l| (k, l))).map(|(k, l)| q[i][k] * d[k][l] * q[j][l]).sum();
        }
    }
    out
}
fn mat_norm(m: Mat2) -> f64 {
    m.iter().flatten().map(|v| v * v).sum::<f64>().sqrt()
}
fn mat_sub(a: Mat2, b: Mat2) -> Mat2 {
    [[a[0][0] - b[0][0], a[0][1] - b[0][1]], [a[1][0] - b[1][0], a[1][1] - b[1][1]]]
}
fn rotation(angle: f64) -> Mat2 {
    let (s, c) = angle.sin_cos();
    [[c, -s], [s, c]]
}
const MIRROR: Mat2 = [[1.0, 0.0], [0.0, -1.0]];

// ------------------------------------------------------------- strategies

/// Log-uniform in `[lo, hi]`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..=hi.ln()).prop_map(f64::exp)
}

/// A value of either sign, log-uniform in magnitude, or exactly zero.
fn signed(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 8 => (log_uniform(lo, hi), any::<bool>()).prop_map(|(m, neg)| if neg { -m } else { m })]
}

/// A short bearing from a watch to a turbine, in SI units.
fn bearing() -> impl Strategy<Value = ShortBearing> {
    (
        log_uniform(1e-3, 0.2),
        log_uniform(2e-3, 0.5),
        log_uniform(1e-6, 1e-3),
        log_uniform(1e-4, 1.0),
        log_uniform(1e6, 1e12),
    )
        .prop_map(|(length, diameter, clearance, viscosity, wall_stiffness)| ShortBearing {
            length,
            diameter,
            clearance,
            viscosity,
            wall_stiffness,
        })
}

/// Eccentricity ratio: the film, the regularised zone, the wall, and the
/// neighbourhoods of both kinks.
fn eccentricity() -> impl Strategy<Value = f64> {
    prop_oneof![
        0.0..1.5f64,
        (-1e-3..1e-3f64).prop_map(|d| FILM_ECCENTRICITY_LIMIT + d),
        (-1e-3..1e-3f64).prop_map(|d| 1.0 + d),
    ]
}

/// A journal state in clearance units: (ε, direction, velocity rate |v|/c
/// in rad/s, velocity direction, spin in rad/s).
fn journal() -> impl Strategy<Value = (f64, f64, f64, f64, f64)> {
    (eccentricity(), 0.0..TAU, prop_oneof![1 => Just(0.0), 6 => log_uniform(1e-3, 1e4)], 0.0..TAU, signed(1e-3, 2e4))
}

/// Whether `eps` is within `margin` of a kink (tangents jump there).
fn near_kink(eps: f64, margin: f64) -> bool {
    (eps - FILM_ECCENTRICITY_LIMIT).abs() < margin || (eps - 1.0).abs() < margin
}

/// Relative round-off amplification of the film force: `F` is homogeneous
/// of degree 1 in `w = (Ωx̄ − 2ẏ/c, Ωȳ + 2ẋ/c)`, so when the spin and
/// squeeze parts of `w` nearly cancel its relative error grows by their
/// sum over `|w|`.
fn conditioning(b: &ShortBearing, pos: Vec2, vel: Vec2, speed: f64) -> f64 {
    let c = b.clearance;
    let eps = (norm(pos) / c).min(FILM_ECCENTRICITY_LIMIT);
    let w = [speed * pos[0] / c - 2.0 * vel[1] / c, speed * pos[1] / c + 2.0 * vel[0] / c];
    let parts = speed.abs() * eps + 2.0 * norm(vel) / c;
    if parts == 0.0 {
        1.0
    } else {
        (parts / norm(w)).max(1.0)
    }
}

/// Round-off amplification inside the closed-form π-film: with `x = s/√d`
/// (`s` the film position along `t`, `d = 1 − |r̄|²`), `π/2 + atan x`
/// cancels as `x → −∞` (the journal moving away from the film's pressure
/// zone, near the wall), and with it the sums in `Φ_ss ∝ g (d + 3s²) + 3s`
/// and `Φ_ns ∝ n (3gs + 2 + s²/e)`: each sum's relative error grows by the
/// sum of its terms' magnitudes over its own.
fn film_conditioning(b: &ShortBearing, pos: Vec2, vel: Vec2, speed: f64) -> f64 {
    let c = b.clearance;
    let mut r = [pos[0] / c, pos[1] / c];
    let eps = norm(r);
    if eps > FILM_ECCENTRICITY_LIMIT {
        r = [r[0] * FILM_ECCENTRICITY_LIMIT / eps, r[1] * FILM_ECCENTRICITY_LIMIT / eps];
    }
    let w = [speed * r[0] - 2.0 * vel[1] / c, speed * r[1] + 2.0 * vel[0] / c];
    if norm(w) == 0.0 {
        return 1.0;
    }
    let t = [w[1] / norm(w), -w[0] / norm(w)];
    let (s, d) = (dot(r, t), 1.0 - dot(r, r));
    let e = d + s * s;
    let x = s / d.sqrt();
    let angle = FRAC_PI_2 + x.atan();
    let g = angle / d.sqrt();
    let ratio = |terms: &[f64]| terms.iter().map(|v| v.abs()).sum::<f64>() / terms.iter().sum::<f64>().abs();
    let ss = ratio(&[g * (d + 3.0 * s * s), 3.0 * s]);
    let ns = ratio(&[3.0 * g * s, 2.0, s * s / e]);
    (FRAC_PI_2 + x.atan().abs()) / angle * ss.max(ns)
}

/// The size of the two parts the force sums, the film's and the wall's
/// `−k_w (1 − 1/ε) r` (for `ε > 1`), and of the wall's stiffness (0 inside
/// the wall). The parts can nearly cancel (a squeeze film pulling against
/// the wall), so round-off is relative to them, not to their sum.
fn parts(b: &ShortBearing, pos: Vec2, force: Vec2) -> (f64, f64) {
    let eps = norm(pos) / b.clearance;
    if eps <= 1.0 {
        return (norm(force), 0.0);
    }
    let k = -b.wall_stiffness * (1.0 - 1.0 / eps);
    let wall = [k * pos[0], k * pos[1]];
    (norm(sub(force, wall)) + norm(wall), b.wall_stiffness)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// Rotating the journal's position and velocity rotates the film force
    /// and its tangents (in the film, the regularised zone and the wall).
    #[test]
    fn film_force_turns_with_the_journal_state(
        b in bearing(), (eps, phi, rate, psi, speed) in journal(), angle in 0.0..TAU,
    ) {
        let c = b.clearance;
        let (pos, vel) = (polar(eps * c, phi), polar(rate * c, psi));
        let q = rotation(angle);
        let f = b.force_and_tangent(pos, vel, speed);
        let g = b.force_and_tangent(apply(q, pos), apply(q, vel), speed);
        let cond = conditioning(&b, pos, vel, speed) * film_conditioning(&b, pos, vel, speed);
        // The wall force k_w (1 − 1/ε) r loses relative precision as ε → 1.
        let wall_roundoff = 1e-14 * b.wall_stiffness * c;
        let err = norm(sub(g.force, apply(q, f.force)));
        let (size, k_w) = parts(&b, pos, f.force);
        prop_assert!(err <= 1e-11 * cond * size + wall_roundoff,
            "force {:?}, rotated state gives {:?}, expected {:?} (error {err:e})", f.force, g.force, apply(q, f.force));
        if !near_kink(eps, 1e-9) {
            let (dp, dv) = (conjugate(q, f.d_position), conjugate(q, f.d_velocity));
            let e_p = mat_norm(mat_sub(g.d_position, dp));
            let e_v = mat_norm(mat_sub(g.d_velocity, dv));
            prop_assert!(e_p <= 1e-9 * cond * (mat_norm(dp) + k_w) + wall_roundoff / c, "∂F/∂x {:?} vs {dp:?}", g.d_position);
            prop_assert!(e_v <= 1e-9 * cond * mat_norm(dv), "∂F/∂ẋ {:?} vs {dv:?}", g.d_velocity);
        }
    }

    /// Reflecting the state in the x axis and reversing the spin reflects
    /// the force and its tangents.
    #[test]
    fn film_force_mirrors_with_reversed_spin(b in bearing(), (eps, phi, rate, psi, speed) in journal()) {
        let c = b.clearance;
        let (pos, vel) = (polar(eps * c, phi), polar(rate * c, psi));
        let f = b.force_and_tangent(pos, vel, speed);
        let m = b.force_and_tangent(apply(MIRROR, pos), apply(MIRROR, vel), -speed);
        let cond = conditioning(&b, pos, vel, speed) * film_conditioning(&b, pos, vel, speed);
        // Reflection is exact in floating point except for the sign of Ω's
        // products, so the tolerance is round-off only.
        let err = norm(sub(m.force, apply(MIRROR, f.force)));
        let (size, k_w) = parts(&b, pos, f.force);
        prop_assert!(err <= 1e-12 * cond * size + 1e-14 * b.wall_stiffness * c,
            "{:?} mirrored vs {:?}", f.force, m.force);
        if !near_kink(eps, 1e-9) {
            let dp = conjugate(MIRROR, f.d_position);
            let dv = conjugate(MIRROR, f.d_velocity);
            prop_assert!(mat_norm(mat_sub(m.d_position, dp)) <= 1e-10 * cond * (mat_norm(dp) + k_w) + 1e-14 * b.wall_stiffness);
            prop_assert!(mat_norm(mat_sub(m.d_velocity, dv)) <= 1e-10 * cond * mat_norm(dv));
        }
    }

    /// The film force is continuous across `ε_s` and the wall: the limits
    /// from inside and outside, each extrapolated linearly from two points
    /// at `η` and `2η` (relative) on its side, agree to the extrapolation's
    /// `O(η²)` error.
    #[test]
    fn film_force_is_continuous_across_the_regularisation_and_the_wall(
        b in bearing(), phi in 0.0..TAU, rate in prop_oneof![Just(0.0), log_uniform(1e-3, 1e4)], psi in 0.0..TAU,
        speed in signed(1e-3, 2e4), at_wall in any::<bool>(),
    ) {
        let c = b.clearance;
        let kink = if at_wall { 1.0 } else { FILM_ECCENTRICITY_LIMIT };
        let vel = polar(rate * c, psi);
        let at = |k: f64| b.force(polar(kink * (1.0 + k * 1e-7) * c, phi), vel, speed);
        let (in2, in1, out1, out2) = (at(-2.0), at(-1.0), at(1.0), at(2.0));
        let inside = [2.0 * in1[0] - in2[0], 2.0 * in1[1] - in2[1]];
        let outside = [2.0 * out1[0] - out2[0], 2.0 * out1[1] - out2[1]];
        let scale = norm(in2).max(norm(out2));
        let jump = norm(sub(inside, outside));
        prop_assert!(jump <= 1e-8 * scale + 1e-12 * b.wall_stiffness * c,
            "ε = {kink}: limit from inside {inside:?}, from outside {outside:?} (jump {jump:e}, |F| {scale:e})");
    }

    /// Friction on the disc never feeds energy into the slip of its surface
    /// over the casing, and the normal part pushes the disc back with `F_n`.
    #[test]
    fn friction_power_at_the_casing_is_never_positive(
        clearance in log_uniform(1e-6, 1e-2), stiffness in log_uniform(1e4, 1e10),
        friction in prop_oneof![Just(0.0), 0.0..1.0f64], disc_radius in log_uniform(1e-3, 0.5),
        ratio in 0.0..2.0f64, phi in 0.0..TAU, speed_v in signed(1e-6, 1e2), psi in 0.0..TAU,
        speed in signed(1e-3, 2e4), lambda in prop_oneof![Just(0.0), log_uniform(1e-6, 1e4)],
    ) {
        let rub = Rub { clearance, stiffness, friction, disc_radius };
        let (pos, vel) = (polar(ratio * clearance, phi), polar(speed_v, psi));
        let r = rub.force(pos, vel, speed, lambda);
        let f = r.tangent.force;
        let n = [phi.cos(), phi.sin()];
        let t = [-n[1], n[0]];
        let slip = dot(vel, t) + speed * disc_radius;
        let power = dot(f, t) * slip;
        prop_assert!(power <= 1e-12 * norm(f) * slip.abs(),
            "friction power {power:e} W > 0: force {f:?}, slip {slip} m/s, F_n {}", r.contact.normal_force);
        let fn_ = r.contact.normal_force;
        prop_assert!(fn_ >= 0.0);
        prop_assert!((dot(f, n) + fn_).abs() <= 1e-12 * fn_.max(norm(f)), "normal part {} vs −F_n {}", dot(f, n), -fn_);
        // And the rub is isotropic like the casing.
        let q = rotation(1.0 + phi);
        let g = rub.force(apply(q, pos), apply(q, vel), speed, lambda).tangent.force;
        prop_assert!(norm(sub(g, apply(q, f))) <= 1e-9 * norm(f) + 1e-12 * stiffness * clearance);
    }

    /// The loose pedestal's support: zero at the seat, restoring, monotone
    /// and Lipschitz with the larger stiffness; its tangent is the slope.
    #[test]
    fn looseness_law_is_continuous_and_monotone(
        k3 in log_uniform(1e3, 1e12), k2 in prop_oneof![Just(0.0), log_uniform(1e2, 1e12)],
        gap in prop_oneof![Just(0.0), log_uniform(1e-9, 1e-3)],
        a in -3.0..3.0f64, b in -3.0..3.0f64, snap in 0..4u8,
    ) {
        let law = Looseness { foundation_stiffness: k3, bolt_stiffness: k2, gap };
        let span = gap.max(1e-6);
        // Points anywhere around the seat and the gap, sometimes exactly on them.
        let y1 = match snap { 0 => 0.0, 1 => gap, _ => a * span };
        let y2 = b * span;
        let (f1, d1) = law.force(y1);
        let (f2, d2) = law.force(y2);
        prop_assert_eq!(law.force(0.0).0, 0.0);
        prop_assert!(f1 * y1 <= 0.0 && f2 * y2 <= 0.0, "not restoring: F({y1}) = {f1}, F({y2}) = {f2}");
        let (lo, hi) = if y1 <= y2 { ((y1, f1), (y2, f2)) } else { ((y2, f2), (y1, f1)) };
        prop_assert!(lo.1 >= hi.1, "not monotone: F({}) = {} < F({}) = {}", lo.0, lo.1, hi.0, hi.1);
        let k = k2.max(k3);
        prop_assert!((f1 - f2).abs() <= k * (y1 - y2).abs() * (1.0 + 1e-12) + 1e-15 * f1.abs().max(f2.abs()),
            "jump: F({y1}) = {f1}, F({y2}) = {f2}, Lipschitz constant {k}");
        prop_assert!(d1 <= 0.0 && d2 <= 0.0 && (d1 == -k2 || d1 == -k3));
    }
}
