//! Oil-film force of a short (Ocvirk) journal bearing with a half-Sommerfeld
//! (π-film) cavitation condition, in closed form (paper eqs. (10)–(12),
//! corrected; docs/model.md), extended by a stiff wall for eccentricities ≥ 1.
//!
//! # Model
//!
//! Journal centre at `(x, y)` relative to the bearing (housing) centre,
//! velocity `(ẋ, ẏ)` relative to the housing, journal spin `Ω` (rad/s,
//! positive turns `x` towards `y`, any sign or zero). `θ` is measured from
//! `+x` towards `+y`, and the film thickness is
//!
//! ```text
//!   h(θ) = c − x cosθ − y sinθ = c·h̄(θ),   h̄ = 1 − x̄ cosθ − ȳ sinθ,   x̄ = x/c, ȳ = y/c.
//! ```
//!
//! The short-bearing Reynolds equation drops the circumferential pressure
//! flow:
//!
//! ```text
//!   ∂/∂z (h³ ∂p/∂z) = 6ηΩ ∂h/∂θ + 12η ∂h/∂t,    p(z = ±L/2) = 0,
//! ```
//!
//! whose right-hand side does not depend on `z`, so
//!
//! ```text
//!   p = (3η/h³) (z² − L²/4) (Ω ∂h/∂θ + 2 ∂h/∂t),
//!   Ω ∂h/∂θ + 2 ∂h/∂t = Ω(x sinθ − y cosθ) − 2(ẋ cosθ + ẏ sinθ) = c·A(θ),
//!   A(θ) = P sinθ − Q cosθ,   P = Ω x̄ − 2ẏ/c,   Q = Ω ȳ + 2ẋ/c     (rad/s).
//! ```
//!
//! Spin and squeeze enter only through `w = (P, Q)`. Since `z² − L²/4 ≤ 0`,
//! the pressure is positive where `A < 0`; the π-film keeps that half and
//! drops the other (`p⁺ = max(p, 0)`). With `∫(L²/4 − z²) dz = L³/6` the force
//! on the journal, `F = −∫∫ p⁺ (cosθ, sinθ) R dθ dz`, becomes
//!
//! ```text
//!   F = 2σ₀ ∫_{A<0} A(θ) (cosθ, sinθ) / h̄³ dθ,      σ₀ = η R L³ / (4c²)   (N·s),
//! ```
//!
//! and the paper's Sommerfeld coefficient is `σ = η Ω R L (R/c)² (L/D)² = σ₀ Ω`.
//! `F` is homogeneous of degree 1 in `w`, finite at `Ω = 0` (pure squeeze)
//! and exactly zero at `w = 0`.
//!
//! # Closed form
//!
//! Write `W = |w|`, and let `u = −w/W`, `t = (Q, −P)/W` be the unit vectors at
//! `α` and `α + π/2`, where `α = atan2(−Q, −P)` is where the positive-pressure
//! arc starts: `A(θ) = −W sin(θ − α) < 0` on `θ ∈ (α, α + π)`. Let
//! `n = r̄·u`, `s = r̄·t` be the journal position in that frame (`n² + s² = ε²`),
//! `d = 1 − ε²`, `e = 1 − n² = d + s²`. The arc integral (the paper's `G`)
//!
//! ```text
//!   Φ(r̄) = ∫_α^{α+π} dθ / h̄ = 2T/√d = 2g,    T = π/2 + atan(s/√d),  g = T/√d,
//! ```
//!
//! taken at fixed `α`, generates the whole force. Its Hessian is
//! `H_ij = ∂²Φ/∂r̄_i∂r̄_j = 2∫ cᵢcⱼ/h̄³ dθ` with `(c₁, c₂) = (cosθ, sinθ)`, and
//! `sin(θ − α) = c₂ cosα − c₁ sinα = c·t`, so `∫ sin(θ − α)(cosθ, sinθ)/h̄³ dθ
//! = H t/2` and `F = −σ₀ W H t = −σ₀ W ∇(∂Φ/∂t)`, that is
//!
//! ```text
//!   F = σ₀ [ Φ_ns w − Φ_ss (Q, −P) ],
//!   Φ_ss = 2 [ g (d + 3s²) + 3s ] / d²,
//!   Φ_ns = 2n [ 3gs + 2 + s²/e ] / d²,
//! ```
//!
//! (derivatives of `Φ` along `u` = `n` and `t` = `s`). This costs two square
//! roots, one `atan` and four divisions; `α` itself is never needed,
//! which removes the paper's quadrant logic. Every denominator is `≥ d`, and
//! `d ≥ 1 − 0.98²` because of the regularisation below, so nothing can divide by
//! zero; at `w = 0` the force is returned as exactly zero without forming
//! `u`, `t`. Check: a journal at rest at eccentricity `ε` in direction `e_r`
//! (`w = Ω r̄`, `n = −ε sign Ω`, `s = 0`, `g = π/(2√d)`) gets Ocvirk's radial
//! force `−4σ₀|Ω|ε²/(1 − ε²)²` along `e_r` (restoring for either sign of `Ω`)
//! and tangential force `πσ₀Ωε/(1 − ε²)^{3/2}` along `ẑ × e_r`. For `Ω > 0` and
//! a journal pushed down, the film pushes it up and towards `+x`, so under a
//! vertical load the journal settles in the lower right quadrant: it is
//! carried in the direction of rotation.
//!
//! # What the paper's printed formulas got wrong
//!
//! The paper's bracket `3x̄V − sinα G − 2cosα S` (and its `y` twin), with its
//! `V`, `S`, `G` and the prefactor `√(P̃² + Q̃²)/(1 − ε²)`, is algebraically the
//! same as `W(Φ_ns u + Φ_ss t)` above, so `V`, `S`, `G` and `σ` as printed are
//! right. What is wrong:
//!
//! 1. **Sign.** Eq. (10) as printed is `F = +σ f`; the force on the journal is
//!    `−σ f` (Adiletta et al., 1996, carry the minus sign). As printed, a
//!    journal pushed off centre would be pushed further out (it is the force
//!    on the housing, while eq. (7) needs the force on the journal).
//! 2. **Scaling by Ω.** The paper's `P̃ = x̄ − 2 dȳ/dτ`, `Q̃ = ȳ + 2 dx̄/dτ` use
//!    the time `τ = Ωt`, i.e. `P̃ = P/Ω`, `Q̃ = Q/Ω`. That is singular at
//!    `Ω = 0`, and for `Ω < 0` it picks the wrong half of the film and, with
//!    `σ ∝ Ω`, turns the radial restoring force into a repelling one. Using the
//!    dimensional `P`, `Q` (rad/s) with `σ₀` is exact for every sign of `Ω`.
//! 3. **The α formula.** `α = arctan(Q̃/P̃) − (π/2)sign(Q̃/P̃) − (π/2)sign(Q̃)`
//!    divides by zero at `P̃ = 0` and, with `sign(0) = 0`, gives `α = 0` instead
//!    of `π` at `Q̃ = 0, P̃ > 0`: the wrong half of the film. It is `atan2(Q, P) ± π`
//!    elsewhere. Here `α` is never formed (only `u`, `t`).
//!
//! The closed form here is checked against an independent adaptive quadrature
//! of the Reynolds pressure in `tests/oil_film_quadrature.rs`.
//!
//! # Beyond the film: `ε > ε_s` and the wall
//!
//! The short-bearing force diverges like `(1 − ε²)^{-2}` as `ε → 1`. This is a
//! *model regularisation*, not clamping of the input: the state is never
//! altered, only the film law is replaced near and beyond the wall.
//!
//! * For `ε > ε_s =` [`FILM_ECCENTRICITY_LIMIT`] the film force is evaluated at
//!   the position projected radially onto `ε = ε_s` (same direction, same
//!   velocities, same speed), so it stays finite, continuous and keeps its
//!   squeeze damping against the wall.
//! * For `ε > 1` the journal touches the bearing: a radial wall force
//!   `−k_w (ε − 1) c e_r = −k_w (1 − 1/ε) (x, y)` pushes it back.
//!
//! Both pieces are continuous in the state (kinks at `ε = ε_s` and `ε = 1`),
//! so a run-up from rest, with the journal lying on the wall at `Ω = 0`, is
//! well defined: there the film gives zero and the wall carries the load.
//!
//! Parameters must be positive and finite (checked where the parameters are
//! built); for finite states of physical magnitude the force and its tangent
//! are finite, never NaN.

use core::f64::consts::FRAC_PI_2;
use libm::{atan, sqrt};
use nalgebra::{Matrix2, Vector2};

/// `ε_s`: eccentricity ratio beyond which the film force is taken at the
/// position projected radially onto `ε = ε_s` (see the module docs).
pub const FILM_ECCENTRICITY_LIMIT: f64 = 0.98;

/// A plain short journal bearing (Ocvirk, π-film) with a stiff wall at `ε = 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShortBearing {
    /// `L`: axial length of the film, m.
    pub length: f64,
    /// `D = 2R`: journal diameter, m.
    pub diameter: f64,
    /// `c`: radial clearance, m.
    pub clearance: f64,
    /// `η`: dynamic viscosity of the oil, Pa·s.
    pub viscosity: f64,
    /// `k_w`: radial stiffness of the bearing wall once the journal touches it
    /// (`ε > 1`), N/m.
    pub wall_stiffness: f64,
}

pub use super::ForceTangent;

/// The oil film at a journal's state ([`ShortBearing::film`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmState {
    /// The film's journal position relative to the housing, m: the journal's
    /// own inside `ε_s`, projected radially onto `ε_s` beyond it.
    pub position: [f64; 2],
    /// `1 − ε²` at that position.
    pub one_minus_eps2: f64,
    /// The film force on the journal, N (the wall's, beyond `ε = 1`, not
    /// included).
    pub force: [f64; 2],
}

/// The state reduced to what the film law needs, after the regularisation.
struct Reduced {
    /// `1/c`, 1/m.
    inv_c: f64,
    /// `σ₀`, N·s.
    sigma0: f64,
    /// Film position `r̄` (clearance units), projected onto `ε_s` if beyond it.
    r: [f64; 2],
    /// `w = (P, Q)`, rad/s, formed with the film position.
    w: [f64; 2],
    /// `ε` of the true position when projected (`> ε_s`), else 0 (unused).
    eps: f64,
    /// Whether `r` is the projection of the true position.
    projected: bool,
    /// Wall force, N (zero unless `ε > 1`).
    wall: [f64; 2],
}

/// The nondimensional film force `f = F/σ₀` (rad/s) and the invariants its
/// tangent reuses.
struct Film {
    f: [f64; 2],
    /// `W = |w|`, rad/s; when zero the other fields below are unused.
    w_norm: f64,
    u: [f64; 2],
    t: [f64; 2],
    n: f64,
    s: f64,
    d: f64,
    e: f64,
    g: f64,
    phi_ns: f64,
    phi_ss: f64,
}

/// The closed-form π-film force `f = Φ_ns w − Φ_ss (Q, −P)` at film position
/// `r` (clearance units, `|r| ≤ ε_s`) and `w = (P, Q)` (rad/s).
#[inline]
fn film(r: [f64; 2], w: [f64; 2]) -> Film {
    let [x, y] = r;
    let [p, q] = w;
    let d = 1.0 - (x * x + y * y);
    let w2 = p * p + q * q;
    if w2 <= 0.0 {
        // No spin-driven wedge and no squeeze: no pressure anywhere.
        return Film {
            f: [0.0, 0.0],
            w_norm: 0.0,
            u: [1.0, 0.0],
            t: [0.0, 1.0],
            n: 0.0,
            s: 0.0,
            d,
            e: d,
            g: 0.0,
            phi_ns: 0.0,
            phi_ss: 0.0,
        };
    }
    let w_norm = sqrt(w2);
    let inv_w = 1.0 / w_norm;
    let u = [-p * inv_w, -q * inv_w];
    let t = [q * inv_w, -p * inv_w];
    let n = x * u[0] + y * u[1];
    let s = x * t[0] + y * t[1];
    let e = d + s * s;
    let inv_sqrt_d = 1.0 / sqrt(d);
    // T = π/2 + atan(s/√d) ∈ (0, π); `atan` is about half the cost of `atan2`.
    let g = (FRAC_PI_2 + atan(s * inv_sqrt_d)) * inv_sqrt_d;
    let inv_d = inv_sqrt_d * inv_sqrt_d;
    let inv_d2 = inv_d * inv_d;
    let phi_ss = 2.0 * (g * (d + 3.0 * s * s) + 3.0 * s) * inv_d2;
    let phi_ns = 2.0 * n * (3.0 * g * s + 2.0 + s * s / e) * inv_d2;
    let f = [phi_ns * p - phi_ss * q, phi_ns * q + phi_ss * p];
    Film { f, w_norm, u, t, n, s, d, e, g, phi_ns, phi_ss }
}

impl ShortBearing {
    /// `σ₀ = η R L³/(4c²)`, so that the paper's Sommerfeld coefficient is
    /// `σ = η Ω R L (R/c)² (L/D)² = σ₀ Ω`. Units N·s: `σ₀` times a rate (rad/s)
    /// is a force, and `σ₀/c` (N·s/m) is the scale of the squeeze damping (at
    /// the centre the damping is `2πσ₀/c` in every direction).
    #[must_use]
    pub fn squeeze_coefficient(&self) -> f64 {
        let inv_c = 1.0 / self.clearance;
        self.sigma0(inv_c)
    }

    #[inline]
    fn sigma0(&self, inv_c: f64) -> f64 {
        let l = self.length;
        0.125 * self.viscosity * self.diameter * l * l * l * inv_c * inv_c
    }

    /// Nondimensionalise, regularise beyond `ε_s`, and form the wall force.
    #[inline]
    fn reduce(&self, position: [f64; 2], velocity: [f64; 2], speed: f64) -> Reduced {
        let inv_c = 1.0 / self.clearance;
        let sigma0 = self.sigma0(inv_c);
        let mut r = [position[0] * inv_c, position[1] * inv_c];
        let eps2 = r[0] * r[0] + r[1] * r[1];
        let mut eps = 0.0;
        let mut projected = false;
        let mut wall = [0.0, 0.0];
        if eps2 > FILM_ECCENTRICITY_LIMIT * FILM_ECCENTRICITY_LIMIT {
            eps = sqrt(eps2);
            projected = true;
            if eps > 1.0 {
                // −k_w (ε − 1) c e_r, with c e_r = position/ε.
                let k = -self.wall_stiffness * (1.0 - 1.0 / eps);
                wall = [k * position[0], k * position[1]];
            }
            let kappa = FILM_ECCENTRICITY_LIMIT / eps;
            r = [kappa * r[0], kappa * r[1]];
        }
        let w = [speed * r[0] - 2.0 * velocity[1] * inv_c, speed * r[1] + 2.0 * velocity[0] * inv_c];
        Reduced { inv_c, sigma0, r, w, eps, projected, wall }
    }

    #[inline]
    fn total(red: &Reduced, film: &Film) -> [f64; 2] {
        [red.sigma0 * film.f[0] + red.wall[0], red.sigma0 * film.f[1] + red.wall[1]]
    }

    /// Film + wall force on the journal, N.
    ///
    /// `position`: journal centre relative to the housing centre, m;
    /// `velocity`: journal centre velocity relative to the housing, m/s;
    /// `speed`: journal spin `Ω`, rad/s (any sign, zero included).
    ///
    /// `F = σ₀ [Φ_ns w − Φ_ss (Q, −P)]` at the (regularised) film position,
    /// plus `−k_w (ε − 1) c e_r` for `ε > 1`; see the module docs. The reaction
    /// on the housing is `−F`.
    #[must_use]
    pub fn force(&self, position: [f64; 2], velocity: [f64; 2], speed: f64) -> [f64; 2] {
        let red = self.reduce(position, velocity, speed);
        let film = film(red.r, red.w);
        Self::total(&red, &film)
    }

    /// The film alone (no wall) at the journal's state: what the drag torque
    /// needs of it ([`crate::forces::drive_torque::bearing_drag`]), from the
    /// one evaluation that [`ShortBearing::force`] makes.
    #[must_use]
    pub fn film(&self, position: [f64; 2], velocity: [f64; 2], speed: f64) -> FilmState {
        let red = self.reduce(position, velocity, speed);
        let film = film(red.r, red.w);
        let c = self.clearance;
        FilmState {
            position: [c * red.r[0], c * red.r[1]],
            one_minus_eps2: film.d,
            force: [red.sigma0 * film.f[0], red.sigma0 * film.f[1]],
        }
    }

    /// The same force (bit for bit equal to [`ShortBearing::force`]) and its
    /// Jacobians with respect to position and velocity, for Newton–Raphson.
    ///
    /// The Jacobians are **analytic**: with `f = F_film/σ₀` and the third
    /// derivatives of `Φ` (module docs)
    ///
    /// ```text
    ///   Φ_nns = 2 [ B (d + 4n²) + n² (3s (g + s/e) + 2s²d/e²) ] / d³,   B = 3gs + 2 + s²/e,
    ///   Φ_nss = 2n [ g (3d + 15s²) + 13s + 2s³/e ] / d³,
    ///   Φ_sss = 2 [ 3gs (3d + 5s²) + 4d + 15s² ] / d³,
    ///   ∂f/∂r̄ = −W [u t] [[Φ_nns, Φ_nss], [Φ_nss, Φ_sss]] [u t]ᵀ,
    ///   ∂f/∂w = Φ_ns I − Φ_ss J − (nΦ_nss − sΦ_nns) u tᵀ − (nΦ_sss − sΦ_nss) t tᵀ,
    ///   J = [[0, 1], [−1, 0]]   (so that (Q, −P) = J w),
    /// ```
    ///
    /// using `∂n/∂r̄ = u`, `∂s/∂r̄ = t`, `∂n/∂w = −s t/W`, `∂s/∂w = n t/W`; then
    /// `∂F/∂x = (σ₀/c)(∂f/∂r̄ + Ω ∂f/∂w)·Π` with `Π = I` inside `ε_s` and
    /// `Π = (ε_s/ε)(I − e_r e_rᵀ)` for the projected position, and
    /// `∂F/∂ẋ = −(2σ₀/c) ∂f/∂w · J`. Wall: `−k_w [I − (1/ε)(I − e_r e_rᵀ)]`.
    ///
    /// At `w = 0` the film force, homogeneous of degree 1 in `w`, has no
    /// derivative in `w`. There `∂f/∂w` is taken as half the derivative of the
    /// full (2π, uncavitated) film, `−π d^{-3/2} [J + (3/d) r̄ r̄ᵀ J]`: the mean of
    /// the one-sided tangents along any `±ŵ` (because `f(w) − f(−w)` is the
    /// full-film force, linear in `w`), and the exact tangent at the centre.
    /// At the kinks `ε = ε_s` and `ε = 1` the tangent of the inner side is
    /// returned.
    #[must_use]
    pub fn force_and_tangent(&self, position: [f64; 2], velocity: [f64; 2], speed: f64) -> ForceTangent {
        let red = self.reduce(position, velocity, speed);
        let fl = film(red.r, red.w);
        let force = Self::total(&red, &fl);

        let j = Matrix2::new(0.0, 1.0, -1.0, 0.0);
        let (df_dr, df_dw) = if fl.w_norm > 0.0 {
            let Film { w_norm, n, s, d, e, g, phi_ns, phi_ss, .. } = fl;
            let u = Vector2::new(fl.u[0], fl.u[1]);
            let t = Vector2::new(fl.t[0], fl.t[1]);
            let inv_d3 = 1.0 / (d * d * d);
            let s_e = s / e;
            let b = 3.0 * g * s + 2.0 + s * s_e;
            let phi_nns = 2.0 * (b * (d + 4.0 * n * n) + n * n * (3.0 * s * (g + s_e) + 2.0 * s_e * s_e * d)) * inv_d3;
            let phi_nss = 2.0 * n * (g * (3.0 * d + 15.0 * s * s) + 13.0 * s + 2.0 * s * s * s_e) * inv_d3;
            let phi_sss = 2.0 * (3.0 * g * s * (3.0 * d + 5.0 * s * s) + 4.0 * d + 15.0 * s * s) * inv_d3;
            let ut = u * t.transpose();
            let df_dr =
                -w_norm * (phi_nns * u * u.transpose() + phi_nss * (ut + ut.transpose()) + phi_sss * t * t.transpose());
            let df_dw = phi_ns * Matrix2::identity()
                - phi_ss * j
                - (n * phi_nss - s * phi_nns) * ut
                - (n * phi_sss - s * phi_nss) * t * t.transpose();
            (df_dr, df_dw)
        } else {
            let r = Vector2::new(red.r[0], red.r[1]);
            let d = fl.d;
            let half_full = -core::f64::consts::PI / (d * sqrt(d)) * (j + (3.0 / d) * r * (r.transpose() * j));
            (Matrix2::zeros(), half_full)
        };

        let mut d_position = (red.sigma0 * red.inv_c) * (df_dr + speed * df_dw);
        if red.projected {
            let e_r = Vector2::new(position[0], position[1]) * (red.inv_c / red.eps);
            let tangential = Matrix2::identity() - e_r * e_r.transpose();
            d_position *= (FILM_ECCENTRICITY_LIMIT / red.eps) * tangential;
            if red.eps > 1.0 {
                d_position -= self.wall_stiffness * (Matrix2::identity() - tangential / red.eps);
            }
        }
        let d_velocity = (-2.0 * red.sigma0 * red.inv_c) * (df_dw * j);

        ForceTangent {
            force,
            d_position: [[d_position[(0, 0)], d_position[(0, 1)]], [d_position[(1, 0)], d_position[(1, 1)]]],
            d_velocity: [[d_velocity[(0, 0)], d_velocity[(0, 1)]], [d_velocity[(1, 0)], d_velocity[(1, 1)]]],
        }
    }
}
