//! `rotorbed-fuzz`: the reliability runs of docs/reliability.md, one
//! subcommand each. Exit code 0 when the run found nothing, 1 when it found
//! a panic, a NaN, a broken check or a crash, 3 on a hang (the watchdog).

use clap::{Args, Parser, Subcommand};
use rotorbed_fuzz::fmi::{self, Fmi};
use rotorbed_fuzz::{fmi2, fmi3};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(about = "Fuzzers and soak runs of rotorbed (docs/reliability.md)")]
struct Cli {
    #[command(subcommand)]
    run: Run,
}

/// A seed given, or one from the clock (printed, so the run can be replayed).
fn seed_or_clock(seed: Option<u64>) -> u64 {
    seed.unwrap_or_else(|| {
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(1, |d| d.as_nanos() as u64)
    })
}

/// The arguments of an FMI call-sequence run (defaults: the libraries and
/// model descriptions `cargo xtask fmu` and the repository have).
#[derive(Args)]
struct FmiRun {
    /// Number of sequences.
    #[arg(long, default_value_t = 100_000)]
    sequences: u64,
    /// Seed (default: from the clock).
    #[arg(long)]
    seed: Option<u64>,
    /// The FMU's shared library [default: target/fmu/link/linux64/rotorbed.so for FMI 2.0,
    /// target/fmu/link/x86_64-linux/rotorbed.so for FMI 3.0].
    #[arg(long)]
    library: Option<PathBuf>,
    /// Its model description [default: modelDescription/modelDescription.xml,
    /// modelDescription/fmi3/modelDescription.xml].
    #[arg(long)]
    model_description: Option<PathBuf>,
    /// The other FMI version's library, whose serialized FMU states are
    /// deserialized too (the two FMUs share one format); its model
    /// description is the other default or --other-model-description.
    #[arg(long)]
    other_library: Option<PathBuf>,
    /// The other library's model description.
    #[arg(long)]
    other_model_description: Option<PathBuf>,
    /// The FMU's resources folder, passed to the instantiations (the FMU
    /// of a rotor file reads its rotor there).
    #[arg(long)]
    resources: Option<PathBuf>,
    /// The other library's resources folder.
    #[arg(long)]
    other_resources: Option<PathBuf>,
    /// Replay the `seed case` lines of this file instead (with the same
    /// --other-library as the run they came from, the same sequences).
    #[arg(long)]
    replay: Option<PathBuf>,
    /// Fail on logging findings and leniency too (not only on crashes,
    /// hangs, panics, illegal statuses, NaN outputs, wrong out-arguments and
    /// state-bytes findings).
    #[arg(long)]
    strict: bool,
    /// Print each sequence's calls and statuses to stderr.
    #[arg(long)]
    trace: bool,
}

const FMI2: (&str, &str) = ("target/fmu/link/linux64/rotorbed.so", "modelDescription/modelDescription.xml");
const FMI3: (&str, &str) = ("target/fmu/link/x86_64-linux/rotorbed.so", "modelDescription/fmi3/modelDescription.xml");

/// A library and its model description: given, or the version's defaults.
fn paths(library: &Option<PathBuf>, md: &Option<PathBuf>, default: (&str, &str)) -> (PathBuf, PathBuf) {
    (library.clone().unwrap_or(default.0.into()), md.clone().unwrap_or(default.1.into()))
}

/// Loads the FMU of version `V` (and the other version `W`'s states for
/// the pool when asked for), runs or replays, prints the report; whether it
/// is clean (a run that cannot start is not).
fn fmi_run<V: Fmi, W: Fmi>(args: &FmiRun, defaults: ((&str, &str), (&str, &str))) -> bool {
    let name = if V::VERSION == 2 { "fmi2" } else { "fmi3" };
    let run = || -> Result<bool, String> {
        let (lib, md) = paths(&args.library, &args.model_description, defaults.0);
        let mut fmu = V::load(&lib, &md, args.resources.as_deref())?;
        println!(
            "{name}: {} of the functions the fuzzer calls exported by {}",
            fmu.common().exported.len(),
            lib.display()
        );
        let mut pool = fmi::harvest(&fmu)?;
        if let Some(other) = &args.other_library {
            let (olib, omd) = paths(&Some(other.clone()), &args.other_model_description, defaults.1);
            pool.extend(fmi::harvest(&W::load(&olib, &omd, args.other_resources.as_deref())?)?);
        }
        println!("{name}: a pool of {} serialized states (of this library and of the other version's)", pool.len());
        fmu.common_mut().pool = pool;
        let report = match &args.replay {
            Some(path) => {
                println!("{name} --replay {}", path.display());
                let text = std::fs::read_to_string(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
                fmi::replay(&fmu, &text, args.trace)
            }
            None => {
                let seed = seed_or_clock(args.seed);
                println!("{name} --seed {seed} --sequences {}", args.sequences);
                fmi::run(&fmu, seed, args.sequences, args.trace)
            }
        };
        report.print();
        Ok(report.clean(args.strict))
    };
    run().unwrap_or_else(|e| {
        eprintln!("rotorbed-fuzz {name}: {e}");
        false
    })
}

#[derive(Subcommand)]
enum Run {
    /// `State::from_bytes` on random and mutated blobs, each accepted state stepped.
    StateBytes {
        /// Number of blobs.
        #[arg(long, default_value_t = 100_000)]
        blobs: u64,
        /// Seed (default: from the clock).
        #[arg(long)]
        seed: Option<u64>,
    },
    /// Random parameter sets over their declared ranges, each built one run through a random speed program.
    Params {
        /// Number of parameter sets.
        #[arg(long, default_value_t = 10_000)]
        sets: u64,
        /// Seed (default: from the clock).
        #[arg(long)]
        seed: Option<u64>,
    },
    /// Random rotor files, valid and broken in one known way each, through the parser, the linear models and the summary.
    RotorFiles {
        /// Number of files.
        #[arg(long, default_value_t = 10_000)]
        files: u64,
        /// Seed (default: from the clock).
        #[arg(long)]
        seed: Option<u64>,
        /// Start at file K: file K of a seed is the same whatever the count
        /// (`--skip K --files 1` replays it alone).
        #[arg(long, default_value_t = 0)]
        skip: u64,
        /// Worker threads [default: the machine's cores].
        #[arg(long)]
        threads: Option<usize>,
        /// Print each file before it is checked.
        #[arg(long)]
        show: bool,
    },
    /// Internal steps at constant speed with both faults, both casing models, with the energy balance.
    Soak {
        /// Internal steps per casing model.
        #[arg(long, default_value_t = 10_000_000)]
        steps: u64,
        /// Speed, rpm.
        #[arg(long, default_value_t = 10000.0)]
        rpm: f64,
        /// Relative tolerance of the energy balance (of the work throughput).
        #[arg(long, default_value_t = 1e-6)]
        tolerance: f64,
    },
    /// Random FMI 2.0 call sequences against the FMU's shared library, or a replay of regression cases.
    Fmi2(FmiRun),
    /// Random FMI 3.0 call sequences against the FMU's shared library, or a replay of regression cases.
    Fmi3(FmiRun),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let start = std::time::Instant::now();
    let clean = match cli.run {
        Run::StateBytes { blobs, seed } => {
            let seed = seed_or_clock(seed);
            println!("state-bytes --seed {seed} --blobs {blobs}");
            let report = rotorbed_fuzz::state_bytes::run(seed, blobs);
            report.print();
            report.clean()
        }
        Run::Params { sets, seed } => {
            let seed = seed_or_clock(seed);
            println!("params --seed {seed} --sets {sets}");
            let report = rotorbed_fuzz::parameter_space::run(seed, sets);
            report.print();
            report.clean()
        }
        Run::RotorFiles { files, seed, skip, threads, show } => {
            let seed = seed_or_clock(seed);
            let threads = threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
            println!("rotor-files --seed {seed} --files {files} --skip {skip} ({threads} threads)");
            let report = rotorbed_fuzz::rotor_files::run(seed, files, skip, threads, show);
            report.print();
            report.clean()
        }
        Run::Soak { steps, rpm, tolerance } => {
            println!("soak --steps {steps} --rpm {rpm} --tolerance {tolerance}");
            let mut all = true;
            for casing in [rotorbed_fuzz::soak::Casing::Compliant, rotorbed_fuzz::soak::Casing::Rigid] {
                let report = rotorbed_fuzz::soak::run(casing, rpm, steps);
                report.print();
                let holds = report.holds(tolerance);
                println!(
                    "  E(t) <= E(0) + W(t) to {tolerance:e} of the throughput: {}",
                    if holds { "holds" } else { "BROKEN" }
                );
                all &= holds;
            }
            all
        }
        Run::Fmi2(args) => fmi_run::<fmi2::Fmu, fmi3::Fmu>(&args, (FMI2, FMI3)),
        Run::Fmi3(args) => fmi_run::<fmi3::Fmu, fmi2::Fmu>(&args, (FMI3, FMI2)),
    };
    println!("wall time {:.1} s", start.elapsed().as_secs_f64());
    if clean {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
