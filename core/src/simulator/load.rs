//! The nonlinear load of the rotor and where it acts: every bearing (an
//! oil film or linear coefficients, between its journal and its pedestal or
//! the ground), every rub, and each pedestal's vertical support, on the
//! first `NL` coordinates ([`crate::layout`] lists them).

use heapless::Vec;
use nalgebra::{SMatrix, SVector};

use crate::forces::looseness::Looseness;
use crate::forces::oil_film::ShortBearing;
use crate::forces::rub::Rub;
use crate::forces::ForceTangent;
use crate::layout::{Coefficients, Interpolation, MAX_BEARINGS, MAX_COEFFICIENTS, MAX_PEDESTALS, MAX_RUBS};
use crate::stepper::{NonlinearForce, NonlinearLoad};

/// The nonlinear coordinates' entries of a model-layout vector (they come
/// first: the nonlinear shaft pairs, then the pedestals).
pub(super) fn nonlinear<const N: usize, const NL: usize>(v: &SVector<f64, N>) -> SVector<f64, NL> {
    v.fixed_rows::<NL>(0).into_owned()
}

/// A bearing's law in the load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum BearingForce {
    /// The short-bearing film.
    Film(ShortBearing),
    /// Linear coefficients: rows of [`RotorLoad::coefficients`] and their rule.
    Linear { first: u8, count: u8, interpolation: Interpolation },
}

/// A bearing between the journal at nonlinear coordinate `journal` (x; y
/// follows) and the housing at `housing` (a pedestal's x), or the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BearingLoad {
    pub journal: usize,
    pub housing: Option<usize>,
    pub law: BearingForce,
}

/// A rub at the nonlinear coordinate `at` (x; y follows), its casing
/// centred at `centre`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RubLoad {
    pub at: usize,
    pub rub: Rub,
    pub centre: [f64; 2],
}

/// The nonlinear forces of the rotor on its first `NL` coordinates.
#[derive(Clone, Debug)]
pub struct RotorLoad {
    pub(crate) bearings: Vec<BearingLoad, MAX_BEARINGS>,
    pub(crate) coefficients: Vec<Coefficients, MAX_COEFFICIENTS>,
    /// The rubs in contact law (faults on); the first takes the
    /// augmented-Lagrange multiplier when [`Self::rub_tolerance`] is finite.
    pub(crate) rubs: Vec<RubLoad, MAX_RUBS>,
    /// The first rub's penetration tolerance ζ, m (`∞`: compliant).
    pub(crate) rub_tolerance: f64,
    /// Each pedestal's vertical support, acting on `pedestal_base + 2j + 1`.
    pub(crate) supports: Vec<Looseness, MAX_PEDESTALS>,
    /// Nonlinear coordinate of the first pedestal's x.
    pub(crate) pedestal_base: usize,
}

/// One law of the load where it acts: a planar law between coordinates
/// `i` (its node, x; y follows) and `h` (the housing's, or the ground),
/// `+law` on `i`'s and `−law` on `h`'s; or a pedestal's vertical support
/// at coordinate `i` with its force and slope.
enum Visit<'a> {
    Pair(&'a ForceTangent, usize, Option<usize>),
    Support(usize, f64, f64),
}

fn pair<const NL: usize>(v: &SVector<f64, NL>, i: usize) -> [f64; 2] {
    [v[i], v[i + 1]]
}

impl RubLoad {
    /// The node's position relative to the casing centre, m, from `u` in
    /// the model's layout (the nonlinear coordinates first).
    #[inline]
    pub(super) fn position<const N: usize>(&self, u: &SVector<f64, N>) -> [f64; 2] {
        [u[self.at] - self.centre[0], u[self.at + 1] - self.centre[1]]
    }
}

impl RotorLoad {
    /// Whether the first rub is a rigid casing (the multiplier's).
    pub(crate) fn rigid(&self) -> Option<&RubLoad> {
        if self.rub_tolerance.is_finite() {
            self.rubs.first()
        } else {
            None
        }
    }

    /// The multiplier of rub `r`: `lambda` for the rigid casing, else 0.
    fn multiplier(&self, r: usize, lambda: f64) -> f64 {
        if r == 0 && self.rub_tolerance.is_finite() {
            lambda
        } else {
            0.0
        }
    }

    /// The linear bearing's coefficients at `speed`.
    fn coefficients_at(&self, first: u8, count: u8, interpolation: Interpolation, speed: f64) -> Coefficients {
        let rows = &self.coefficients[first as usize..(first + count) as usize];
        crate::layout::coefficients_in(rows, interpolation, speed)
    }

    /// Visits every law at positions `q`, velocities `w` with its force and
    /// (when `tangents`) its tangents, and where it acts ([`Visit`]).
    #[inline(always)]
    fn laws<const NL: usize>(
        &self,
        q: &SVector<f64, NL>,
        w: &SVector<f64, NL>,
        speed: f64,
        lambda: f64,
        tangents: bool,
        mut visit: impl FnMut(Visit),
    ) {
        for b in &self.bearings {
            let (j, h) = (b.journal, b.housing);
            let relative = |v: &SVector<f64, NL>| match h {
                Some(p) => [v[j] - v[p], v[j + 1] - v[p + 1]],
                None => pair(v, j),
            };
            let (x, v) = (relative(q), relative(w));
            let law = match b.law {
                BearingForce::Film(film) => {
                    if tangents {
                        film.force_and_tangent(x, v, speed)
                    } else {
                        ForceTangent { force: film.force(x, v, speed), ..ForceTangent::ZERO }
                    }
                }
                BearingForce::Linear { first, count, interpolation } => {
                    let c = self.coefficients_at(first, count, interpolation, speed);
                    let (k, d) = (c.stiffness, c.damping);
                    let force = [0, 1].map(|r| -(k[r][0] * x[0] + k[r][1] * x[1] + d[r][0] * v[0] + d[r][1] * v[1]));
                    let neg = |m: [[f64; 2]; 2]| [[-m[0][0], -m[0][1]], [-m[1][0], -m[1][1]]];
                    ForceTangent { force, d_position: neg(k), d_velocity: neg(d) }
                }
            };
            visit(Visit::Pair(&law, j, h));
        }
        for (r, site) in self.rubs.iter().enumerate() {
            let x = site.position(q);
            let v = pair(w, site.at);
            let lambda = self.multiplier(r, lambda);
            let law = if tangents {
                site.rub.force(x, v, speed, lambda).tangent
            } else {
                ForceTangent { force: site.rub.force_only(x, v, speed, lambda), ..ForceTangent::ZERO }
            };
            visit(Visit::Pair(&law, site.at, None));
        }
        for (p, s) in self.supports.iter().enumerate() {
            let i = self.pedestal_base + 2 * p + 1;
            let (f, k) = s.force(q[i]);
            visit(Visit::Support(i, f, k));
        }
    }

    /// The forces at `q`, `w`, and, into `tangent` when given, the part
    /// `part` of each law's tangents (the supports' slopes too when
    /// `slopes`).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)] // the load's state and what to scatter where
    fn evaluate_into<const NL: usize>(
        &self,
        q: &SVector<f64, NL>,
        w: &SVector<f64, NL>,
        speed: f64,
        lambda: f64,
        mut t: Option<&mut SMatrix<f64, NL, NL>>,
        part: impl Fn(&ForceTangent) -> [[f64; 2]; 2],
        slopes: bool,
    ) -> SVector<f64, NL> {
        let mut f = SVector::<f64, NL>::zeros();
        let tangents = t.is_some();
        if let Some(t) = t.as_deref_mut() {
            // (Through the storage: nalgebra's element iterator behind
            // `fill` costs ten instructions an entry.)
            t.data.0 = [[0.0; NL]; NL];
        }
        self.laws(q, w, speed, lambda, tangents, |visit| match visit {
            Visit::Pair(law, i, h) => {
                for k in 0..2 {
                    f[i + k] += law.force[k];
                    if let Some(p) = h {
                        f[p + k] -= law.force[k];
                    }
                }
                if let Some(t) = t.as_deref_mut() {
                    let m = part(law);
                    let mut add = |r: usize, c: usize, sign: f64| {
                        for a in 0..2 {
                            for b in 0..2 {
                                t[(r + a, c + b)] += sign * m[a][b];
                            }
                        }
                    };
                    add(i, i, 1.0);
                    if let Some(p) = h {
                        add(i, p, -1.0);
                        add(p, i, -1.0);
                        add(p, p, 1.0);
                    }
                }
            }
            Visit::Support(i, force, slope) => {
                f[i] += force;
                if slopes {
                    if let Some(t) = t.as_deref_mut() {
                        t[(i, i)] += slope;
                    }
                }
            }
        });
        f
    }
}

impl<const NL: usize> NonlinearLoad<NL> for RotorLoad {
    fn evaluate(&self, q: &SVector<f64, NL>, w: &SVector<f64, NL>, speed: f64, lambda: f64) -> NonlinearForce<NL> {
        let mut d_position = SMatrix::zeros();
        let mut d_velocity = SMatrix::zeros();
        let force = self.evaluate_into(q, w, speed, lambda, Some(&mut d_position), |t| t.d_position, true);
        self.evaluate_into(q, w, speed, lambda, Some(&mut d_velocity), |t| t.d_velocity, false);
        NonlinearForce { force, d_position, d_velocity }
    }

    fn force(&self, q: &SVector<f64, NL>, w: &SVector<f64, NL>, speed: f64, lambda: f64) -> SVector<f64, NL> {
        self.evaluate_into(q, w, speed, lambda, None, |t| t.d_position, false)
    }

    fn step_tangent(
        &self,
        q: &SVector<f64, NL>,
        w: &SVector<f64, NL>,
        speed: f64,
        lambda: f64,
        c: f64,
        tangent: &mut SMatrix<f64, NL, NL>,
    ) -> SVector<f64, NL> {
        let combined = |t: &ForceTangent| {
            let (p, v) = (t.d_position, t.d_velocity);
            [[p[0][0] + c * v[0][0], p[0][1] + c * v[0][1]], [p[1][0] + c * v[1][0], p[1][1] + c * v[1][1]]]
        };
        self.evaluate_into(q, w, speed, lambda, Some(tangent), combined, true)
    }

    /// Augmented-Lagrange update of the rigid casing's multiplier. The
    /// paper's `λ += k_r δ` cuts the penetration per pass only by
    /// `k_r/(k_r + k_eff)` (`k_eff ~ m/(βh²) ≫ k_r`). Here the update
    /// stiffness is the contact's true one in this step, `1/(nᵀ C n)` with
    /// `C = ∂q/∂f` the step's compliance at the rub's node (the Schur
    /// complement of the step's Jacobian, contact spring included): a Newton
    /// step on `δ(λ) = 0`, so the pass after one update meets the tolerance
    /// `ζ` (a loaded step takes two passes; measured at most 2 at 3000, 4500
    /// and 8000 rpm).
    fn update_multiplier(
        &self,
        q: &SVector<f64, NL>,
        lambda: f64,
        pass: u32,
        compliance: impl FnOnce() -> SMatrix<f64, NL, NL>,
    ) -> Option<f64> {
        let site = self.rigid()?;
        let r = site.rub.contact(site.position(q), lambda);
        if r.normal_force <= 0.0 {
            return (lambda != 0.0).then_some(0.0);
        }
        // A loaded contact always takes one update in a step, even inside
        // the tolerance: the update is a Newton step on δ(λ) that lands at
        // |δ| ~ 1e-11 m, so the casing stays rigid. Else a light touch would
        // be a 2e7 N/m spring and a firmer one a rigid wall, and a contact
        // that persists would creep to ζ and snap back, a jump of ζ in a step
        // that the motion feels as a train of small impacts.
        if libm::fabs(r.penetration) < self.rub_tolerance && pass > 1 {
            return None;
        }
        // dδ/dλ = −nᵀ C n (the friction part of ∂f/∂λ turns δ only weakly
        // and changes the rate of convergence, not the converged λ).
        let n = r.normal;
        let compliance = compliance();
        let c = |a: usize, b: usize| compliance[(site.at + a, site.at + b)];
        let ncn = n[0] * (c(0, 0) * n[0] + c(0, 1) * n[1]) + n[1] * (c(1, 0) * n[0] + c(1, 1) * n[1]);
        let stiffness = if ncn > 0.0 { 1.0 / ncn } else { site.rub.stiffness };
        let next = libm::fmax(0.0, lambda + stiffness * r.penetration);
        (next != lambda).then_some(next)
    }
}
