//! # rotorbed — the std harness
//!
//! The full-order model of the rotor, the Craig-Bampton reduction that
//! produces the core's committed matrices, the linear analyses that check
//! the reduction (natural frequencies, unbalance response, stability), the
//! signal processing and pictures, and the `rotorbed` command line.
//!
//! The modules depend on each other one way only, each on those above it:
//!
//! | layer | modules | uses |
//! |---|---|---|
//! | linear algebra | [`linear`] (eigenproblems, damped modes, forced response) | nothing of the crate |
//! | signals, pictures | [`signal`], [`plot`]; [`bands`] (frequency components) | nothing of the crate; `bands` uses `signal` |
//! | rotor file | [`rotor`] (the schema read and checked, the rotor drawn) | `plot` |
//! | model | [`full`] (the full-order shaft of a rotor file, its Rayleigh damping, the paper rotor's simulator layout) | `rotor`, `linear` |
//! | reduction | [`reduction`] (Craig-Bampton, the lift back to the full model), [`codegen`] | `full`, `linear` |
//! | analyses | [`core_model`] (any rotor file's model for the core's simulator), [`study`] (linear rotors, mode-count study), [`linear_model`] (any rotor file's linear model: films linearised at the static equilibrium, modes) | `reduction`, `full`, `rotor`, `linear` |
//! | command line | [`cli`] | all of the above |
//!
//! `tests/layers.rs` checks this order.
pub mod bands;
pub mod cli;
pub mod codegen;
pub mod core_model;
pub mod full;
pub mod linear;
pub mod linear_model;
pub mod plot;
pub mod reduction;
pub mod rotor;
pub mod signal;
pub mod study;
