//! The full-order shaft: all 25 nodes (100 DOF) assembled from the same
//! elements the core uses, as dynamic-size matrices; its Rayleigh damping
//! (paper eqs. (8)–(9)); and the full-order model in the simulator's layout.

use nalgebra::{DMatrix, DVector};
use rotorbed_core::params::Parameters;
use rotorbed_core::reduced::rayleigh_coefficients;

use crate::linear::{distinct, natural_frequencies_hz};
use rotorbed_core::assembly::{assemble_shaft, shaft_weight, ShaftMatrix};
use rotorbed_core::geometry::{shaft_dof, NodeDof, N_SHAFT_DOF};

/// Mass, stiffness and gyroscopic matrices of the free shaft, and its
/// weight per unit gravity.
#[derive(Clone, Debug)]
pub struct FullShaft {
    /// `M`, 100 × 100.
    pub mass: DMatrix<f64>,
    /// `K`, 100 × 100 (free-free: singular).
    pub stiffness: DMatrix<f64>,
    /// `G`, 100 × 100, skew-symmetric.
    pub gyroscopic: DMatrix<f64>,
    /// Consistent nodal load of the shaft's weight for g = 1 m/s² (in −y).
    pub weight_per_g: DVector<f64>,
}

fn assembled(which: ShaftMatrix) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(N_SHAFT_DOF, N_SHAFT_DOF);
    assemble_shaft(which, |i, j, v| m[(i, j)] += v);
    m
}

impl FullShaft {
    /// Assembles the shaft of Table 1 of the paper (docs/model.md).
    pub fn new() -> Self {
        let mut weight_per_g = DVector::zeros(N_SHAFT_DOF);
        shaft_weight(1.0, |i, v| weight_per_g[i] += v);
        Self {
            mass: assembled(ShaftMatrix::Mass),
            stiffness: assembled(ShaftMatrix::Stiffness),
            gyroscopic: assembled(ShaftMatrix::Gyroscopic),
            weight_per_g,
        }
    }

    /// Stiffness with isotropic linear springs of `k` N/m in x and y at
    /// nodes 1 and 25 (the linear supports of the validation cases).
    pub fn stiffness_on_supports(&self, k: f64) -> DMatrix<f64> {
        let mut s = self.stiffness.clone();
        for node in [1, 25] {
            for dof in [NodeDof::X, NodeDof::Y] {
                let i = shaft_dof(node, dof);
                s[(i, i)] += k;
            }
        }
        s
    }
}

impl FullShaft {
    /// First two bending frequencies of the shaft on 1e9 N/m supports at
    /// rest, rad/s: the reference frequencies of the Rayleigh damping
    /// (docs/model.md, Damping).
    pub fn rayleigh_omega(&self) -> [f64; 2] {
        let f = distinct(&natural_frequencies_hz(&self.mass, &self.stiffness_on_supports(1e9)), 1e-6);
        [f[0] * std::f64::consts::TAU, f[1] * std::f64::consts::TAU]
    }

    /// Rayleigh `(α, β)` of the shaft's damping `C = α M + β K` (paper
    /// eq. (9)) for the damping ratios `rayleigh_xi1`, `rayleigh_xi2` of
    /// `p` at [`Self::rayleigh_omega`].
    pub fn rayleigh(&self, p: &Parameters) -> (f64, f64) {
        let [w1, w2] = self.rayleigh_omega();
        rayleigh_coefficients(p.rayleigh_xi1, p.rayleigh_xi2, w1, w2)
    }
}

impl Default for FullShaft {
    fn default() -> Self {
        Self::new()
    }
}

/// Coordinates of the full-order simulator: shaft (100) + pedestal (2).
pub const N_FULL: usize = rotorbed_core::geometry::N_FULL_DOF;

/// The full-model DOF (see [`rotorbed_core::geometry`]) of each coordinate of
/// the full-order simulator, in the layout the simulator expects: the eight
/// nonlinear coordinates first (left journal, right journal, node 19,
/// pedestal; x then y), then every other shaft DOF in node order.
pub fn simulator_order() -> Vec<usize> {
    use rotorbed_core::geometry::{PEDESTAL_X, PEDESTAL_Y};
    let first = [
        shaft_dof(1, NodeDof::X),
        shaft_dof(1, NodeDof::Y),
        shaft_dof(25, NodeDof::X),
        shaft_dof(25, NodeDof::Y),
        shaft_dof(19, NodeDof::X),
        shaft_dof(19, NodeDof::Y),
        PEDESTAL_X,
        PEDESTAL_Y,
    ];
    first.iter().copied().chain((0..N_SHAFT_DOF).filter(|d| !first.contains(d))).collect()
}

impl FullShaft {
    /// The full-order model in the simulator's layout (boxed: its three
    /// 102 × 102 matrices are 250 kB).
    pub fn rotor_model(&self) -> Box<rotorbed_core::RotorModel<N_FULL>> {
        let order = simulator_order();
        let pos = |dof: usize| order.iter().position(|&d| d == dof).expect("every DOF is placed");
        let mut model = Box::new(rotorbed_core::RotorModel {
            mass: nalgebra::SMatrix::zeros(),
            stiffness: nalgebra::SMatrix::zeros(),
            gyroscopic: nalgebra::SMatrix::zeros(),
            weight_per_g: nalgebra::SVector::zeros(),
            rayleigh_omega: self.rayleigh_omega(),
            disc1: [pos(shaft_dof(7, NodeDof::X)), pos(shaft_dof(8, NodeDof::X))],
            disc2: [pos(shaft_dof(18, NodeDof::X)), pos(shaft_dof(19, NodeDof::X))],
        });
        for (r, &i) in order.iter().enumerate() {
            if i >= N_SHAFT_DOF {
                continue;
            }
            model.weight_per_g[r] = self.weight_per_g[i];
            for (c, &j) in order.iter().enumerate() {
                if j < N_SHAFT_DOF {
                    model.mass[(r, c)] = self.mass[(i, j)];
                    model.stiffness[(r, c)] = self.stiffness[(i, j)];
                    model.gyroscopic[(r, c)] = self.gyroscopic[(i, j)];
                }
            }
        }
        model
    }
}
