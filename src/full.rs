//! The full-order shaft of a rotor file: every node (4 DOF each; the
//! paper's 25 nodes are 100) assembled from the same elements the core
//! uses, as dynamic-size matrices; its Rayleigh damping (paper eqs.
//! (8)–(9)); and the paper rotor's full-order model in the simulator's
//! layout.

use nalgebra::{DMatrix, DVector};
use rotorbed_core::params::Parameters;
use rotorbed_core::reduced::rayleigh_coefficients;

use crate::linear::natural_frequencies_hz;
use crate::rotor::{Damping, Rotor};
use rotorbed_core::assembly::{assemble, weight, ShaftMatrix};
use rotorbed_core::geometry::{shaft_dof, NodeDof, N_SHAFT_DOF};

/// Mass, stiffness and gyroscopic matrices of the free shaft with its
/// discs, its weight per unit gravity, and where its bearings stand.
#[derive(Clone, Debug)]
pub struct FullShaft {
    /// `M`, 4 × nodes square (100 × 100 for the paper's rotor).
    pub mass: DMatrix<f64>,
    /// `K` (free-free: singular).
    pub stiffness: DMatrix<f64>,
    /// `G`, skew-symmetric.
    pub gyroscopic: DMatrix<f64>,
    /// The elements' own damping `C_e = Σ (α_e M_e + β_e K_e)`, N·s/m, on
    /// top of the rotor's Rayleigh pair (zero where no element has any).
    pub element_damping: DMatrix<f64>,
    /// Consistent nodal load of the weight for g = 1 m/s² (in −y).
    pub weight_per_g: DVector<f64>,
    /// The bearings' nodes (0-based): where the reference supports of the
    /// Rayleigh damping and of the linear validation cases stand.
    pub support_nodes: Vec<usize>,
    /// Stiffness of the Rayleigh reference supports, N/m.
    pub rayleigh_support_stiffness: f64,
}

impl FullShaft {
    /// Assembles the shaft of Table 1 of the paper (`rotors/paper.toml`;
    /// docs/model.md).
    pub fn new() -> Self {
        Self::of(&Rotor::paper())
    }

    /// Assembles the shaft elements and rigid discs of `rotor`.
    pub fn of(rotor: &Rotor) -> Self {
        let elements = rotor.shaft_elements();
        let layers = rotor.layer_elements();
        let n = 4 * rotor.n_nodes();
        // Each layer adds its matrices to its element's, at its nodes.
        let assembled = |which: ShaftMatrix| {
            let mut m = DMatrix::zeros(n, n);
            assemble(&elements, which, |i, j, v| m[(i, j)] += v);
            for (e, layer) in &layers {
                assemble(std::slice::from_ref(layer), which, |i, j, v| m[(4 * e + i, 4 * e + j)] += v);
            }
            m
        };
        let (mut mass, mut gyroscopic) = (assembled(ShaftMatrix::Mass), assembled(ShaftMatrix::Gyroscopic));
        let mut weight_per_g = DVector::zeros(n);
        weight(&elements, 1.0, |i, v| weight_per_g[i] += v);
        for (e, layer) in &layers {
            weight(std::slice::from_ref(layer), 1.0, |i, v| weight_per_g[4 * e + i] += v);
        }
        for disc in &rotor.discs {
            let first = 4 * disc.node;
            let (dm, dg) = (disc.element.mass(), disc.element.gyroscopic());
            for i in 0..4 {
                for j in 0..4 {
                    mass[(first + i, first + j)] += dm[(i, j)];
                    gyroscopic[(first + i, first + j)] += dg[(i, j)];
                }
            }
            weight_per_g[first + 1] -= disc.element.mass;
        }
        // Each element's (and layer's) own pair on its own matrices.
        let mut element_damping = DMatrix::zeros(n, n);
        for (e, element, pair) in rotor.damped_layers() {
            for (which, c) in [(ShaftMatrix::Mass, pair[0]), (ShaftMatrix::Stiffness, pair[1])] {
                if c != 0.0 {
                    let at = |i| 4 * e + i;
                    assemble(std::slice::from_ref(&element), which, |i, j, v| element_damping[(at(i), at(j))] += c * v);
                }
            }
        }
        let rayleigh_support_stiffness = match rotor.damping {
            Damping::Rayleigh { support_stiffness, .. } => support_stiffness,
            Damping::Coefficients { .. } => 1e9,
        };
        Self {
            mass,
            stiffness: assembled(ShaftMatrix::Stiffness),
            gyroscopic,
            element_damping,
            weight_per_g,
            support_nodes: rotor.bearings.iter().map(|b| b.node).collect(),
            rayleigh_support_stiffness,
        }
    }

    /// Stiffness with isotropic linear springs of `k` N/m in x and y at
    /// the bearings' nodes (nodes 1 and 25 of the paper's rotor: the linear
    /// supports of the validation cases).
    pub fn stiffness_on_supports(&self, k: f64) -> DMatrix<f64> {
        let mut s = self.stiffness.clone();
        for &node in &self.support_nodes {
            for dof in [0, 1] {
                let i = 4 * node + dof;
                s[(i, i)] += k;
            }
        }
        s
    }
}

impl FullShaft {
    /// First two bending frequencies of the shaft on its Rayleigh reference
    /// supports (1e9 N/m for the paper's rotor) at rest, rad/s: the
    /// reference frequencies of the Rayleigh damping (docs/model.md, Damping).
    pub fn rayleigh_omega(&self) -> [f64; 2] {
        let k = self.stiffness_on_supports(self.rayleigh_support_stiffness);
        // The shaft on isotropic supports is isotropic: its frequencies come
        // in x/y twins, equal but for rounding, and the rounding of a low
        // mode grows with the spread of the rotor's stiffnesses and masses
        // (a few 1e-6 of a 0.5 Hz mode of a long shaft with a heavy disc):
        // the first two bending frequencies are the first of each of the
        // first two twins, whatever their rounding.
        let f = natural_frequencies_hz(&self.mass, &k);
        [f[0] * std::f64::consts::TAU, f[2] * std::f64::consts::TAU]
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
            element_damping: nalgebra::SMatrix::zeros(),
            weight_per_g: nalgebra::SVector::zeros(),
            rayleigh_omega: self.rayleigh_omega(),
            polar_inertia: rotorbed_core::forces::drive_torque::SHAFT_POLAR_INERTIA,
            disc1: [pos(shaft_dof(7, NodeDof::X)), pos(shaft_dof(8, NodeDof::X))],
            disc2: [pos(shaft_dof(18, NodeDof::X)), pos(shaft_dof(19, NodeDof::X))],
        });
        let scale = self.stiffness.amax().max(self.mass.amax()).max(self.gyroscopic.amax());
        let same = |a: f64, b: f64, what: &str| assert!((a - b).abs() <= 1e-12 * scale, "{what}: {a} vs {b}");
        for (p, [(xp, _), (yp, sp)]) in pairs.iter().copied().enumerate() {
            model.weight_per_g[p] = sp * self.weight_per_g[yp];
            same(self.weight_per_g[xp], 0.0, "horizontal weight");
            for (q, [(xq, _), (yq, sq)]) in pairs.iter().copied().enumerate() {
                let matrices = [
                    (&mut model.mass, &self.mass),
                    (&mut model.stiffness, &self.stiffness),
                    (&mut model.element_damping, &self.element_damping),
                ];
                for (m, full) in matrices {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The shaft of a random rotor file (rotorbed-fuzz rotor-files, seed 1,
    /// file 121): a long aluminium shaft with an 85 kg disc, whose first
    /// x/y twins at 0.49 Hz differ by 1.4e-6 in rounding.
    const TWINS_SPLIT: &str = r#"
[rotor]
name = "twins"
first_node = 0

[[material]]
name = "aluminium"
density = 2.7626878308273454e3
youngs_modulus = 70243276288.62286
poisson_ratio = 0.33

[[shaft]]
count = 3
length = 0.014750146842866171
outer_diameter = 0.013164580314442897
material = "aluminium"

[[shaft]]
count = 8
length = 0.21357098744029776
outer_diameter = 1.3238689904632303e-2
material = "aluminium"

[[shaft]]
count = 3
length = 0.04033667761589086
outer_diameter = 0.013052427604174613
inner_diameter = 0.009362628540010314
material = "aluminium"

[[shaft]]
count = 4
length = 0.06051683296997164
outer_diameter = 1.2740787543254155e-2
inner_diameter = 0.010123496847123308
material = "aluminium"

[[shaft]]
count = 4
length = 0.10149230270290838
outer_diameter = 0.03317833889721766
material = "aluminium"

[[shaft]]
count = 2
length = 0.26107416325322125
outer_diameter = 2.85881273000465e-2
inner_diameter = 3.353243130778293e-3
material = "aluminium"

[[disc]]
node = 8
mass = 84.6911468615897
polar_inertia = 0.06650408341768937
diametral_inertia = 9.46509637137293e-2

[[bearing]]
node = 11
type = "linear"
kxx = 1e6
kyy = 1e6

[[bearing]]
node = 16
type = "linear"
kxx = 1e6
kyy = 1e6

[[bearing]]
node = 24
type = "linear"
kxx = 1e6
kyy = 1e6
"#;

    /// The Rayleigh reference frequencies are the first two bending modes,
    /// not a mode and its own twin split by rounding (which gave ω₁ ≈ ω₂,
    /// α and β of 1e5 times their size, and damped modes that nalgebra's
    /// Schur iteration never converged on).
    #[test]
    fn the_rayleigh_frequencies_are_two_modes_not_one_modes_twins() {
        let shaft = FullShaft::of(&Rotor::from_toml(TWINS_SPLIT, "twins.toml").unwrap());
        let k = shaft.stiffness_on_supports(shaft.rayleigh_support_stiffness);
        let f = natural_frequencies_hz(&shaft.mass, &k);
        assert!((f[1] - f[0]).abs() > 1e-6 * f[0], "the fixture's twins must be split by more than 1e-6: {f:?}");
        let [w1, w2] = shaft.rayleigh_omega();
        assert_eq!(w1, f[0] * std::f64::consts::TAU);
        assert!(w2 > 10.0 * w1, "{w1} and {w2} rad/s: the second is the first's twin");
    }
}
