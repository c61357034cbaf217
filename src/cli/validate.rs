//! `rotorbed validate`: the reduced core against the full-order model, on
//! the targets of docs/validation.md; prints a table and fails when a
//! target is missed.

use std::path::PathBuf;

use rayon::prelude::*;
use rotorbed_core::params::{Parameters, RIGID_CASING_TOLERANCE, RPM};

use super::{load_parameters, AnySimulator, CliError, Faults, ModelKind};
use crate::full::FullShaft;
use crate::reduction::{Reduction, N_MODES};
use crate::signal::{
    classify, orbit_size, order_peaks, period_count, poincare, Motion, MAX_PERIOD, PERIOD_TOLERANCE, RETURN_TOLERANCE,
};
use crate::study::{self, LinearRotor};

/// Options of `rotorbed validate`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Settling time before each steady-state record, s. With both faults the
    /// reduced core first settles twice this from rest; the reduced and full
    /// runs at h and h/2 then continue from that one state and settle this
    /// long again (a rubbing rotor can have several steady motions).
    #[arg(long, default_value_t = 2.0)]
    pub settle: f64,
    /// Length of each steady-state record, s (3.2 kHz sampling).
    #[arg(long, default_value_t = 2.0)]
    pub record: f64,
    /// Parameter file (TOML) over the defaults. A finite `rub.tolerance`
    /// makes the casing rigid.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// The casing: `compliant` (`rub.tolerance = inf`, the default) or
    /// `rigid` (`rub.tolerance = 1e-6`), over the parameter file. The rigid
    /// casing's grazing motion at 4500 rpm is chaotic and is checked with
    /// the targets for such a motion (docs/validation.md).
    #[arg(long, value_enum)]
    pub casing: Option<Casing>,
    /// Rotor file (TOML, docs/rotor-file.md): validate that rotor's
    /// reduction on the targets that hold for any rotor (docs/validation.md).
    #[arg(long, value_name = "FILE.toml")]
    pub rotor: Option<PathBuf>,
    /// With `--rotor`: the speeds of its faults-off runs and linearised
    /// modes, rpm.
    #[arg(long, value_delimiter = ',', default_values_t = [1000.0, 3000.0, 5000.0])]
    pub speeds_rpm: Vec<f64>,
}

/// The casing of the rub.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Casing {
    /// A spring of stiffness k_r (`rub.tolerance = inf`, the penalty law).
    Compliant,
    /// Rigid: penetration below `rub.tolerance` = 1e-6 m, plastic impacts.
    Rigid,
}

impl Casing {
    /// Sets `rub.tolerance` accordingly.
    pub fn apply(self, p: &mut Parameters) {
        p.rub.tolerance = match self {
            Casing::Compliant => f64::INFINITY,
            Casing::Rigid => RIGID_CASING_TOLERANCE,
        };
    }

    /// The casing that `p` describes: rigid for a finite `rub.tolerance`.
    pub fn of(p: &Parameters) -> Self {
        if p.rub.tolerance.is_finite() {
            Casing::Rigid
        } else {
            Casing::Compliant
        }
    }
}

/// The faulted cases and the kind of targets each gets.
///
/// A periodic motion is compared in detail (½X, 1X, 2X within 5 %, equal
/// Poincaré period counts, 1X within 0.5 % on halving h). A chaotic one
/// (the rigid casing's grazing orbit at 4500 rpm, whose state is chosen by
/// rounding) only in what such a motion keeps: 1X within 5 % and the same
/// classification ([`classify`]: the same period, or both non-periodic),
/// between the models and on halving h.
pub fn faulted_cases(casing: Casing) -> [(f64, Targets); 3] {
    let at_4500 = match casing {
        Casing::Compliant => Targets::Periodic,
        Casing::Rigid => Targets::Chaotic,
    };
    [(3000.0, Targets::Periodic), (4500.0, at_4500), (8000.0, Targets::Periodic)]
}

/// Which targets a faulted case is held to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Targets {
    /// A periodic motion: peaks, period count, step halving to 0.5 %.
    Periodic,
    /// A chaotic motion: 1X to 5 % and the classification.
    Chaotic,
}

/// One checked figure.
#[derive(Clone, Debug)]
pub struct Check {
    /// Which target.
    pub target: &'static str,
    /// The case within it.
    pub case: String,
    /// Reduced model's figure.
    pub reduced: f64,
    /// Full model's figure.
    pub full: f64,
    /// The difference as the target measures it.
    pub error: f64,
    /// The limit of `error`.
    pub limit: f64,
}

impl Check {
    /// Whether the target is met.
    pub fn passed(&self) -> bool {
        self.error <= self.limit
    }
}

/// Sampling rate of the records, Hz (the paper's).
const SAMPLE_RATE: f64 = 3200.0;

/// A steady-state record at one constant speed.
pub struct Record {
    /// ½X, 1X, 2X amplitudes of disc 2's x, m.
    pub disc2_peaks: [f64; 3],
    /// 1X amplitudes of disc 2 x, y and node 25 x, y, m.
    pub one_x: [f64; 4],
    /// Poincaré period count at disc 2 (distinct points).
    pub period: usize,
    /// Disc 2's motion classified by its once-per-revolution samples.
    pub motion: Motion,
}

/// Runs `kind` at `rpm` from its static equilibrium: settle, then record.
pub fn record(kind: ModelKind, mut p: Parameters, rpm: f64, settle: f64, length: f64) -> Result<Record, CliError> {
    p.initial_speed = rpm * RPM;
    let mut sim = AnySimulator::new(kind, p)?;
    record_from(&mut sim, rpm, settle, length)
}

/// The reduced core at `rpm` after settling `settle` s from its static
/// equilibrium: the common start of the faulted comparisons.
pub fn settled_state(mut p: Parameters, rpm: f64, settle: f64) -> Result<rotorbed_core::State, CliError> {
    p.initial_speed = rpm * RPM;
    let mut sim = rotorbed_core::Simulator::new(p).map_err(|e| e.to_string())?;
    sim.step(settle, p.initial_speed).map_err(|e| e.to_string())?;
    Ok(sim.state())
}

/// Runs `sim` on at constant `rpm`: settle, then record.
pub fn record_from(sim: &mut AnySimulator, rpm: f64, settle: f64, length: f64) -> Result<Record, CliError> {
    let speed = rpm * RPM;
    if settle > 0.0 {
        sim.step(settle, speed)?;
    }
    let n = (length * SAMPLE_RATE).round() as usize;
    let mut ch: [Vec<f64>; 5] = Default::default();
    for _ in 0..n {
        sim.step(1.0 / SAMPLE_RATE, speed)?;
        let o = sim.outputs();
        for (c, v) in ch.iter_mut().zip([o.disc2_x, o.disc2_y, o.journal_right_x, o.journal_right_y, o.rotor_angle]) {
            c.push(v);
        }
    }
    let one_x = |c: &[f64]| order_peaks(c, SAMPLE_RATE, rpm)[1];
    let points = poincare(&ch[4], &ch[0], &ch[1]);
    let size = orbit_size(&ch[0], &ch[1]);
    let disc2_peaks = order_peaks(&ch[0], SAMPLE_RATE, rpm);
    Ok(Record {
        disc2_peaks,
        one_x: [disc2_peaks[1], one_x(&ch[1]), one_x(&ch[2]), one_x(&ch[3])],
        period: period_count(&points, size, PERIOD_TOLERANCE),
        motion: classify(&points, size, RETURN_TOLERANCE, MAX_PERIOD),
    })
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// Every check of the validation.
pub fn checks(args: &Args) -> Result<Vec<Check>, CliError> {
    if !(args.settle >= 0.0 && args.record > 0.0 && args.settle.is_finite() && args.record.is_finite()) {
        return Err("--settle must be ≥ 0 and --record > 0 seconds".into());
    }
    let mut base = load_parameters(args.params.as_deref())?;
    if let Some(c) = args.casing {
        c.apply(&mut base);
    }
    let cases = faulted_cases(Casing::of(&base));
    let mut out = Vec::new();

    // Natural frequencies below 1.5 kHz on linear supports.
    let shaft = FullShaft::new();
    let red = Reduction::new(&shaft, N_MODES);
    for k in study::SUPPORTS {
        let (full, reduced) = (LinearRotor::full(&shaft, k), LinearRotor::reduced(&shaft, &red, k));
        for rpm in [0.0, 3000.0, 10000.0] {
            let (f, r) = (full.frequencies_at(rpm * RPM), reduced.frequencies_at(rpm * RPM));
            let error = study::worst_frequency_error(&f, &r);
            out.push(Check {
                target: "natural frequencies < 1.5 kHz",
                case: format!("supports {k:e} N/m, {rpm} rpm ({} modes)", f.len()),
                reduced: r.len() as f64,
                full: f.len() as f64,
                error,
                limit: 5e-3,
            });
        }
    }

    // Steady states, every run in parallel. Faults off: each model from its
    // static equilibrium. Both faults: the rubbing rotor may have more than
    // one steady motion at a speed (which one a run reaches from rest
    // depends on every detail of the transient), so the reduced core first
    // settles from rest, and the reduced and full models at h and h/2 all
    // continue from that state, settle again and record.
    let healthy: Vec<f64> = (1..=20).map(|i| 500.0 * i as f64).collect();
    let faulted = cases.map(|c| c.0);
    let pool = rayon::ThreadPoolBuilder::new().stack_size(256 << 20).build().map_err(|e| e.to_string())?;
    let (settle, length) = (args.settle, args.record);
    let mut healthy_p = base;
    Faults::None.apply(&mut healthy_p);
    let mut faulted_p = base;
    Faults::Both.apply(&mut faulted_p);
    let (healthy_runs, faulted_runs) = pool.install(|| {
        let healthy_runs: Vec<Result<(Record, Record), CliError>> = healthy
            .par_iter()
            .map(|&rpm| {
                Ok((
                    record(ModelKind::Reduced, healthy_p, rpm, settle, length)?,
                    record(ModelKind::Full, healthy_p, rpm, settle, length)?,
                ))
            })
            .collect();
        let starts: Vec<Result<rotorbed_core::State, CliError>> =
            faulted.par_iter().map(|&rpm| settled_state(faulted_p, rpm, 2.0 * settle)).collect();
        let runs: Vec<(usize, ModelKind, f64)> = (0..faulted.len())
            .flat_map(|i| {
                [ModelKind::Reduced, ModelKind::Full].into_iter().flat_map(move |k| [(i, k, 1.0), (i, k, 0.5)])
            })
            .collect();
        let faulted_runs: Vec<Result<Record, CliError>> = runs
            .par_iter()
            .map(|&(i, kind, step)| {
                let start = starts[i].as_ref().map_err(|e| e.clone())?;
                let mut p = faulted_p;
                p.initial_speed = faulted[i] * RPM;
                p.solver.time_step *= step;
                let mut sim = AnySimulator::from_reduced_state(kind, p, start, &red)?;
                record_from(&mut sim, faulted[i], settle, length)
            })
            .collect();
        (healthy_runs, faulted_runs)
    });
    let healthy_runs: Vec<(Record, Record)> = healthy_runs.into_iter().collect::<Result<_, _>>()?;
    let mut faulted_runs = faulted_runs.into_iter();
    let mut by_speed = Vec::new();
    for _ in &faulted {
        // (reduced h, reduced h/2, full h, full h/2), in the order of `runs`.
        let mut next = || faulted_runs.next().expect("four runs per speed");
        by_speed.push([next()?, next()?, next()?, next()?]);
    }

    for (&rpm, (r, f)) in healthy.iter().zip(&healthy_runs) {
        let error = (0..4).map(|i| relative(r.one_x[i], f.one_x[i])).fold(0.0, f64::max);
        out.push(Check {
            target: "1X response, faults off",
            case: format!("{rpm} rpm, disc 2 and node 25 (x, y), amplitude m"),
            reduced: r.one_x[0],
            full: f.one_x[0],
            error,
            limit: 0.02,
        });
    }
    for (&(rpm, targets), [r, rh, f, fh]) in cases.iter().zip(&by_speed) {
        match targets {
            Targets::Periodic => periodic_checks(&mut out, rpm, [r, rh, f, fh]),
            Targets::Chaotic => chaotic_checks(&mut out, rpm, [r, rh, f, fh]),
        }
    }
    Ok(out)
}

/// The targets of a periodic faulted motion: peaks, period count, step
/// halving. `runs` are the reduced model at h and h/2, the full at h and h/2.
fn periodic_checks(out: &mut Vec<Check>, rpm: f64, [r, rh, f, fh]: [&Record; 4]) {
    // Peaks below 1 % of the 1X peak are compared on that floor.
    let floor = 0.01 * f.disc2_peaks[1];
    for (i, name) in ["1/2X", "1X", "2X"].iter().enumerate() {
        let (a, b) = (r.disc2_peaks[i], f.disc2_peaks[i]);
        out.push(Check {
            target: "peaks, both faults",
            case: format!("{rpm} rpm, disc 2 x {name}, m"),
            reduced: a,
            full: b,
            error: (a - b).abs() / b.max(floor),
            limit: 0.05,
        });
    }
    out.push(Check {
        target: "Poincaré period, both faults",
        case: format!("{rpm} rpm, disc 2, period count"),
        reduced: r.period as f64,
        full: f.period as f64,
        error: (r.period as f64 - f.period as f64).abs(),
        limit: 0.0,
    });
    for (model, whole, half) in [("reduced", r, rh), ("full", f, fh)] {
        let case = format!("{rpm} rpm, both faults, {model}: h vs h/2, m");
        out.push(one_x_check("step halving, 1X", case, whole, half, 5e-3));
    }
}

/// Disc 2's 1X in two records, relative to the second's.
fn one_x_check(target: &'static str, case: String, a: &Record, b: &Record, limit: f64) -> Check {
    let (x, y) = (a.disc2_peaks[1], b.disc2_peaks[1]);
    Check { target, case, reduced: x, full: y, error: relative(x, y), limit }
}

/// The targets of a chaotic faulted motion: 1X within 5 % and the same
/// classification, reduced against full and h against h/2. A check of the
/// classification reads `period` (0 for non-periodic) in the two columns
/// and 0 or 1 (differ) as its error.
fn chaotic_checks(out: &mut Vec<Check>, rpm: f64, [r, rh, f, fh]: [&Record; 4]) {
    for (what, a, b) in [("reduced vs full", r, f), ("reduced h vs h/2", r, rh), ("full h vs h/2", f, fh)] {
        out.push(one_x_check("1X, chaotic motion", format!("{rpm} rpm, both faults, {what}, m"), a, b, 0.05));
        out.push(Check {
            target: "classification, chaotic",
            case: format!("{rpm} rpm, {what}: {} / {}", a.motion.label(), b.motion.label()),
            reduced: a.motion.period() as f64,
            full: b.motion.period() as f64,
            error: if a.motion == b.motion { 0.0 } else { 1.0 },
            limit: 0.0,
        });
    }
}

/// `rotorbed validate`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let started = std::time::Instant::now();
    let checks = match &args.rotor {
        Some(path) => rotor_checks(args, path)?,
        None => checks(args)?,
    };
    say!("{:<30} {:<52} {:>12} {:>12} {:>10} {:>8}  result", "target", "case", "reduced", "full", "error", "limit");
    for c in &checks {
        say!(
            "{:<30} {:<52} {:>12.5e} {:>12.5e} {:>10.3e} {:>8.1e}  {}",
            c.target,
            c.case,
            c.reduced,
            c.full,
            c.error,
            c.limit,
            if c.passed() { "pass" } else { "MISS" }
        );
    }
    let missed = checks.iter().filter(|c| !c.passed()).count();
    say!("{} checks, {missed} missed, in {:.0} s", checks.len(), started.elapsed().as_secs_f64());
    if missed > 0 {
        return Err(format!("{missed} of {} validation targets missed", checks.len()));
    }
    Ok(())
}

/// The 1X amplitudes (x, y of every probe) of a faulted-off run of `sim`
/// at `speed_rpm`: settled `settle` s, recorded `record` s at 3.2 kHz,
/// each sample `substeps` internal steps of `h`.
fn rotor_one_x<const N: usize, const H: usize, const NL: usize>(
    sim: &mut rotorbed_core::Simulator<N, H, NL>,
    speed_rpm: f64,
    settle: f64,
    record: f64,
) -> Result<Vec<f64>, CliError> {
    let dt = 1.0 / SAMPLE_RATE;
    let step = |sim: &mut rotorbed_core::Simulator<N, H, NL>| sim.step(dt, speed_rpm * RPM).map_err(|e| e.to_string());
    for _ in 0..(settle * SAMPLE_RATE).round() as usize {
        step(sim)?;
    }
    let n = (record * SAMPLE_RATE).round() as usize;
    let mut channels = vec![Vec::with_capacity(n); 2 * sim.readings().probes.len()];
    for _ in 0..n {
        step(sim)?;
        for (k, p) in sim.readings().probes.iter().enumerate() {
            channels[2 * k].push(p[0]);
            channels[2 * k + 1].push(p[1]);
        }
    }
    Ok(channels.iter().map(|c| order_peaks(c, SAMPLE_RATE, speed_rpm)[1]).collect())
}

/// The targets that hold for any rotor, on `rotor`'s file: damped natural
/// frequencies of the reduced linear model within 0.5 % of the full one's
/// up to the frequency the reduction resolves (a quarter of the highest
/// fixed-interface frequency kept; at rest on 1e9
/// N/m supports, and on the bearings at each speed); the faults-off 1X of
/// every probe at each speed, reduced against full-order simulation,
/// within 1 %; and the reduced run's 1X with the internal step halved,
/// within 0.5 %.
fn rotor_checks(args: &Args, path: &std::path::Path) -> Result<Vec<Check>, CliError> {
    use crate::core_model::{core_model, full_core_model};
    use crate::linear_model::{LinearModel, Order};
    use crate::rotor::Rotor;
    let mut rotor = Rotor::from_file(path).map_err(|e| e.to_string())?;
    rotor.rubs.iter_mut().for_each(|r| r.enabled = false);
    rotor.pedestals.iter_mut().filter_map(|p| p.looseness.as_mut()).for_each(|l| l.enabled = false);
    let run = super::rotor_run_parameters(args.params.as_deref())?;
    if args.speeds_rpm.is_empty() || args.speeds_rpm.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return Err(format!("--speeds-rpm {:?} must be positive speeds", args.speeds_rpm));
    }
    let mut checks = Vec::new();
    let (full, reduced) = (LinearModel::new(&rotor, Order::Full), LinearModel::new(&rotor, Order::Reduced));
    let limit_hz = reduced.resolved_hz().unwrap_or(0.0);
    let frequencies = |m: &LinearModel, mats: &crate::linear_model::Matrices, speed: f64| -> Vec<f64> {
        m.modes(mats, speed, limit_hz, study::OSCILLATORY_DAMPING_RATIO).iter().map(|w| w.frequency_hz).collect()
    };
    let mut compare = |case: String, f: Vec<f64>, r: Vec<f64>| {
        for (i, a) in f.iter().enumerate() {
            let b = r.get(i).copied().unwrap_or(f64::NAN);
            let error = if b.is_finite() { ((b - a) / a).abs() } else { f64::INFINITY };
            checks.push(Check {
                target: "damped natural frequency",
                case: format!("{case}, mode {}", i + 1),
                reduced: b,
                full: *a,
                error,
                limit: 5e-3,
            });
        }
    };
    compare(
        "at rest on 1e9 N/m".into(),
        frequencies(&full, &full.on_supports(1e9), 0.0),
        frequencies(&reduced, &reduced.on_supports(1e9), 0.0),
    );
    for &rpm in &args.speeds_rpm {
        let w = rpm * RPM;
        let (mf, mr) = (full.linearized(w, run.gravity)?, reduced.linearized(w, run.gravity)?);
        compare(format!("on the bearings at {rpm} rpm"), frequencies(&full, &mf, w), frequencies(&reduced, &mr, w));
    }
    let names: Vec<String> =
        rotor.probes.iter().flat_map(|p| [format!("{}.x", p.name), format!("{}.y", p.name)]).collect();
    let (settle, record) = (args.settle, args.record);
    let speeds = args.speeds_rpm.clone();
    // Each speed's 1X amplitudes: reduced, reduced at h/2, full.
    type OneX = (f64, Vec<f64>, Vec<f64>, Vec<f64>);
    let results: Vec<Result<OneX, CliError>> = speeds
        .par_iter()
        .map(|&rpm| {
            let mut p = run;
            p.initial_speed = rpm * RPM;
            let rotor = rotor.clone();
            super::with_big_stack(move || -> Result<_, CliError> {
                let reduced = core_model(&rotor, &p)?;
                let r = rotor_one_x(&mut *reduced.simulator()?, rpm, settle, record)?;
                let mut half = p;
                half.solver.time_step *= 0.5;
                let r2 = rotor_one_x(&mut *core_model(&rotor, &half)?.simulator()?, rpm, settle, record)?;
                let f = rotor_one_x(&mut *full_core_model(&rotor, &p)?.simulator()?, rpm, settle, record)?;
                Ok((rpm, r, r2, f))
            })
        })
        .collect();
    for result in results {
        let (rpm, r, r2, f) = result?;
        let floor = 0.01 * f.iter().fold(0.0_f64, |a, &b| a.max(b));
        for (k, name) in names.iter().enumerate() {
            // A channel a hundred times below the largest is not compared
            // (its relative error is noise).
            if f[k] < floor {
                continue;
            }
            checks.push(Check {
                target: "faults-off 1X",
                case: format!("{name} at {rpm} rpm"),
                reduced: r[k],
                full: f[k],
                error: ((r[k] - f[k]) / f[k]).abs(),
                limit: 1e-2,
            });
            checks.push(Check {
                target: "1X, h against h/2",
                case: format!("{name} at {rpm} rpm (reduced)"),
                reduced: r[k],
                full: r2[k],
                error: ((r[k] - r2[k]) / r2[k]).abs(),
                limit: 5e-3,
            });
        }
    }
    Ok(checks)
}
