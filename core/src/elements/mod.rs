//! Finite elements of the rotor.
//!
//! * [`ShaftElement`]: the Timoshenko element of a circular shaft section,
//!   solid or hollow, uniform or tapered (diameters linear along the
//!   element).
//! * [`DiscElement`]: a rigid disc lumped at one node (mass, polar and
//!   diametral inertia), for rotor descriptions with thin rigid discs.
//!
//! The rotor of the paper does not lump its discs: they are thick solid
//! shaft elements (elements 7 and 18, 60 mm diameter, 20 mm long), so
//! [`ShaftElement::new`] alone builds it, with the same matrices, bit for
//! bit, as before hollow and tapered sections were added.
mod disc;
mod shaft;

pub use disc::DiscElement;
pub use shaft::{Material, ShaftElement};
