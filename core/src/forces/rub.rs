//! Disc–casing rub (paper eqs. (3)–(6), docs/model.md) with an augmented-Lagrange
//! normal force and regularised Coulomb friction.
//!
//! The disc centre sits at `r⃗` from the casing centre, `r = |r⃗|`, with unit
//! normal `n = r⃗/r` and tangent `t = (-n_y, n_x)` (the direction of positive
//! rotation). The penetration is `δ = r − c_r`. The normal force is
//!
//! ```text
//!   F_n = max(0, k_r δ + λ)
//! ```
//!
//! — the paper's `F_r = k_r δ + λ` for `δ ≥ 0` written in the usual
//! augmented-Lagrange (Macaulay-bracket) form, which is continuous when a
//! converged `λ > 0` leaves a tiny negative gap; with `λ = 0` it is the plain
//! penalty law. Friction acts on the disc against the slip of its surface
//! over the casing at the contact point, `v_t = v⃗·t + Ω R_d`:
//!
//! ```text
//!   F⃗ = −F_n ( n + f s(v_t) t ),    s(v) = v / sqrt(v² + v_ε²),
//! ```
//!
//! so reversed rotation rubs the other way. For `Ω > 0` and slow whirl this
//! is the paper's eq. (5), `F⃗ = −(F_n/r) [[1, −f], [f, 1]] (x, y)`; the printed
//! eq. (5) carries a stray factor `δ_r` in front (dimensionally wrong), which
//! is dropped here. `s` is the sign function smoothed over `v_ε`
//! ([`SLIP_REGULARISATION`]), so that Newton's method sees a continuous law
//! when the slip speed passes zero.
//!
//! With a converged multiplier the casing is rigid, and an impact on it
//! needs a law of its own: [`Rub::impulse`] is the plastic one (restitution
//! 0) that the simulator applies at the end of every step in which the
//! contact carries load.

use super::ForceTangent;

/// Slip speed `v_ε` over which the friction direction turns over, m/s.
/// Far below any surface speed of interest (ΩR_d = 9.4 m/s at 3000 rpm).
pub const SLIP_REGULARISATION: f64 = 1e-3;

/// Parameters of the rub between disc 2 and the casing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rub {
    /// `c_r`: radial clearance between disc and casing, m.
    pub clearance: f64,
    /// `k_r`: contact stiffness, N/m.
    pub stiffness: f64,
    /// `f`: Coulomb friction coefficient.
    pub friction: f64,
    /// `R_d`: radius of the disc's rubbing surface, m.
    pub disc_radius: f64,
}

/// Rub force on the disc with its tangents, and the contact's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RubForce {
    /// Force and tangents on the disc centre.
    pub tangent: ForceTangent,
    /// The contact's normal state.
    pub contact: Contact,
}

/// The normal state of the contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Normal force `F_n`, N (≥ 0).
    pub normal_force: f64,
    /// Penetration `δ = r − c_r`, m (negative when apart).
    pub penetration: f64,
    /// Unit normal from casing centre to disc centre.
    pub normal: [f64; 2],
}

impl Rub {
    /// The normal state with the disc centre at `position` (m) from the
    /// casing centre and multiplier `lambda` (N).
    pub fn contact(&self, position: [f64; 2], lambda: f64) -> Contact {
        let r = length(position);
        let penetration = r - self.clearance;
        let normal = if r > 0.0 { [position[0] / r, position[1] / r] } else { [1.0, 0.0] };
        let normal_force = libm::fmax(0.0, self.stiffness * penetration + lambda);
        Contact { normal_force, penetration, normal }
    }

    /// The force of [`Rub::force`] alone, N (bit for bit), without its
    /// tangents.
    pub fn force_only(&self, position: [f64; 2], velocity: [f64; 2], speed: f64, lambda: f64) -> [f64; 2] {
        let normal_force = self.contact(position, lambda).normal_force;
        if normal_force <= 0.0 {
            return [0.0; 2];
        }
        match self.frame(position, velocity, speed) {
            Some(frame) => [-normal_force * frame.d[0], -normal_force * frame.d[1]],
            None => [0.0; 2],
        }
    }

    /// Force on the disc, N, with the disc centre at `position` (m) from the
    /// casing centre, moving at `velocity` (m/s), spinning at `speed` (rad/s),
    /// with augmented-Lagrange multiplier `lambda` (N).
    pub fn force(&self, position: [f64; 2], velocity: [f64; 2], speed: f64, lambda: f64) -> RubForce {
        let contact = self.contact(position, lambda);
        let normal_force = contact.normal_force;
        // (Clear of the casing, the frame is not needed.)
        let frame = match (normal_force > 0.0).then(|| self.frame(position, velocity, speed)).flatten() {
            Some(frame) => frame,
            None => return RubForce { tangent: ForceTangent::ZERO, contact },
        };
        let Frame { r, n, t, s, ds, d: dir } = frame;
        let fric = self.friction;
        let force = [-normal_force * dir[0], -normal_force * dir[1]];

        // dn/dr⃗ = (I − n nᵀ)/r, dt/dr⃗ = R₉₀ dn/dr⃗ with R₉₀ = [[0, −1], [1, 0]].
        let dn = |i: usize, j: usize| ((i == j) as u8 as f64 - n[i] * n[j]) / r;
        let dt = |i: usize, j: usize| if i == 0 { -dn(1, j) } else { dn(0, j) };
        let dslip_dpos = |j: usize| velocity[0] * dt(0, j) + velocity[1] * dt(1, j);
        let mut d_position = [[0.0; 2]; 2];
        let mut d_velocity = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                let dfn = self.stiffness * n[j];
                let ddir = dn(i, j) + fric * (s * dt(i, j) + ds * dslip_dpos(j) * t[i]);
                d_position[i][j] = -dfn * dir[i] - normal_force * ddir;
                d_velocity[i][j] = -normal_force * fric * ds * t[j] * t[i];
            }
        }
        RubForce { tangent: ForceTangent { force, d_position, d_velocity }, contact }
    }
}

/// The friction law's sign of the slip `v` (m/s), smoothed over `v_ε`
/// ([`SLIP_REGULARISATION`]): `s(v) = v / √(v² + v_ε²)`, and its derivative
/// `ds/dv = v_ε² / (v² + v_ε²)^{3/2}` (1/(m/s)).
pub fn smoothed_sign(v: f64) -> (f64, f64) {
    let root = libm::sqrt(v * v + SLIP_REGULARISATION * SLIP_REGULARISATION);
    (v / root, SLIP_REGULARISATION * SLIP_REGULARISATION / (root * root * root))
}

/// The 2×2 block of `M⁻¹` at the disc's node: the velocity change per unit
/// impulse (or acceleration per unit force), 1/kg.
pub type Mobility = [[f64; 2]; 2];

/// Geometry of the contact at `position` from the casing centre: unit
/// normal `n`, tangent `t`, and the direction `d = n + f s t` of the
/// contact force's reaction (the force on the disc is `−F_n d`).
struct Frame {
    r: f64,
    n: [f64; 2],
    t: [f64; 2],
    /// Smoothed sign of the slip `s(v_t)` and its derivative `ds/dv_t`.
    s: f64,
    ds: f64,
    d: [f64; 2],
}

/// `|p|`, m. The plain root of the sum of squares: disc positions are far
/// from the range where `hypot`'s guard against overflow would matter, and
/// it costs a fraction of `hypot`.
fn length(p: [f64; 2]) -> f64 {
    libm::sqrt(p[0] * p[0] + p[1] * p[1])
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn apply(m: &Mobility, v: [f64; 2]) -> [f64; 2] {
    [m[0][0] * v[0] + m[0][1] * v[1], m[1][0] * v[0] + m[1][1] * v[1]]
}

impl Rub {
    fn frame(&self, position: [f64; 2], velocity: [f64; 2], speed: f64) -> Option<Frame> {
        let r = length(position);
        if r.is_nan() || r <= 0.0 {
            return None;
        }
        let n = [position[0] / r, position[1] / r];
        let t = [-n[1], n[0]];
        let slip = dot(velocity, t) + speed * self.disc_radius;
        let (s, ds) = smoothed_sign(slip);
        let d = [n[0] + self.friction * s * t[0], n[1] + self.friction * s * t[1]];
        Some(Frame { r, n, t, s, ds, d })
    }

    /// The effective mass of the contact, `1/(nᵀ m d)`, kg: the impulse
    /// along `d` per unit change of the disc's normal velocity. `None` if an
    /// impulse along `−d` would not slow the disc along `n` (not for the
    /// rotor's nearly isotropic mobility at node 19).
    fn effective_mass(frame: &Frame, mobility: &Mobility) -> Option<f64> {
        let n_m_d = dot(frame.n, apply(mobility, frame.d));
        (n_m_d > 0.0).then(|| 1.0 / n_m_d)
    }

    /// The impulse on the disc, N·s, that leaves it with no normal velocity
    /// relative to the casing, for a contact that carries load at the end
    /// of a step: the velocity-level condition of a closed unilateral
    /// contact, and Moreau's impact law with restitution `e = 0` (docs/model.md
    /// leaves the impact law open; see `docs/model.md`). With the disc at
    /// `position` (m, from the casing centre), moving at `velocity` (m/s),
    /// the impulse `Π = −P d` acts along the contact force (normal part and
    /// the friction it carries), with
    ///
    /// ```text
    ///   nᵀ(v + m Π) = 0   ⇒   P = (nᵀv) / (nᵀ m d).
    /// ```
    ///
    /// `P < 0` takes back the part of the step's contact impulse that the
    /// trapezoidal rule turns into a rebound of the disc off a rigid wall.
    /// Returns `Π` and `P`.
    pub fn impulse(&self, position: [f64; 2], velocity: [f64; 2], speed: f64, mobility: &Mobility) -> ([f64; 2], f64) {
        let Some(frame) = self.frame(position, velocity, speed) else { return ([0.0; 2], 0.0) };
        let Some(m_eff) = Self::effective_mass(&frame, mobility) else { return ([0.0; 2], 0.0) };
        let p = m_eff * dot(frame.n, velocity);
        ([-p * frame.d[0], -p * frame.d[1]], p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RUB: Rub = Rub { clearance: 200e-6, stiffness: 2e7, friction: 0.3, disc_radius: 0.03 };

    #[test]
    fn no_force_inside_the_clearance() {
        let f = RUB.force([100e-6, -50e-6], [0.1, 0.2], 300.0, 0.0);
        assert_eq!(f.contact.normal_force, 0.0);
        assert_eq!(f.tangent.force, [0.0, 0.0]);
    }

    /// For Ω > 0 and a disc at rest the law is the paper's eq. (5) without
    /// its stray δ factor: F = −(F_n/r)[[1, −f], [f, 1]](x, y), F_n = k_r δ
    /// (to the smoothing of the friction sign, `(v_ε/ΩR_d)²/2 ≈ 6e-9`).
    #[test]
    fn matches_paper_eq5_for_forward_rotation() {
        let (x, y) = (150e-6, 160e-6);
        let r = libm::hypot(x, y);
        let fnorm = RUB.stiffness * (r - RUB.clearance);
        let expected = [-(fnorm / r) * (x - RUB.friction * y), -(fnorm / r) * (RUB.friction * x + y)];
        let f = RUB.force([x, y], [0.0, 0.0], 300.0, 0.0).tangent.force;
        for k in 0..2 {
            assert!((f[k] - expected[k]).abs() < 1e-8 * fnorm, "{f:?} vs {expected:?}");
        }
    }

    #[test]
    fn friction_follows_the_sign_of_rotation_and_dissipates() {
        let pos = [0.0, 210e-6];
        for speed in [300.0, -300.0] {
            let f = RUB.force(pos, [0.0, 0.0], speed, 0.0);
            // Power of friction on the surface moving at (speed R_d) t: negative.
            let t = [-f.contact.normal[1], f.contact.normal[0]];
            let slip = speed * RUB.disc_radius;
            let power = (f.tangent.force[0] * t[0] + f.tangent.force[1] * t[1]) * slip;
            assert!(power < 0.0, "speed {speed}: friction power {power}");
            let expected = RUB.friction * f.contact.normal_force;
            let ft = (f.tangent.force[0] * t[0] + f.tangent.force[1] * t[1]).abs();
            assert!((ft - expected).abs() < 1e-6 * expected);
        }
    }

    #[test]
    fn multiplier_adds_to_the_normal_force() {
        let f0 = RUB.force([0.0, 201e-6], [0.0, 0.0], 0.0, 0.0);
        let f1 = RUB.force([0.0, 201e-6], [0.0, 0.0], 0.0, 5.0);
        assert!((f1.contact.normal_force - f0.contact.normal_force - 5.0).abs() < 1e-9);
        // Active with a slightly negative gap when λ > 0 (continuity of the AL law).
        assert!(RUB.force([0.0, 199.9e-6], [0.0, 0.0], 0.0, 5.0).contact.normal_force > 0.0);
    }

    /// The impulse leaves no normal velocity for any positive-definite
    /// mobility (here anisotropic and coupled), acts against the casing
    /// normal with `f` times its size against the slip, and its size is the
    /// one of a rigid plastic impact: `P = m_eff v_n` with the effective
    /// mass `1/(nᵀ m d)`; for an isotropic mass `m` it is `m v_n`.
    #[test]
    fn impulse_stops_the_normal_motion_of_a_plastic_impact() {
        let position = [150e-6, 140e-6];
        let n = {
            let r = libm::hypot(position[0], position[1]);
            [position[0] / r, position[1] / r]
        };
        let t = [-n[1], n[0]];
        let mobility = [[1.0 / 3.0, 0.05], [0.05, 1.0 / 2.5]];
        for (velocity, speed) in [([0.04, 0.01], 300.0), ([0.04, 0.01], -300.0), ([-0.02, -0.03], 300.0)] {
            let (pi, p) = RUB.impulse(position, velocity, speed, &mobility);
            let after = [velocity[0] + dot(mobility[0], pi), velocity[1] + dot(mobility[1], pi)];
            assert!(dot(n, after).abs() < 1e-15, "normal velocity after: {}", dot(n, after));
            let vn = dot(n, velocity);
            assert_eq!(p.signum(), vn.signum(), "P follows the normal velocity");
            assert!((dot(pi, n) + p).abs() < 1e-15 * p.abs().max(1.0));
            // Friction part: f P against the slip (dominated by Ω R_d).
            assert!((dot(pi, t) + RUB.friction * p * speed.signum()).abs() < 1e-7 * p.abs());
        }
        let m = 2.0;
        let iso = [[1.0 / m, 0.0], [0.0, 1.0 / m]];
        let v = [0.03, 0.02];
        let (_, p) = RUB.impulse(position, v, 300.0, &iso);
        assert!((p - m * dot(n, v)).abs() < 1e-12, "{p} vs {}", m * dot(n, v));
    }

    #[test]
    fn tangents_match_central_differences() {
        let pos = [120e-6, -170e-6];
        let vel = [0.02, -0.01];
        for speed in [0.0, 0.5, 250.0, -250.0] {
            let f = RUB.force(pos, vel, speed, 1.5).tangent;
            for j in 0..2 {
                let (hp, hv) = (1e-11, 1e-7);
                let mut p1 = pos;
                let mut p0 = pos;
                p1[j] += hp;
                p0[j] -= hp;
                let mut v1 = vel;
                let mut v0 = vel;
                v1[j] += hv;
                v0[j] -= hv;
                for i in 0..2 {
                    let dp = (RUB.force(p1, vel, speed, 1.5).tangent.force[i]
                        - RUB.force(p0, vel, speed, 1.5).tangent.force[i])
                        / (2.0 * hp);
                    let dv = (RUB.force(pos, v1, speed, 1.5).tangent.force[i]
                        - RUB.force(pos, v0, speed, 1.5).tangent.force[i])
                        / (2.0 * hv);
                    assert!(
                        (dp - f.d_position[i][j]).abs() < 1e-4 * dp.abs().max(1e3),
                        "dF{i}/dx{j} {dp} vs {}",
                        f.d_position[i][j]
                    );
                    assert!(
                        (dv - f.d_velocity[i][j]).abs() < 1e-4 * dv.abs().max(1.0),
                        "dF{i}/dv{j} {dv} vs {}",
                        f.d_velocity[i][j]
                    );
                }
            }
        }
    }
}
