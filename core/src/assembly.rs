//! Assembly of the shaft's global matrices from its elements.
//!
//! The assembly writes through a callback `add(row, col, value)`, so the same
//! code fills a fixed-size matrix in `no_std` code and a dynamic one in the
//! std harness: one assembly, any storage.

use crate::elements::{Material, ShaftElement};
use crate::geometry::{DOF_PER_NODE, ELEMENT_DIAMETER, ELEMENT_LENGTH, N_ELEMENTS};

/// Which global shaft matrix to assemble.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShaftMatrix {
    /// Mass `M` (translational + rotary inertia), kg and kg·m².
    Mass,
    /// Stiffness `K` (bending + shear), N/m, N, N·m.
    Stiffness,
    /// Gyroscopic `G` (multiplied by Ω in the equations of motion), kg·m².
    Gyroscopic,
}

/// The 24 shaft elements of Table 1 of the paper in order from node 1 to node 25.
pub fn shaft_elements() -> [ShaftElement; N_ELEMENTS] {
    core::array::from_fn(|e| ShaftElement::new(ELEMENT_LENGTH[e], ELEMENT_DIAMETER[e], Material::STEEL))
}

/// Adds `which` of every shaft element of Table 1 of the paper into the
/// global shaft matrix through `add(row, col, value)` ([`assemble`]).
pub fn assemble_shaft(which: ShaftMatrix, add: impl FnMut(usize, usize, f64)) {
    assemble(&shaft_elements(), which, add)
}

/// Adds `which` of every element of `elements` (element `e` between nodes
/// `e` and `e + 1`, 0-based) into the global shaft matrix through
/// `add(row, col, value)`; rows and columns are full-model DOF indices
/// (node `n` owns `4n..4n + 4`).
pub fn assemble(elements: &[ShaftElement], which: ShaftMatrix, mut add: impl FnMut(usize, usize, f64)) {
    for (e, element) in elements.iter().enumerate() {
        let local = match which {
            ShaftMatrix::Mass => element.mass(),
            ShaftMatrix::Stiffness => element.stiffness(),
            ShaftMatrix::Gyroscopic => element.gyroscopic(),
        };
        let first = e * DOF_PER_NODE;
        for i in 0..2 * DOF_PER_NODE {
            for j in 0..2 * DOF_PER_NODE {
                let v = local[(i, j)];
                if v != 0.0 {
                    add(first + i, first + j, v);
                }
            }
        }
    }
}

/// Nodal loads of the paper's shaft's own weight, N ([`weight`]).
pub fn shaft_weight(gravity: f64, add: impl FnMut(usize, f64)) {
    weight(&shaft_elements(), gravity, add)
}

/// Nodal loads of the weight of `elements`, N, consistent with the
/// elements' mass: `f = M · g_rigid` where `g_rigid` is a rigid translation
/// of `-g` in `y` (so the load includes the consistent end moments of each
/// element).
pub fn weight(elements: &[ShaftElement], gravity: f64, mut add: impl FnMut(usize, f64)) {
    let rigid_y = |dof: usize| if dof % DOF_PER_NODE == 1 { -gravity } else { 0.0 };
    assemble(elements, ShaftMatrix::Mass, |i, j, m| add(i, m * rigid_y(j)));
}
