//! # rotorbed-fmu
//!
//! One FMI shell over models, in the manner of the Modelica Reference FMUs:
//! a model is its equations ([`model::Model`]: variables, parameters, one
//! step, state bytes) and the shell is everything FMI, once for each
//! version: [`fmi2`] (FMI 2.0 Co-Simulation) and [`fmi3`] (FMI 3.0
//! Co-Simulation), each with its allowed-states table, over one
//! version-independent [`instance::Instance`]; [`description`] writes
//! `modelDescription.xml` and the documentation page from the model's
//! table. No physics here: [`rotorbed`] adapts the core's simulator,
//! [`drive`] the drive of the drive-train demonstration (`rotorbed-drive`).
//!
//! The shared libraries are the crates `fmu/fmi2` and `fmu/fmi3`
//! (`export_fmi2!(Rotorbed)`, `export_fmi3!(Rotorbed)`) and `fmu/drive-fmi2`
//! (`export_fmi2!(Drive)`), linked with an explicit export list and
//! packaged by `cargo xtask fmu`.
//!
//! No global state but the table of live handles: every instance owns its
//! model, so instances are independent and may live on different threads.

pub mod description;
pub mod drive;
pub mod ffi;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod model;
pub mod monitor;
#[cfg(feature = "package")]
pub mod package;
pub mod rotor_file;
pub mod rotorbed;
pub mod speed;
