//! Craig-Bampton reduction of the shaft (fixed-interface modes plus static
//! constraint modes).
//!
//! With the DOF split into boundary `b` (kept physical) and interior `i`,
//!
//! ```text
//!   u = T [u_b; η],   T = [[I, 0], [Ψ, Φ]],   Ψ = −K_ii⁻¹ K_ib,
//! ```
//!
//! where the columns of `Φ` are the lowest interior modes with the boundary
//! held (`K_ii φ = ω² M_ii φ`, mass-normalised). The reduced matrices are
//! `Tᵀ M T`, `Tᵀ K T`, `Tᵀ G T`, the elements' own damping `Tᵀ C_e T` and
//! the load `Tᵀ f`. The static modes make
//! the reduction exact for static loads at the boundary; the normal modes
//! carry the interior's dynamics up to the frequency of the last one kept.

use nalgebra::{DMatrix, DVector, SVector};
use rotorbed_core::geometry::{shaft_dof, DOF_PER_NODE, N_SHAFT_DOF, PEDESTAL_X, PEDESTAL_Y};
use rotorbed_core::reduced::{model_index, BOUNDARY, N_DOF, N_SHAFT, PEDESTAL};
use rotorbed_core::stepper::Kinematics;
use rotorbed_core::State;

use crate::full::{simulator_order, FullShaft, N_FULL};
use crate::linear::generalized_eigen;
use crate::rotor::{ReductionChoice, Rotor};

/// Fixed-interface modes of the core's reduction: the committed count, which
/// `rotorbed-reduce --modes N` changes (the choice is argued in
/// `docs/reduction.md`).
pub use rotorbed_core::reduced::N_MODES;

/// A reduced shaft: its transformation and matrices.
#[derive(Clone, Debug)]
pub struct Reduction {
    /// `T`, 100 × (12 + modes): full DOF from reduced coordinates.
    pub transform: DMatrix<f64>,
    /// Reduced mass.
    pub mass: DMatrix<f64>,
    /// Reduced stiffness.
    pub stiffness: DMatrix<f64>,
    /// Reduced gyroscopic matrix.
    pub gyroscopic: DMatrix<f64>,
    /// Reduced elements' own damping `TᵀC_eT`.
    pub element_damping: DMatrix<f64>,
    /// Reduced weight per unit gravity.
    pub weight_per_g: DVector<f64>,
    /// Natural frequencies of the kept fixed-interface modes, Hz.
    pub interface_frequencies_hz: Vec<f64>,
}

/// Full-model indices of the boundary DOF, in the reduced order.
pub fn boundary_dofs() -> Vec<usize> {
    BOUNDARY.iter().map(|&(node, dof)| shaft_dof(node, dof)).collect()
}

/// The lowest `modes` fixed-interface modes over the interior DOF `interior`
/// (full-model indices), mass-normalised, as x/y twins: the isotropic shaft's
/// bending planes decouple in `M` and `K`, so the modes are computed in the
/// x–z plane (DOF `x`, `θy`) and mirrored into the y–z plane by
/// `(x, θy) → (y, −θx)`, the symmetry of the element. Twins in this fixed
/// form make the reduced matrices reproducible (a degenerate eigenspace has
/// no preferred basis) and the modal coordinates readable.
fn interior_modes(shaft: &FullShaft, interior: &[usize], modes: usize) -> (Vec<f64>, DMatrix<f64>) {
    assert!(modes.is_multiple_of(2), "modes come in x/y pairs: ask for an even number");
    let x_plane: Vec<usize> = interior.iter().copied().filter(|d| matches!(d % DOF_PER_NODE, 0 | 3)).collect();
    let pick = |a: &DMatrix<f64>| DMatrix::from_fn(x_plane.len(), x_plane.len(), |r, c| a[(x_plane[r], x_plane[c])]);
    let (values, vectors) = generalized_eigen(&pick(&shaft.stiffness), &pick(&shaft.mass));
    assert!(modes / 2 <= values.len(), "at most {} interior mode pairs", values.len());
    let mut phi = DMatrix::zeros(interior.len(), modes);
    let mut freqs = Vec::with_capacity(modes);
    for k in 0..modes / 2 {
        for (r, &d) in x_plane.iter().enumerate() {
            let v = vectors[(r, k)];
            let twin = if d % DOF_PER_NODE == 0 { (d + 1, v) } else { (d - 1, -v) };
            phi[(interior.iter().position(|&x| x == d).unwrap(), 2 * k)] = v;
            phi[(interior.iter().position(|&x| x == twin.0).unwrap(), 2 * k + 1)] = twin.1;
        }
        let f = values[k].sqrt() / std::f64::consts::TAU;
        freqs.extend([f, f]);
    }
    (freqs, phi)
}

impl Reduction {
    /// Reduces the paper's `shaft` onto [`BOUNDARY`] plus `modes`
    /// fixed-interface modes (the core's reduction).
    pub fn new(shaft: &FullShaft, modes: usize) -> Self {
        assert_eq!(shaft.mass.nrows(), N_SHAFT_DOF, "the core's boundary is the paper rotor's");
        Self::with_boundary(shaft, &boundary_dofs(), modes)
    }

    /// Reduces the shaft of `rotor` (assembled as `shaft`) onto the x and y
    /// of its boundary nodes ([`Rotor::boundary_nodes`]) plus the modes its
    /// file asks for: a count, or every fixed-interface mode up to a
    /// frequency.
    pub fn of_rotor(shaft: &FullShaft, rotor: &Rotor) -> Self {
        let boundary: Vec<usize> = rotor.boundary_nodes().iter().flat_map(|&n| [4 * n, 4 * n + 1]).collect();
        let modes = match rotor.reduction {
            ReductionChoice::Modes(m) => m,
            ReductionChoice::MaxFrequency(hz) => {
                let interior: Vec<usize> = (0..shaft.mass.nrows()).filter(|d| !boundary.contains(d)).collect();
                // Every twin pair there is (the x–z plane has half the interior DOF).
                let (freqs, _) = interior_modes(shaft, &interior, interior.len() / 2 * 2);
                2 * freqs.chunks(2).take_while(|pair| pair[0] <= hz).count()
            }
        };
        Self::with_boundary(shaft, &boundary, modes)
    }

    /// Reduces `shaft` onto the shaft DOF `b` (kept physical, in this
    /// order) plus `modes` fixed-interface modes.
    pub fn with_boundary(shaft: &FullShaft, b: &[usize], modes: usize) -> Self {
        let n_dof = shaft.mass.nrows();
        let b = b.to_vec();
        let i: Vec<usize> = (0..n_dof).filter(|d| !b.contains(d)).collect();
        let pick =
            |a: &DMatrix<f64>, r: &[usize], c: &[usize]| DMatrix::from_fn(r.len(), c.len(), |x, y| a[(r[x], c[y])]);
        let k_ii = pick(&shaft.stiffness, &i, &i);
        let k_ib = pick(&shaft.stiffness, &i, &b);
        let psi = -k_ii.clone().lu().solve(&k_ib).expect("interior stiffness is regular with the boundary held");
        let (values, phi) = interior_modes(shaft, &i, modes);
        let n = b.len() + modes;
        let mut t = DMatrix::zeros(n_dof, n);
        for (c, &row) in b.iter().enumerate() {
            t[(row, c)] = 1.0;
        }
        for (r, &row) in i.iter().enumerate() {
            for c in 0..b.len() {
                t[(row, c)] = psi[(r, c)];
            }
            for m in 0..modes {
                t[(row, b.len() + m)] = phi[(r, m)];
            }
        }
        let project = |a: &DMatrix<f64>| t.transpose() * a * &t;
        let sym = |a: DMatrix<f64>| (&a + a.transpose()) * 0.5;
        let skew = |a: DMatrix<f64>| (&a - a.transpose()) * 0.5;
        Self {
            mass: sym(project(&shaft.mass)),
            stiffness: sym(project(&shaft.stiffness)),
            gyroscopic: skew(project(&shaft.gyroscopic)),
            element_damping: sym(project(&shaft.element_damping)),
            weight_per_g: t.transpose() * &shaft.weight_per_g,
            interface_frequencies_hz: values,
            transform: t,
        }
    }

    /// Number of reduced coordinates.
    pub fn len(&self) -> usize {
        self.mass.nrows()
    }

    /// Whether there are no coordinates (never, for this rotor).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Reduced stiffness with isotropic springs of `k` at both journals
    /// (reduced coordinates 0..4 are the journals' x, y).
    pub fn stiffness_on_supports(&self, k: f64) -> DMatrix<f64> {
        let mut s = self.stiffness.clone();
        for d in 0..4 {
            s[(d, d)] += k;
        }
        s
    }

    /// Full-model coordinates from reduced ones, `u = T q`, in the
    /// full-order simulator's layout (`full::simulator_order`), the
    /// pedestal as it is. Only for a reduction with the core's layout
    /// (12 boundary DOF and [`N_MODES`] modes).
    pub fn lift(&self, q: &SVector<f64, N_DOF>) -> SVector<f64, N_FULL> {
        assert_eq!(self.len(), N_SHAFT, "the core's layout has {N_SHAFT} shaft coordinates");
        let shaft = DVector::from_fn(N_SHAFT, |i, _| q[model_index(i)]);
        let u = &self.transform * shaft;
        let mut out = SVector::<f64, N_FULL>::zeros();
        for (r, &(dof, sign)) in simulator_order().iter().enumerate() {
            out[r] = match dof {
                PEDESTAL_X => q[PEDESTAL],
                PEDESTAL_Y => q[PEDESTAL + 1],
                d => sign * u[d],
            };
        }
        out
    }

    /// A state of the reduced core carried into the full-order simulator
    /// (ROSS's `revert_vector`): displacements, velocities and accelerations
    /// by [`Self::lift`], the rotor angle, speed, time and rub multiplier as
    /// they are. The journals, discs and pedestal are boundary coordinates,
    /// so every output starts identical and the full model continues on the
    /// reduced model's orbit; this lets the two be compared on one branch of
    /// motion where a faulted rotor has several.
    pub fn lift_state(&self, state: &State) -> State<N_FULL> {
        let k = &state.kinematics;
        State {
            kinematics: Kinematics {
                displacement: self.lift(&k.displacement),
                velocity: self.lift(&k.velocity),
                acceleration: self.lift(&k.acceleration),
            },
            rotor_angle: state.rotor_angle,
            speed: state.speed,
            time: state.time,
            multiplier: state.multiplier,
            contact_force: state.contact_force,
            drive_torque: state.drive_torque,
        }
    }
}
