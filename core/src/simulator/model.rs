//! The linear rotor model and everything of a simulator that the parameters
//! fix.
//!
//! ## The isotropic shaft in complex coordinates
//! The shaft is axisymmetric, so its coordinates come in pairs, one in each
//! plane through the axis (x and y of a node; the two halves of a pair of
//! modes), and with `z = x + i y` for each pair its equations of motion are
//!
//! ```text
//!   M_h z̈ + (C_h − iΩ G_h) ż + (K_h − iΩ̇ G_h) z = F,   F = F_x + i F_y,
//! ```
//!
//! with `M_h`, `K_h`, `C_h = αM_h + βK_h + C_e` the one-plane matrices and `G_h`
//! the gyroscopic coupling between the planes (`(Gu)_x = G_h u_y`,
//! `(Gu)_y = −G_h u_x`), all real and symmetric. The pedestal is a pair of
//! its own, not isotropic (the foundation spring acts in x, the looseness
//! law in y) but coupled to the shaft only through the right oil film.
//! `C_e` is the shaft elements' own damping, `Σ (α_e M_e + β_e K_e)` over
//! the elements that have a pair of their own (ROSS's elemental damping,
//! non-proportional where the pairs differ); it is zero for the paper's
//! rotor, whose damping is the Rayleigh pair alone.

use nalgebra::{ArrayStorage, SMatrix, SVector};

use heapless::Vec;

use super::load::{BearingForce, BearingLoad, RotorLoad, RubLoad};
use super::pairs::{self, Pairs, C};
use super::BuildError;
use crate::forces::drive_torque::SHAFT_POLAR_INERTIA;
use crate::forces::unbalance::unbalance_force_along;
use crate::layout::{BearingLaw, Layout, MAX_NONLINEAR_PAIRS};
use crate::linalg::Cholesky;
use crate::params::Parameters;
use crate::reduced::{self, matrices, DISC1, DISC2, N_PAIRS, N_SHAFT};
use crate::stepper::{LinearDynamics, Newmark};

/// The linear shaft of a rotor model with `H` coordinate pairs, as one
/// plane's matrices (module docs). The simulator's coordinates are
/// `N = 2(H + Q)` for `Q` pedestals: the nonlinear shaft pairs first, then
/// the pedestals' pairs, then the other shaft pairs, x before y in each pair
/// ([`crate::layout`]; the paper's rotor as in [`crate::reduced`]). The
/// core's own model is [`RotorModel::reduced`], tables in flash; the std
/// harness builds the full-order one, and any rotor file's.
#[derive(Clone, Debug, PartialEq)]
pub struct RotorModel<const H: usize> {
    /// One plane's mass matrix `M_h`, kg (and kg·m², modal units).
    pub mass: SMatrix<f64, H, H>,
    /// One plane's free stiffness matrix `K_h`, N/m.
    pub stiffness: SMatrix<f64, H, H>,
    /// Gyroscopic coupling `G_h`, kg·m²: `(Gu)_x = G_h u_y`, `(Gu)_y = −G_h u_x`.
    pub gyroscopic: SMatrix<f64, H, H>,
    /// Vertical weight of each pair per m/s² of gravity (the load is
    /// `g` times this in y, so negative), kg.
    pub weight_per_g: SVector<f64, H>,
    /// First two bending frequencies of the shaft on its Rayleigh reference
    /// supports, rad/s (1e9 N/m at the paper rotor's bearings).
    pub rayleigh_omega: [f64; 2],
    /// Polar moment of inertia of the shaft and discs about the axis, kg·m²
    /// (the drive torque's `I_p`).
    pub polar_inertia: f64,
    /// The paper rotor's layout: indices of the x of disc 1's two nodes (y
    /// follows each; [`Layout::paper`]).
    pub disc1: [usize; 2],
    /// The same of disc 2's.
    pub disc2: [usize; 2],
    /// The shaft elements' own damping `C_e = Σ (α_e M_e + β_e K_e)`, N·s/m,
    /// on top of the Rayleigh pair of the parameters (zero: none).
    pub element_damping: SMatrix<f64, H, H>,
}

/// One plane's block of a committed table of the reduced shaft (pairs of
/// coordinates `2i, 2i+1`): `xx` for the symmetric matrices, `xy` for the
/// gyroscopic one. Fails the build if the table is not the isotropic shaft's
/// (x and y uncoupled and alike, or the gyroscopic coupling antisymmetric).
const fn plane(table: &[[f64; N_SHAFT]; N_SHAFT], gyroscopic: bool) -> SMatrix<f64, N_PAIRS, N_PAIRS> {
    let mut out = [[0.0; N_PAIRS]; N_PAIRS];
    let mut i = 0;
    while i < N_PAIRS {
        let mut j = 0;
        while j < N_PAIRS {
            let (xx, xy) = (table[2 * i][2 * j], table[2 * i][2 * j + 1]);
            let (yx, yy) = (table[2 * i + 1][2 * j], table[2 * i + 1][2 * j + 1]);
            if gyroscopic {
                assert!(xx == 0.0 && yy == 0.0 && yx == -xy, "gyroscopic table is not isotropic");
                out[j][i] = xy;
            } else {
                assert!(xy == 0.0 && yx == 0.0 && xx == yy, "table is not isotropic");
                out[j][i] = xx;
            }
            j += 1;
        }
        i += 1;
    }
    SMatrix::from_array_storage(ArrayStorage(out))
}

/// The vertical entries of the committed weight (the horizontal ones are zero).
const fn vertical(weight: &[f64; N_SHAFT]) -> SVector<f64, N_PAIRS> {
    let mut out = [0.0; N_PAIRS];
    let mut i = 0;
    while i < N_PAIRS {
        assert!(weight[2 * i] == 0.0, "the shaft's weight has a horizontal part");
        out[i] = weight[2 * i + 1];
        i += 1;
    }
    SVector::from_array_storage(ArrayStorage([out]))
}

/// The committed Craig-Bampton reduction, one plane's blocks, in flash.
static REDUCED: RotorModel<N_PAIRS> = RotorModel {
    mass: plane(&matrices::SHAFT_MASS, false),
    stiffness: plane(&matrices::SHAFT_STIFFNESS, false),
    gyroscopic: plane(&matrices::SHAFT_GYROSCOPIC, true),
    element_damping: SMatrix::from_array_storage(ArrayStorage([[0.0; N_PAIRS]; N_PAIRS])),
    weight_per_g: vertical(&matrices::SHAFT_WEIGHT_PER_G),
    rayleigh_omega: matrices::RAYLEIGH_OMEGA,
    polar_inertia: SHAFT_POLAR_INERTIA,
    disc1: DISC1,
    disc2: DISC2,
};

impl<const H: usize> RotorModel<H> {
    /// All zeros: storage that a model image's shaft is read into
    /// ([`crate::image::Image::shaft_into`]).
    pub const ZERO: Self = Self {
        mass: SMatrix::from_array_storage(ArrayStorage([[0.0; H]; H])),
        stiffness: SMatrix::from_array_storage(ArrayStorage([[0.0; H]; H])),
        gyroscopic: SMatrix::from_array_storage(ArrayStorage([[0.0; H]; H])),
        element_damping: SMatrix::from_array_storage(ArrayStorage([[0.0; H]; H])),
        weight_per_g: SVector::from_array_storage(ArrayStorage([[0.0; H]])),
        rayleigh_omega: [0.0; 2],
        polar_inertia: 0.0,
        disc1: [0; 2],
        disc2: [0; 2],
    };
}

impl<const H: usize> RotorModel<H> {
    /// Whether the shaft's elements have damping of their own (`C_e ≠ 0`):
    /// the step and the damping forces add its terms only then.
    pub fn has_element_damping(&self) -> bool {
        self.element_damping.iter().any(|&c| c != 0.0)
    }
}

impl RotorModel<N_PAIRS> {
    /// The committed Craig-Bampton reduction (a `'static` table).
    pub const fn reduced() -> &'static Self {
        &REDUCED
    }
}

impl<const H: usize> Model<H> {
    /// A placeholder model of `rotor`, all zeros but the parameters:
    /// storage that [`super::Simulator::rebuild`] fills in place.
    pub(super) const fn shell(rotor: &'static RotorModel<H>) -> Self {
        Self {
            params: Parameters::DEFAULT,
            rotor,
            layout: Layout::EMPTY,
            pairs: Pairs { p: 0, q: 0 },
            rayleigh: [0.0; 2],
            load: RotorLoad {
                bearings: Vec::new(),
                coefficients: Vec::new(),
                rubs: Vec::new(),
                rub_tolerance: 0.0,
                supports: Vec::new(),
                pedestal_base: 0,
            },
            scheme: Newmark::AVERAGE_ACCELERATION,
            impact: ImpactConstants {
                mobility: [[0.0; H]; MAX_NONLINEAR_PAIRS],
                damping: [0.0; H],
                gyroscopic: [0.0; H],
            },
        }
    }
}

/// The constants of the rigid casing's impact law (module `contact`):
/// `M⁻¹` at the nonlinear coordinates and what damping and gyroscopic
/// forces make of an impulse at the first rub's node.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ImpactConstants<const H: usize> {
    /// Columns of `M_h⁻¹` at the nonlinear shaft pairs, 1/kg.
    pub mobility: [[f64; H]; MAX_NONLINEAR_PAIRS],
    /// `M_h⁻¹ C_h M_h⁻¹ e_r` (`e_r` the first rub's pair), 1/(kg·s).
    pub damping: [f64; H],
    /// `M_h⁻¹ G_h M_h⁻¹ e_r`, 1/kg (per rad/s; the coupling is `−i` times it).
    pub gyroscopic: [f64; H],
}

/// Everything of a simulator that the parameters and the layout fix:
/// matrices, loads and the constants of the impact law. Read, never
/// written, by a step.
#[derive(Clone, Debug)]
pub(crate) struct Model<const H: usize> {
    pub(super) params: Parameters,
    pub(crate) rotor: &'static RotorModel<H>,
    pub(crate) layout: Layout,
    pub(crate) pairs: Pairs,
    /// Rayleigh coefficients `(α, β)` of the shaft's damping, 1/s and s.
    pub(crate) rayleigh: [f64; 2],
    pub(crate) load: RotorLoad,
    pub(crate) scheme: Newmark,
    pub(crate) impact: ImpactConstants<H>,
}

impl<const H: usize> Model<H> {
    /// Makes this the model of the healthy rotor (its bearings, no rub,
    /// every pedestal on its linear support) with `params` (validated: the
    /// run's values), its shaft and `layout`: in place, so that no model
    /// is copied out of a `Result` (on error it is left unspecified).
    #[cold] // once per build; out of line, its temporaries out of callers' frames
    #[inline(never)]
    pub(super) fn make_healthy(&mut self, params: Parameters, mut layout: Layout) -> Result<(), BuildError> {
        let rotor = self.rotor;
        let [w1, w2] = rotor.rayleigh_omega;
        let (alpha, beta) = reduced::rayleigh_coefficients(params.rayleigh_xi1, params.rayleigh_xi2, w1, w2);
        let pairs = Pairs { p: layout.nonlinear_pairs as usize, q: layout.pedestals.len() };
        let pedestal_base = 2 * pairs.p;
        let mut bearings = Vec::new();
        for b in &layout.bearings {
            let law = match b.law {
                BearingLaw::Film(film) => BearingForce::Film(film),
                BearingLaw::Linear { first, count, interpolation } => {
                    BearingForce::Linear { first, count, interpolation }
                }
            };
            let housing = b.pedestal.map(|j| pedestal_base + 2 * j as usize);
            // (The layout's capacities are the load's.)
            let _ = bearings.push(BearingLoad { journal: 2 * b.journal as usize, housing, law });
        }
        let supports = layout.pedestals.iter().map(|p| p.vertical(false)).collect();
        // The linear bearings' tables live in the load, once (the layout
        // keeps the rest; `layout()` puts them back).
        let load = RotorLoad {
            bearings,
            coefficients: core::mem::take(&mut layout.coefficients),
            rubs: Vec::new(),
            rub_tolerance: layout.rub_tolerance,
            supports,
            pedestal_base,
        };
        *self = Self {
            params,
            rotor,
            layout,
            pairs,
            rayleigh: [alpha, beta],
            load,
            scheme: Newmark { beta: params.solver.beta, gamma: params.solver.gamma },
            impact: ImpactConstants {
                mobility: [[0.0; H]; MAX_NONLINEAR_PAIRS],
                damping: [0.0; H],
                gyroscopic: [0.0; H],
            },
        };
        let model = self;
        let mass = model.mass_inverse()?;
        for (a, column) in model.impact.mobility.iter_mut().enumerate().take(pairs.p) {
            *column = core::array::from_fn(|i| if i == a { 1.0 } else { 0.0 });
            mass.solve(column);
        }
        if let Some(rub) = model.layout.rubs.first() {
            let e = model.impact.mobility[rub.pair as usize];
            let mut damping = model.damping_times(&e);
            mass.solve(&mut damping);
            let mut gyroscopic = mul(&rotor.gyroscopic, &e);
            mass.solve(&mut gyroscopic);
            model.impact.damping = damping;
            model.impact.gyroscopic = gyroscopic;
        }
        Ok(())
    }

    /// The layout the model was built with, whole.
    #[cold]
    #[inline(never)]
    pub(super) fn layout(&self) -> Layout {
        Layout { coefficients: self.load.coefficients.clone(), ..self.layout.clone() }
    }

    /// The faults of the layout added to the healthy model, each rub's
    /// casing centred at `centres[r]` (m).
    #[cold]
    #[inline(never)]
    pub(super) fn add_faults(&mut self, centres: &[[f64; 2]]) {
        self.load.rubs.clear();
        for (site, &centre) in self.layout.rubs.iter().zip(centres) {
            if site.enabled {
                let _ = self.load.rubs.push(RubLoad { at: 2 * site.pair as usize, rub: site.rub, centre });
            }
        }
        // The multiplier is the first layout rub's: a rigid casing that is
        // not there leaves the others compliant.
        let first_on = self.layout.rubs.first().is_some_and(|r| r.enabled);
        self.load.rub_tolerance = if first_on { self.layout.rub_tolerance } else { f64::INFINITY };
        self.load.supports = self.layout.pedestals.iter().map(|p| p.vertical(true)).collect();
    }

    /// External load at rotor angle `phi`, speed and acceleration, in the
    /// model's layout: weight and unbalance.
    pub(crate) fn external_load<const N: usize>(&self, phi: f64, speed: f64, accel: f64) -> SVector<f64, N> {
        let mut f = self.weight();
        let (s, c) = libm::sincos(phi);
        for u in &self.layout.unbalances {
            let [ux, uy] = unbalance_force_along(u.magnitude, rotate([c, s], u.phase), speed, accel);
            for &i in &u.coordinates {
                f[i as usize] += ux;
                f[i as usize + 1] += uy;
            }
        }
        f
    }

    /// The weight of the shaft, discs and pedestals in the model's layout, N.
    pub(crate) fn weight<const N: usize>(&self) -> SVector<f64, N> {
        let g = self.params.gravity;
        let shaft: [C; H] = core::array::from_fn(|i| C::new(0.0, g * self.rotor.weight_per_g[i]));
        let pedestals: [[f64; 2]; crate::layout::MAX_PEDESTALS] = core::array::from_fn(|j| self.pedestal_weight(j));
        pairs::assemble(&shaft, &pedestals[..self.pairs.q], self.pairs)
    }

    /// Pedestal `j`'s weight, N (x, y); zero beyond the last.
    pub(crate) fn pedestal_weight(&self, j: usize) -> [f64; 2] {
        match self.layout.pedestals.get(j) {
            Some(p) => [0.0, -p.mass * self.params.gravity],
            None => [0.0; 2],
        }
    }

    /// `M_h⁻¹` as a Cholesky factorisation.
    pub(super) fn mass_inverse(&self) -> Result<Cholesky<H>, BuildError> {
        Cholesky::new(self.rotor.mass.data.0).ok_or(BuildError::SingularMass)
    }

    /// `C_h x = αM_h x + βK_h x + C_e x`.
    pub(crate) fn damping_times(&self, x: &[f64; H]) -> [f64; H] {
        let [alpha, beta] = self.rayleigh;
        let (m, k) = (mul(&self.rotor.mass, x), mul(&self.rotor.stiffness, x));
        let mut c: [f64; H] = core::array::from_fn(|i| alpha * m[i] + beta * k[i]);
        if self.rotor.has_element_damping() {
            let e = mul(&self.rotor.element_damping, x);
            c.iter_mut().zip(e).for_each(|(c, e)| *c += e);
        }
        c
    }

    /// The linear matrices of all `N` coordinates, assembled (for linear
    /// analyses and the reference stepper; `N = 2(H + Q)`).
    pub(crate) fn dense_dynamics<const N: usize>(&self) -> LinearDynamics<N> {
        let r = self.rotor;
        let pairs = self.pairs;
        let [alpha, beta] = self.rayleigh;
        let own = r.has_element_damping();
        let mut d = LinearDynamics {
            mass: SMatrix::zeros(),
            damping: SMatrix::zeros(),
            gyroscopic: SMatrix::zeros(),
            stiffness: SMatrix::zeros(),
        };
        for i in 0..H {
            for j in 0..H {
                let (pi, pj) = (2 * pairs.model(i), 2 * pairs.model(j));
                for c in 0..2 {
                    let (m, k) = (r.mass[(i, j)], r.stiffness[(i, j)]);
                    d.mass[(pi + c, pj + c)] = m;
                    d.stiffness[(pi + c, pj + c)] = k;
                    d.damping[(pi + c, pj + c)] = m * alpha + k * beta;
                    if own {
                        d.damping[(pi + c, pj + c)] += r.element_damping[(i, j)];
                    }
                }
                d.gyroscopic[(pi, pj + 1)] = r.gyroscopic[(i, j)];
                d.gyroscopic[(pi + 1, pj)] = -r.gyroscopic[(i, j)];
            }
        }
        for (j, p) in self.layout.pedestals.iter().enumerate() {
            let q = pairs.pedestal(j);
            let stiffness = [p.stiffness_x, 0.0];
            for c in 0..2 {
                d.mass[(q + c, q + c)] = p.mass;
                d.damping[(q + c, q + c)] = p.damping[c];
                d.stiffness[(q + c, q + c)] = stiffness[c];
            }
        }
        d
    }
}

/// `(cos φ, sin φ)` turned by the phase `(cos ψ, sin ψ)`: `(cos(φ + ψ),
/// sin(φ + ψ))`, the direction itself at phase 0 (bit for bit).
#[inline(always)]
pub(crate) fn rotate(direction: [f64; 2], phase: [f64; 2]) -> [f64; 2] {
    if phase == [1.0, 0.0] {
        return direction;
    }
    let ([c, s], [cp, sp]) = (direction, phase);
    [c * cp - s * sp, s * cp + c * sp]
}

/// `A x` of a square matrix and a vector of plain arrays.
pub(crate) fn mul<const H: usize>(a: &SMatrix<f64, H, H>, x: &[f64; H]) -> [f64; H] {
    let mut out = [0.0; H];
    for (col, &xj) in a.data.0.iter().zip(x) {
        for (o, aij) in out.iter_mut().zip(col) {
            *o += aij * xj;
        }
    }
    out
}
