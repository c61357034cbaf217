//! # rotorbed-fuzz
//!
//! Reliability runs of rotorbed (results and commands in docs/reliability.md):
//!
//! * [`state_bytes`]: `State::from_bytes` on random and mutated blobs;
//! * [`parameter_space`]: random parameter sets and speed programs;
//! * [`rotor_files`]: random rotor files, valid and broken, through the
//!   parser and the linear models;
//! * [`soak`]: a long run at 10000 rpm with both faults and its energy balance;
//! * [`fmi2`], [`fmi3`]: random FMI 2.0 and FMI 3.0 call sequences against
//!   the built FMUs' shared libraries, checked against each standard's state
//!   machine, over the driver and checks they share ([`fmi`]).
//!
//! Every run is seeded: the seed is printed, and the same seed and count give
//! the same cases. A [`watchdog::Watchdog`] turns a case that does not finish
//! into a reported hang (exit code 3) instead of a stuck process.

pub mod cases;
pub mod fmi;
pub mod fmi2;
pub mod fmi3;
pub mod parameter_space;
pub mod rotor_files;
pub mod soak;
pub mod state_bytes;
pub mod watchdog;
