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
/// Coordinate pairs of the full-order shaft: each node's `(x, y)` and
/// `(θy, −θx)` (the same DOF in the two planes through the axis).
pub const H_FULL: usize = N_SHAFT_DOF / 2;
/// The full-order simulator.
pub type FullSimulator = rotorbed_core::Simulator<N_FULL, H_FULL>;

/// The full-model DOF of each coordinate of the full-order simulator and
/// the sign it enters with, in the layout the simulator expects: pairs of
/// coordinates, one in each plane (`x` and `y` of a node, `θy` and `−θx`:
/// with `θy ≈ dx/dz` and `θx ≈ −dy/dz` these are the same DOF in the x–z
/// and the y–z plane), the nonlinear coordinates' pairs first (left
/// journal, right journal, node 19, pedestal), then every other shaft pair
/// in node order.
pub fn simulator_order() -> Vec<(usize, f64)> {
    use rotorbed_core::geometry::{PEDESTAL_X, PEDESTAL_Y};
    let translation = |n| [(shaft_dof(n, NodeDof::X), 1.0), (shaft_dof(n, NodeDof::Y), 1.0)];
    let mut order: Vec<(usize, f64)> = [1, 25, 19].into_iter().flat_map(translation).collect();
    order.extend([(PEDESTAL_X, 1.0), (PEDESTAL_Y, 1.0)]);
    for n in 1..=N_SHAFT_DOF / 4 {
        if ![1, 25, 19].contains(&n) {
            order.extend(translation(n));
        }
        order.extend([(shaft_dof(n, NodeDof::ThetaY), 1.0), (shaft_dof(n, NodeDof::ThetaX), -1.0)]);
    }
    order
}

impl FullShaft {
    /// The full-order model in the simulator's layout, as one plane's
    /// matrices (checked: the other plane's are the same, to 1e-12 of the
    /// largest entry).
    pub fn rotor_model(&self) -> Box<rotorbed_core::RotorModel<H_FULL>> {
        let order = simulator_order();
        let pos = |dof: usize| 2 * (order.iter().position(|&(d, _)| d == dof).expect("every DOF is placed") / 2);
        // The shaft's pairs: every pair but the pedestal's (pair 3).
        let pairs: Vec<[(usize, f64); 2]> =
            order.chunks(2).enumerate().filter(|(p, _)| *p != 3).map(|(_, c)| [c[0], c[1]]).collect();
        let mut model = Box::new(rotorbed_core::RotorModel {
            mass: nalgebra::SMatrix::zeros(),
            stiffness: nalgebra::SMatrix::zeros(),
            gyroscopic: nalgebra::SMatrix::zeros(),
            weight_per_g: nalgebra::SVector::zeros(),
            rayleigh_omega: self.rayleigh_omega(),
            disc1: [pos(shaft_dof(7, NodeDof::X)), pos(shaft_dof(8, NodeDof::X))],
            disc2: [pos(shaft_dof(18, NodeDof::X)), pos(shaft_dof(19, NodeDof::X))],
        });
        let scale = self.stiffness.amax().max(self.mass.amax()).max(self.gyroscopic.amax());
        let same = |a: f64, b: f64, what: &str| assert!((a - b).abs() <= 1e-12 * scale, "{what}: {a} vs {b}");
        for (p, [(xp, _), (yp, sp)]) in pairs.iter().copied().enumerate() {
            model.weight_per_g[p] = sp * self.weight_per_g[yp];
            same(self.weight_per_g[xp], 0.0, "horizontal weight");
            for (q, [(xq, _), (yq, sq)]) in pairs.iter().copied().enumerate() {
                for (m, full) in [(&mut model.mass, &self.mass), (&mut model.stiffness, &self.stiffness)] {
                    m[(p, q)] = full[(xp, xq)];
                    same(sp * sq * full[(yp, yq)], full[(xp, xq)], "isotropy");
                    same(full[(xp, yq)], 0.0, "planes uncoupled");
                }
                model.gyroscopic[(p, q)] = sq * self.gyroscopic[(xp, yq)];
                same(sp * self.gyroscopic[(yp, xq)], -model.gyroscopic[(p, q)], "gyroscopic isotropy");
                same(self.gyroscopic[(xp, xq)], 0.0, "gyroscopic coupling in one plane");
            }
        }
        model
    }
}

/// The full-order model of [`FullShaft::new`], built once (the simulator
/// keeps its model by reference).
pub fn rotor_model() -> &'static rotorbed_core::RotorModel<H_FULL> {
    static MODEL: std::sync::OnceLock<Box<rotorbed_core::RotorModel<H_FULL>>> = std::sync::OnceLock::new();
    MODEL.get_or_init(|| FullShaft::new().rotor_model())
}
