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
//! with `M_h`, `K_h`, `C_h = αM_h + βK_h` the one-plane matrices and `G_h`
//! the gyroscopic coupling between the planes (`(Gu)_x = G_h u_y`,
//! `(Gu)_y = −G_h u_x`), all real and symmetric. The pedestal is a pair of
//! its own, not isotropic (the foundation spring acts in x, the looseness
//! law in y) but coupled to the shaft only through the right oil film.

use nalgebra::{ArrayStorage, SMatrix, SVector};

use super::load::RotorLoad;
use super::pairs::{self, model_pair, C, NL_PAIRS};
use super::BuildError;
use crate::forces::looseness::Looseness;
use crate::forces::oil_film::ShortBearing;
use crate::forces::rub::Rub;
use crate::forces::unbalance::unbalance_force_along;
use crate::linalg::Cholesky;
use crate::params::{LoosenessParameters, Parameters};
use crate::reduced::{self, matrices, DISC1, DISC2, N_PAIRS, N_SHAFT, PEDESTAL, RUB_NODE};
use crate::stepper::{LinearDynamics, Newmark};

/// The linear shaft of a rotor model with `H` coordinate pairs, as one
/// plane's matrices (module docs). The simulator's coordinates are
/// `N = 2H + 2`: the pairs of the nonlinear coordinates first (left journal,
/// right journal, node 19), then the pedestal's pair, then the other shaft
/// pairs, x before y in each pair (as in [`crate::reduced`]). The core's own
/// model is [`RotorModel::reduced`], tables in flash; the std harness builds
/// the full-order one with the same layout.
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
    /// First two bending frequencies of the shaft on 1e9 N/m supports, rad/s
    /// (the Rayleigh reference).
    pub rayleigh_omega: [f64; 2],
    /// Indices of the x of disc 1's two nodes (y follows each).
    pub disc1: [usize; 2],
    /// Indices of the x of disc 2's two nodes (y follows each).
    pub disc2: [usize; 2],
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
    weight_per_g: vertical(&matrices::SHAFT_WEIGHT_PER_G),
    rayleigh_omega: matrices::RAYLEIGH_OMEGA,
    disc1: DISC1,
    disc2: DISC2,
};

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
            rayleigh: [0.0; 2],
            pedestal: Pedestal { mass: 0.0, damping: 0.0, stiffness: [0.0; 2] },
            disc_nodes: [0; 4],
            load: RotorLoad {
                bearing: ShortBearing {
                    length: 0.0,
                    diameter: 0.0,
                    clearance: 0.0,
                    viscosity: 0.0,
                    wall_stiffness: 0.0,
                },
                rub: None,
                rub_tolerance: 0.0,
                casing_centre: [0.0; 2],
                support: Looseness { foundation_stiffness: 0.0, bolt_stiffness: 0.0, gap: 0.0 },
            },
            scheme: Newmark::AVERAGE_ACCELERATION,
            impact: ImpactConstants { mobility: [[0.0; H]; NL_PAIRS], damping: [0.0; H], gyroscopic: [0.0; H] },
        }
    }
}

/// The pedestal (node 26) with its linear supports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Pedestal {
    /// Mass `m_p`, kg.
    pub mass: f64,
    /// Damper `d` in x and y, N·s/m.
    pub damping: f64,
    /// Linear support in x (`k_f3`) and y (none: the looseness law), N/m.
    pub stiffness: [f64; 2],
}

/// The constants of the rigid casing's impact law (module `contact`):
/// `M⁻¹` at the nonlinear coordinates and what damping and gyroscopic
/// forces make of an impulse at node 19.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ImpactConstants<const H: usize> {
    /// Columns of `M_h⁻¹` at the nonlinear shaft pairs, 1/kg.
    pub mobility: [[f64; H]; NL_PAIRS],
    /// `M_h⁻¹ C_h M_h⁻¹ e₁₉`, 1/(kg·s).
    pub damping: [f64; H],
    /// `M_h⁻¹ G_h M_h⁻¹ e₁₉`, 1/kg (per rad/s; the coupling is `−i` times it).
    pub gyroscopic: [f64; H],
}

/// Everything of a simulator that the parameters fix: matrices, loads and
/// the constants of the impact law. Read, never written, by a step.
#[derive(Clone, Debug)]
pub(crate) struct Model<const H: usize> {
    pub(super) params: Parameters,
    pub(crate) rotor: &'static RotorModel<H>,
    /// Rayleigh coefficients `(α, β)` of the shaft's damping, 1/s and s.
    pub(crate) rayleigh: [f64; 2],
    pub(crate) pedestal: Pedestal,
    pub(crate) disc_nodes: [usize; 4],
    pub(crate) load: RotorLoad,
    pub(crate) scheme: Newmark,
    pub(crate) impact: ImpactConstants<H>,
}

impl<const H: usize> Model<H> {
    /// The model of the healthy rotor (oil films, no rub, the pedestal on
    /// its foundation) with `params` (validated) and the shaft `rotor`.
    #[cold] // once per build; out of line, its temporaries out of callers' frames
    #[inline(never)]
    pub(super) fn healthy(params: Parameters, rotor: &'static RotorModel<H>) -> Result<Self, BuildError> {
        let [w1, w2] = rotor.rayleigh_omega;
        let (alpha, beta) = reduced::rayleigh_coefficients(params.rayleigh_xi1, params.rayleigh_xi2, w1, w2);
        let disc_nodes = [rotor.disc1[0], rotor.disc1[1], rotor.disc2[0], rotor.disc2[1]];
        let mut model = Self {
            params,
            rotor,
            rayleigh: [alpha, beta],
            pedestal: Pedestal {
                mass: params.pedestal.mass,
                damping: params.pedestal.damping,
                // Horizontal support of the pedestal is linear; the vertical
                // one is the looseness law in the nonlinear load.
                stiffness: [params.looseness.foundation_stiffness, 0.0],
            },
            disc_nodes,
            load: RotorLoad {
                bearing: ShortBearing::from(&params.bearing),
                rub: None,
                rub_tolerance: params.rub.tolerance,
                casing_centre: [0.0; 2],
                support: Looseness::from(&LoosenessParameters { enabled: false, ..params.looseness }),
            },
            scheme: Newmark { beta: params.solver.beta, gamma: params.solver.gamma },
            impact: ImpactConstants { mobility: [[0.0; H]; NL_PAIRS], damping: [0.0; H], gyroscopic: [0.0; H] },
        };
        let mass = model.mass_inverse()?;
        for (a, column) in model.impact.mobility.iter_mut().enumerate() {
            *column = core::array::from_fn(|i| if i == a { 1.0 } else { 0.0 });
            mass.solve(column);
        }
        let e = model.impact.mobility[RUB_NODE / 2];
        let mut damping = model.damping_times(&e);
        mass.solve(&mut damping);
        let mut gyroscopic = mul(&rotor.gyroscopic, &e);
        mass.solve(&mut gyroscopic);
        model.impact.damping = damping;
        model.impact.gyroscopic = gyroscopic;
        Ok(model)
    }

    /// The faults of the parameters added to the healthy model, with the
    /// casing centred at `casing_centre` (m).
    pub(super) fn add_faults(&mut self, casing_centre: [f64; 2]) {
        self.load.casing_centre = casing_centre;
        self.load.rub = self.params.rub.enabled.then(|| Rub::from(&self.params.rub));
        self.load.support = Looseness::from(&self.params.looseness);
    }

    /// External load at rotor angle `phi`, speed and acceleration, in the
    /// model's layout: weight and unbalance (half of each disc's on each of
    /// its two nodes).
    pub(crate) fn external_load<const N: usize>(&self, phi: f64, speed: f64, accel: f64) -> SVector<f64, N> {
        let mut f = self.weight();
        let (s, c) = libm::sincos(phi);
        let [ux, uy] = self.unbalance([c, s], speed, accel);
        for &i in &self.disc_nodes {
            f[i] += ux;
            f[i + 1] += uy;
        }
        f
    }

    /// The weight of the shaft, discs and pedestal in the model's layout, N.
    pub(crate) fn weight<const N: usize>(&self) -> SVector<f64, N> {
        let g = self.params.gravity;
        let shaft: [C; H] = core::array::from_fn(|i| C::new(0.0, g * self.rotor.weight_per_g[i]));
        pairs::assemble(&shaft, self.pedestal_weight())
    }

    /// The pedestal's weight, N (x, y).
    pub(crate) fn pedestal_weight(&self) -> [f64; 2] {
        [0.0, -self.pedestal.mass * self.params.gravity]
    }

    /// The unbalance force on each of the four disc nodes (half a disc's),
    /// N, with the unbalance along `direction` = (cos φ, sin φ) of the rotor
    /// angle φ, at the speed and acceleration.
    pub(crate) fn unbalance(&self, direction: [f64; 2], speed: f64, accel: f64) -> [f64; 2] {
        unbalance_force_along(0.5 * self.params.unbalance, direction, speed, accel)
    }

    /// `M_h⁻¹` as a Cholesky factorisation.
    pub(super) fn mass_inverse(&self) -> Result<Cholesky<H>, BuildError> {
        Cholesky::new(self.rotor.mass.data.0).ok_or(BuildError::SingularMass)
    }

    /// `C_h x = αM_h x + βK_h x`.
    pub(crate) fn damping_times(&self, x: &[f64; H]) -> [f64; H] {
        let [alpha, beta] = self.rayleigh;
        let (m, k) = (mul(&self.rotor.mass, x), mul(&self.rotor.stiffness, x));
        core::array::from_fn(|i| alpha * m[i] + beta * k[i])
    }

    /// The linear matrices of all `N` coordinates, assembled (for linear
    /// analyses and the reference stepper; `N = 2H + 2`).
    pub(crate) fn dense_dynamics<const N: usize>(&self) -> LinearDynamics<N> {
        const { assert!(N == 2 * H + 2, "a model of H pairs has 2H + 2 coordinates") };
        let r = self.rotor;
        let [alpha, beta] = self.rayleigh;
        let mut d = LinearDynamics {
            mass: SMatrix::zeros(),
            damping: SMatrix::zeros(),
            gyroscopic: SMatrix::zeros(),
            stiffness: SMatrix::zeros(),
        };
        for i in 0..H {
            for j in 0..H {
                let (pi, pj) = (2 * model_pair(i), 2 * model_pair(j));
                for c in 0..2 {
                    let (m, k) = (r.mass[(i, j)], r.stiffness[(i, j)]);
                    d.mass[(pi + c, pj + c)] = m;
                    d.stiffness[(pi + c, pj + c)] = k;
                    d.damping[(pi + c, pj + c)] = m * alpha + k * beta;
                }
                d.gyroscopic[(pi, pj + 1)] = r.gyroscopic[(i, j)];
                d.gyroscopic[(pi + 1, pj)] = -r.gyroscopic[(i, j)];
            }
        }
        let p = &self.pedestal;
        for c in 0..2 {
            d.mass[(PEDESTAL + c, PEDESTAL + c)] = p.mass;
            d.damping[(PEDESTAL + c, PEDESTAL + c)] = p.damping;
            d.stiffness[(PEDESTAL + c, PEDESTAL + c)] = p.stiffness[c];
        }
        d
    }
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
