//! Computes the core's reduced matrices from the full model and writes
//! `core/src/reduced/matrices.rs`; with `--study`, prints the mode-count
//! convergence study instead (Markdown).
//!
//! `cargo run --release -p rotorbed --bin rotorbed-reduce [-- --study | --modes N]`
//!
//! The number of fixed-interface modes is the core's committed `N_MODES`
//! unless `--modes N` (even) asks for another: the file written then
//! carries the new count, the one constant both the core and the harness
//! read.

use std::path::PathBuf;

use rotorbed::codegen::reduced_source;
use rotorbed::full::FullShaft;
use rotorbed::reduction::{Reduction, N_MODES};
use rotorbed::study;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let shaft = FullShaft::new();
    if args.iter().any(|a| a == "--study") {
        print!("{}", study::mode_count_study(&shaft));
        return;
    }
    let modes = match args.iter().position(|a| a == "--modes") {
        None => N_MODES,
        Some(i) => match args.get(i + 1).and_then(|v| v.parse::<usize>().ok()) {
            Some(m) if m % 2 == 0 && m <= 40 => m,
            _ => {
                eprintln!("rotorbed-reduce: --modes needs an even number of modes up to 40");
                std::process::exit(2);
            }
        },
    };
    let reduction = Reduction::new(&shaft, modes);
    let source = reduced_source(&reduction, shaft.rayleigh_omega());
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("core/src/reduced/matrices.rs");
    std::fs::write(&path, source).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    println!("wrote {} ({modes} modes, {} coordinates)", path.display(), reduction.len());
}
