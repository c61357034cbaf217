//! The torque the drive must supply to make the rotor follow its speed
//! (docs/model.md, "Drive torque"): the rotor is rigid in torsion and its
//! speed `Ω(t)` is imposed, so the drive torque is what the spin equation
//! needs, term by term (N·m, positive along `+z`, the sense of `Ω > 0`):
//!
//! ```text
//!   T = I_p Ω̇  +  Σ_journals T_b  +  T_r  +  Σ_unbalances T_u.
//! ```
//!
//! * **Inertia** `I_p Ω̇`, with `I_p` the shaft's polar moment of inertia
//!   ([`shaft_polar_inertia`]).
//! * **Bearing drag** `T_b` of each short journal bearing ([`bearing_drag`]):
//!   the moment about the journal axis of the oil's shear stress on the
//!   journal surface.
//! * **Rub friction** `T_r = f F_n R_d s(v_t)` ([`rub_torque`]): the casing's
//!   friction on disc 2's rim.
//! * **Unbalance** `T_u` ([`unbalance_torque`]): the moment of the force that
//!   carries each unbalance mass along the moving, whirling shaft; it is
//!   what feeds the lateral vibration's energy from the drive.
//!
//! Left out, and why: the tilts' share of the spin momentum (`I_p θ_x θ̇_y`-
//! like terms, of order θ² ~ 1e-8 of `I_p Ω̇`), the unbalance's own
//! `m e² Ω̇` (the model knows `m e` only; for a 0.44 kg disc with
//! `m e = 156e-6` kg·m it is 1e-4 of `I_p Ω̇`), torsional flexibility (the
//! model has no torsion), and the pedestal and shaft damping (they act on the
//! lateral coordinates and pass no moment about the spin axis).

use crate::assembly::{assemble_shaft, ShaftMatrix};
use crate::forces::oil_film::ShortBearing;
use crate::forces::rub::{smoothed_sign, Rub};
use crate::geometry::{shaft_dof, NodeDof, DENSITY, ELEMENT_DIAMETER, ELEMENT_LENGTH, N_ELEMENTS, N_SHAFT_NODES};
use core::f64::consts::{PI, TAU};

/// The drive torque split into its terms, N·m (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DriveTorque {
    /// `I_p Ω̇`.
    pub inertia: f64,
    /// Both journal bearings' viscous drag.
    pub bearings: f64,
    /// Friction of the casing on disc 2.
    pub rub: f64,
    /// Both discs' unbalances.
    pub unbalance: f64,
}

impl DriveTorque {
    /// The torque the drive supplies, `T`, N·m.
    pub fn total(&self) -> f64 {
        self.inertia + self.bearings + self.rub + self.unbalance
    }
}

/// Polar moment of inertia of the shaft of Table 1 of the paper about its
/// axis, kg·m²: `Σ ½ m_e r_e²` over its solid round elements (discs
/// included), `m_e = ρ π r_e² l_e`. The stepper's drive torque uses this
/// constant; [`shaft_polar_inertia`] reads the same number off the element
/// gyroscopic matrices (equal to 1e-13, tested).
pub const SHAFT_POLAR_INERTIA: f64 = {
    let mut sum = 0.0;
    let mut e = 0;
    while e < N_ELEMENTS {
        let r = 0.5 * ELEMENT_DIAMETER[e];
        sum += 0.5 * DENSITY * PI * r * r * r * r * ELEMENT_LENGTH[e];
        e += 1;
    }
    sum
};

/// Polar moment of inertia of the shaft of Table 1 of the paper about its
/// axis, kg·m², from the assembled element gyroscopic matrices.
///
/// The element's `G_ij = ∫ ρJ (Nθx_i Nθy_j − Nθy_i Nθx_j) dz` (J = πd⁴/32)
/// is skew, and its shape functions reproduce rigid motion exactly; with
/// `a` the rigid unit tilt about `x` (`θx = 1`, `y = −z`) and `b` the one
/// about `y` (`θy = 1`, `x = z`), `aᵀ G b = ∫ ρJ dz`, the polar inertia.
/// For solid round elements that is `Σ ½ m_e r_e²` (checked in the tests).
pub fn shaft_polar_inertia() -> f64 {
    let mut tilt_x = [0.0; 4 * N_SHAFT_NODES];
    let mut tilt_y = [0.0; 4 * N_SHAFT_NODES];
    for (k, z) in crate::geometry::node_positions().iter().enumerate() {
        let node = k + 1;
        tilt_x[shaft_dof(node, NodeDof::ThetaX)] = 1.0;
        tilt_x[shaft_dof(node, NodeDof::Y)] = -z;
        tilt_y[shaft_dof(node, NodeDof::ThetaY)] = 1.0;
        tilt_y[shaft_dof(node, NodeDof::X)] = *z;
    }
    let mut inertia = 0.0;
    assemble_shaft(ShaftMatrix::Gyroscopic, |i, j, g| inertia += tilt_x[i] * g * tilt_y[j]);
    inertia
}

/// Viscous drag of one short journal bearing on its journal, N·m: the
/// moment of the oil's shear on the journal surface about the journal axis,
/// positive against `Ω > 0` (the drive supplies it).
///
/// `position`, `velocity`: journal centre relative to the housing, m, m/s;
/// `speed`: `Ω`, rad/s. With `τ_j = η ΩR/h + (h/2R) ∂p/∂θ` the shear stress
/// on the journal (Couette plus pressure flow, the film thin against `R`),
///
/// ```text
///   T_b = R² ∫∫ τ_j dθ dz
///       = 2π η Ω R³ L / (c √(1 − ε²))  +  ½ (r × F)_z,
/// ```
///
/// * the **Couette part** integrates `η ΩR/h` over the **full** film,
///   `∫₀^{2π} dθ/(1 − ε cos θ) = 2π/√(1 − ε²)`. The π-film drops the negative
///   pressures, not the oil: a flooded bearing's cavitated arc is still
///   filled with oil streamers that the journal shears (counting the
///   positive-pressure arc alone would give half of Petroff's torque for a
///   centred journal, whose film is whole). At `ε = 0` this is Petroff's
///   law `2π η Ω R³ L / c` (N. Petroff, 1883), and the eccentric form is the
///   textbook short-bearing friction torque (Hamrock, Schmid & Jacobson,
///   *Fundamentals of Fluid Film Lubrication*, short-width journal bearings);
/// * the **pressure part** follows by parts, `∫ h ∂p⁺/∂θ dθ = −∫ p⁺ ∂h/∂θ dθ`
///   (`p⁺` vanishes at the ends of its arc), with `∂h/∂θ = x sin θ − y cos θ`
///   and the film force on the journal `F = −∫∫ p⁺ (cos θ, sin θ) R dθ dz`: the
///   journal carries `½ (r × F)_z` more than the housing (the classical
///   `T_journal − T_bearing = e W sin φ` of the film's moment balance).
///
/// `ε`, `r` and `F` are those of the film law (module `oil_film`): beyond
/// `ε_s` = [`crate::forces::oil_film::FILM_ECCENTRICITY_LIMIT`] the film is taken at the radially
/// projected position, as its force is; the wall force beyond `ε = 1` is
/// radial and adds no moment. Neglected: the journal centre's own velocity
/// in the Couette shear (`ė/(ΩR)` ~ c/R against `ΩR`) and the film's
/// curvature (c/R = 0.03). Checked against a quadrature of `τ_j` in
/// `core/tests/drive_torque.rs`.
pub fn bearing_drag(bearing: &ShortBearing, position: [f64; 2], velocity: [f64; 2], speed: f64) -> f64 {
    // One evaluation of the film law: its position (projected beyond ε_s),
    // `1 − ε²` there and its force (the wall's, radial, has no moment).
    let film = bearing.film(position, velocity, speed);
    let r = 0.5 * bearing.diameter;
    let couette = TAU * bearing.viscosity * speed * r * r * r * bearing.length
        / (bearing.clearance * libm::sqrt(film.one_minus_eps2));
    let [x, y] = film.position;
    couette + 0.5 * (x * film.force[1] - y * film.force[0])
}

/// Friction torque of the casing on disc 2, N·m, positive against the slip
/// of a disc turning at `Ω > 0`: `T_r = f F_n R_d s(v_t)`.
///
/// The friction force on the disc, `−f F_n s(v_t) t` (module `rub`), acts at
/// the contact point `R_d n` from the disc centre, so its moment is
/// `R_d n × (−f F_n s t) = −f F_n R_d s ẑ` (`n × t = ẑ`); the normal force
/// passes through the centre. `s(v_t)` is the friction law's smoothed sign
/// of the slip `v_t = v·t + Ω R_d`: reversed rotation (or a whirl faster
/// than the surface) reverses the torque. `position` is the disc centre
/// from the casing centre (m), `velocity` its velocity (m/s), `speed` Ω
/// (rad/s), `normal_force` the contact's `F_n` (N, ≥ 0).
pub fn rub_torque(rub: &Rub, position: [f64; 2], velocity: [f64; 2], speed: f64, normal_force: f64) -> f64 {
    // Clear of the casing (the step's common case): no friction, and no
    // square root to take.
    if normal_force.is_nan() || normal_force <= 0.0 {
        return 0.0;
    }
    let r = libm::hypot(position[0], position[1]);
    if r.is_nan() || r <= 0.0 {
        return 0.0;
    }
    let t = [-position[1] / r, position[0] / r];
    let slip = velocity[0] * t[0] + velocity[1] * t[1] + speed * rub.disc_radius;
    rub.friction * normal_force * rub.disc_radius * smoothed_sign(slip).0
}

/// Torque of an unbalance `me` (kg·m) at rotor angle `phi` (rad) on a shaft
/// section whose centre accelerates at `acceleration` (m/s², x and y), under
/// `gravity` (m/s², acting in −y), N·m:
///
/// ```text
///   T_u = m e [ (c̈_y + g) cos φ − c̈_x sin φ ] = m e (−sin φ, cos φ)·(c̈ + g ŷ).
/// ```
///
/// The unbalance mass sits at `p = c + e (cos φ, sin φ)`; the shaft holds it
/// with the force `m (p̈ + g ŷ)`, whose moment about the section's centre,
/// `e (cos φ, sin φ) × m (p̈ + g ŷ)`, the drive supplies. Of `p̈`, the part
/// `e (Ω̇ u⊥ − Ω² u)` gives `m e² Ω̇` (neglected, module docs). This is the
/// spin equation that goes with the lateral unbalance force of
/// `forces::unbalance` (the same Lagrangian): over any motion,
/// `∫ T_u Ω dt = ∫ F_u·ċ dt + [m e Ω u⊥·ċ + m e g sin φ]`, checked in the
/// tests. At constant speed on a synchronous orbit of radius `A` lagging by
/// `β`, its mean is `m e Ω² A sin β`: the power the lateral damping takes.
pub fn unbalance_torque(me: f64, phi: f64, acceleration: [f64; 2], gravity: f64) -> f64 {
    let (s, c) = libm::sincos(phi);
    unbalance_torque_along(me, [c, s], acceleration, gravity)
}

/// [`unbalance_torque`] with the unbalance's direction `(cos φ, sin φ)`
/// given. The torque is linear in `me` and in the acceleration, so the
/// unbalances of several sections at one angle are one call with their sum
/// of `me` at their mean acceleration.
pub fn unbalance_torque_along(me: f64, direction: [f64; 2], acceleration: [f64; 2], gravity: f64) -> f64 {
    let [c, s] = direction;
    me * ((acceleration[1] + gravity) * c - acceleration[0] * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forces::unbalance::unbalance_force;

    /// `I_p = Σ ½ m_e r_e²`: 24 solid cylinders of Table 1 (ρ = 7850 kg/m³).
    #[test]
    fn polar_inertia_is_the_sum_of_half_m_r_squared() {
        let closed: f64 = ELEMENT_LENGTH
            .iter()
            .zip(ELEMENT_DIAMETER.iter())
            .map(|(&l, &d)| {
                let r = 0.5 * d;
                let m = DENSITY * PI * r * r * l;
                0.5 * m * r * r
            })
            .sum();
        let from_matrices = shaft_polar_inertia();
        assert!((from_matrices - closed).abs() < 1e-13 * closed, "{from_matrices} vs {closed}");
        assert!((SHAFT_POLAR_INERTIA - from_matrices).abs() < 1e-13 * closed, "{SHAFT_POLAR_INERTIA}");
        // Two 60 × 20 mm discs and 820 mm of 20 mm shaft: 5.006e-4 kg·m².
        assert!((closed - 5.006e-4).abs() < 1e-7, "{closed}");
    }

    const RUB: Rub = Rub { clearance: 200e-6, stiffness: 2e7, friction: 0.3, disc_radius: 0.03 };

    /// The friction's power balance: the drive's power `T_r Ω` less the
    /// power the rub force puts into the lateral motion (its tangential
    /// part) is what the contact dissipates, `f F_n s(v_t) v_t ≥ 0`; the
    /// force is the one of `Rub::force`, an independent piece of code.
    #[test]
    fn rub_torque_closes_the_friction_power_balance() {
        let cases = [
            ([0.0, 210e-6], [0.0, 0.0], 300.0),
            ([150e-6, 160e-6], [0.02, -0.01], 300.0),
            ([150e-6, 160e-6], [0.02, -0.01], -300.0),
            // Backward whirl faster than the surface: the slip and the torque reverse.
            ([-120e-6, 180e-6], [-30.0, -20.0], 300.0),
            ([100e-6, -190e-6], [1e-4, 2e-4], 1e-3),
        ];
        for (position, velocity, speed) in cases {
            let f = RUB.force(position, velocity, speed, 0.0);
            let fn_ = f.contact.normal_force;
            assert!(fn_ > 0.0);
            let n = f.contact.normal;
            let t = [-n[1], n[0]];
            let slip = velocity[0] * t[0] + velocity[1] * t[1] + speed * RUB.disc_radius;
            let torque = rub_torque(&RUB, position, velocity, speed, fn_);
            let lateral = f.tangent.force[0] * velocity[0] + f.tangent.force[1] * velocity[1];
            let normal_power = -fn_ * (n[0] * velocity[0] + n[1] * velocity[1]);
            let dissipated = torque * speed - (lateral - normal_power);
            let expected = RUB.friction * fn_ * smoothed_sign(slip).0 * slip;
            assert!(dissipated >= 0.0);
            assert!(
                (dissipated - expected).abs() <= 1e-12 * expected.abs().max(1e-30) + 1e-15,
                "{position:?} {velocity:?} {speed}: {dissipated} vs {expected}"
            );
            assert!(torque.signum() == slip.signum(), "torque {torque} against slip {slip}");
            // Well past the smoothing the size is f F_n R_d.
            if slip.abs() > 1.0 {
                let size = RUB.friction * fn_ * RUB.disc_radius;
                assert!((torque.abs() - size).abs() < 1e-6 * size);
            }
        }
        assert_eq!(rub_torque(&RUB, [0.0, 100e-6], [0.0, 0.0], 300.0, 0.0), 0.0);
    }

    /// The unbalance torque and the unbalance force of `forces::unbalance`
    /// exchange energy exactly as one Lagrangian does:
    /// `∫ T_u Ω dt = ∫ F_u·ċ dt + [m e Ω u⊥·ċ + m e g sin φ]` over a motion
    /// with a varying speed and an arbitrary, non-synchronous orbit,
    /// integrated by composite Simpson.
    #[test]
    fn unbalance_torque_exchanges_energy_with_the_unbalance_force() {
        let (me, g) = (156e-6, 9.81);
        // φ(t), Ω, Ω̇ and an orbit c(t) with its derivatives.
        let phi = |t: f64| 300.0 * t + 400.0 * t * t + 0.3 * libm::sin(20.0 * t);
        let omega = |t: f64| 300.0 + 800.0 * t + 6.0 * libm::cos(20.0 * t);
        let alpha = |t: f64| 800.0 - 120.0 * libm::sin(20.0 * t);
        let (a1, w1, a2, w2) = (80e-6, 310.0, 20e-6, -170.0);
        let cdot = |t: f64| {
            [
                -a1 * w1 * libm::sin(w1 * t) - a2 * w2 * libm::sin(w2 * t + 1.0),
                a1 * w1 * libm::cos(w1 * t) + a2 * w2 * libm::cos(w2 * t + 1.0) + 1e-4 * 3.0 * libm::cos(3.0 * t),
            ]
        };
        let cddot = |t: f64| {
            [
                -a1 * w1 * w1 * libm::cos(w1 * t) - a2 * w2 * w2 * libm::cos(w2 * t + 1.0),
                -a1 * w1 * w1 * libm::sin(w1 * t)
                    - a2 * w2 * w2 * libm::sin(w2 * t + 1.0)
                    - 1e-4 * 9.0 * libm::sin(3.0 * t),
            ]
        };
        let integrand = |t: f64| {
            let tu = unbalance_torque(me, phi(t), cddot(t), g) * omega(t);
            let fu = unbalance_force(me, phi(t), omega(t), alpha(t));
            let v = cdot(t);
            [tu, fu[0] * v[0] + fu[1] * v[1]]
        };
        let boundary = |t: f64| {
            let v = cdot(t);
            let (s, c) = libm::sincos(phi(t));
            me * omega(t) * (-s * v[0] + c * v[1]) + me * g * s
        };
        let (t0, t1, n) = (0.0, 0.2, 200_000);
        let h = (t1 - t0) / n as f64;
        let mut sum = [0.0; 2];
        for k in 0..=n {
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let v = integrand(t0 + k as f64 * h);
            sum[0] += w * v[0];
            sum[1] += w * v[1];
        }
        let (drive, lateral) = (sum[0] * h / 3.0, sum[1] * h / 3.0);
        let exchange = boundary(t1) - boundary(t0);
        let scale = drive.abs().max(lateral.abs());
        assert!((drive - lateral - exchange).abs() < 1e-9 * scale, "{drive} vs {lateral} + {exchange}");
    }

    /// Steady synchronous whirl of radius A lagging by β at constant speed:
    /// the mean torque over a revolution is `m e Ω² A sin β` (gravity's part
    /// averages out).
    #[test]
    fn unbalance_torque_on_a_synchronous_orbit() {
        let (me, omega, a, beta, g) = (156e-6, 500.0, 50e-6, 0.7, 9.81);
        let n = 1000;
        let mean: f64 = (0..n)
            .map(|k| {
                let phi = TAU * k as f64 / n as f64;
                let acc = [-omega * omega * a * libm::cos(phi - beta), -omega * omega * a * libm::sin(phi - beta)];
                unbalance_torque(me, phi, acc, g)
            })
            .sum::<f64>()
            / n as f64;
        let expected = me * omega * omega * a * libm::sin(beta);
        assert!((mean - expected).abs() < 1e-12 * expected, "{mean} vs {expected}");
        // At rest the drive holds the unbalance's weight: m e g cos φ.
        assert!((unbalance_torque(me, 0.0, [0.0, 0.0], g) - me * g).abs() < 1e-18);
    }
}
