//! Running a rotor file (`--rotor FILE`) in the time domain: what
//! `simulate`, `sweep` and `runup` share — the file read with `--faults`
//! switching its rubs and looseness, the simulator it runs in, the record
//! of every probe and rub, and its CSV.

use std::io::Write;
use std::path::Path;

use rotorbed_core::params::{Parameters, RPM};
use rotorbed_core::reduced::{N_DOF, N_NONLINEAR, N_PAIRS};
use rotorbed_core::{Readings, Simulator};

use super::monitoring::{self, Log, Names, RunMonitor};
use super::{CliError, Faults, ModelKind, RunOptions};
use crate::core_model::{core_model, exact_core_model, CoreModel, GeneralSimulator, H_MAX};
use crate::rotor::Rotor;

/// The core's own reduced simulator of the paper rotor's sizes.
type ExactSimulator = Simulator<N_DOF, N_PAIRS, N_NONLINEAR>;

/// The model a rotor file runs in.
enum Model {
    /// A rotor of the paper rotor's sizes, unpadded in the core's own
    /// reduced simulator: `rotors/paper.toml` then runs bit for bit as the
    /// built-in paper rotor.
    Exact(CoreModel<N_PAIRS>),
    /// Any other rotor, padded to the compiled general simulator.
    Padded(CoreModel<H_MAX>),
}

/// A rotor file ready to run at any speed: the model is reduced once, and
/// each run starts its own simulator from it.
pub struct RotorRun {
    /// The rotor's name (from the file).
    pub name: String,
    /// The probes' names, in the order of [`Readings::probes`].
    pub probes: Vec<String>,
    /// The rubs' names, in the order of [`Readings::rub_force`].
    pub rubs: Vec<String>,
    /// The film bearings' names, in the file's order (a monitor's journals).
    pub journals: Vec<String>,
    /// The pedestals' names, in the file's order.
    pub pedestals: Vec<String>,
    model: Model,
}

/// Reads the rotor file at `path` for a time-domain run with the options
/// `run`: its reduced model only (`--model full` is refused, not ignored),
/// `--faults` switching the file's rubs and looseness off where the choice
/// leaves them out (a fault the file does not have is not added), and
/// `--params` setting only what is not the rotor's (gravity, solver).
pub fn load(run: &RunOptions, path: &Path) -> Result<RotorRun, CliError> {
    if run.model != ModelKind::Reduced {
        return Err(
            "--rotor runs the rotor's reduced model; its full-order simulator is not part of this command".into()
        );
    }
    let rotor = Rotor::from_file(path).map_err(|e| e.to_string())?;
    prepare(rotor, run.faults, super::rotor_run_parameters(run.params.as_deref())?)
}

/// [`load`] of a rotor already read, with the run's parameters `params`
/// (gravity, solver) and `faults` switching its rubs and looseness off
/// where the choice leaves them out.
pub fn prepare(mut rotor: Rotor, faults: Option<Faults>, params: Parameters) -> Result<RotorRun, CliError> {
    if let Some(f) = faults {
        let (loose, rub) = match f {
            Faults::None => (false, false),
            Faults::Looseness => (true, false),
            Faults::Rub => (false, true),
            Faults::Both => (true, true),
        };
        rotor.rubs.iter_mut().for_each(|r| r.enabled &= rub);
        rotor.pedestals.iter_mut().filter_map(|p| p.looseness.as_mut()).for_each(|l| l.enabled &= loose);
    }
    let model = match exact_core_model::<N_PAIRS>(&rotor, &params, (3, 1)) {
        Ok(m) => Model::Exact(m),
        Err(_) => Model::Padded(core_model(&rotor, &params)?),
    };
    let (probes, rubs) = match &model {
        Model::Exact(m) => (m.probes.clone(), m.rubs.clone()),
        Model::Padded(m) => (m.probes.clone(), m.rubs.clone()),
    };
    let journals = rotor
        .bearings
        .iter()
        .filter(|b| matches!(b.law, crate::rotor::BearingLaw::Film(_)))
        .map(|b| b.name.clone())
        .collect();
    let pedestals = rotor.pedestals.iter().map(|p| p.name.clone()).collect();
    Ok(RotorRun { name: rotor.name.clone(), probes, rubs, journals, pedestals, model })
}

impl RotorRun {
    /// A simulator of the rotor at rest in its static equilibrium at
    /// `speed_rpm` (large: run it on a thread with a big stack).
    pub fn simulator(&self, speed_rpm: f64) -> Result<RotorSimulator, CliError> {
        Ok(match &self.model {
            Model::Exact(m) => {
                let mut p = m.params;
                p.initial_speed = speed_rpm * RPM;
                RotorSimulator::Exact(Box::new(
                    ExactSimulator::with_layout(p, m.rotor, m.layout.clone()).map_err(|e| e.to_string())?,
                ))
            }
            Model::Padded(m) => {
                let mut p = m.params;
                p.initial_speed = speed_rpm * RPM;
                RotorSimulator::Padded(Box::new(
                    GeneralSimulator::with_layout(p, m.rotor, m.layout.clone()).map_err(|e| e.to_string())?,
                ))
            }
        })
    }

    /// The names of what a monitor of this rotor watches.
    pub fn monitor_names(&self) -> Names {
        let both = |list: &[String]| list.iter().map(|n| (n.clone(), n.clone())).collect();
        Names {
            probes: both(&self.probes),
            journals: both(&self.journals),
            rubs: both(&self.rubs),
            pedestals: both(&self.pedestals),
        }
    }

    /// Each probe's signals as (file stem, name for people): the probe's
    /// name for both.
    pub fn places(&self) -> Vec<(String, String)> {
        self.probes.iter().map(|p| (p.clone(), p.clone())).collect()
    }
}

/// The simulator of a rotor file, of either size.
pub enum RotorSimulator {
    /// The core's own reduced simulator.
    Exact(Box<ExactSimulator>),
    /// The padded general simulator.
    Padded(Box<GeneralSimulator>),
}

impl RotorSimulator {
    /// [`Simulator::step`] over `interval` s at `speed` rad/s.
    pub fn step(&mut self, interval: f64, speed: f64) -> Result<(), rotorbed_core::StepError> {
        match self {
            RotorSimulator::Exact(s) => s.step(interval, speed),
            RotorSimulator::Padded(s) => s.step(interval, speed),
        }
    }

    /// [`Simulator::monitor`] over `window` revolutions, with the run's
    /// alarms ([`monitoring::settings`]).
    pub fn monitor(&self, window: usize) -> Result<RunMonitor, CliError> {
        match self {
            RotorSimulator::Exact(s) => monitoring::monitor_of(s, window),
            RotorSimulator::Padded(s) => monitoring::monitor_of(s, window),
        }
    }

    /// [`Simulator::step_monitored`].
    pub fn step_monitored(
        &mut self,
        interval: f64,
        speed: f64,
        monitor: &mut RunMonitor,
    ) -> Result<(), rotorbed_core::StepError> {
        match self {
            RotorSimulator::Exact(s) => s.step_monitored(interval, speed, monitor),
            RotorSimulator::Padded(s) => s.step_monitored(interval, speed, monitor),
        }
    }

    /// [`Simulator::readings`].
    pub fn readings(&self) -> Readings {
        match self {
            RotorSimulator::Exact(s) => s.readings(),
            RotorSimulator::Padded(s) => s.readings(),
        }
    }

    /// The rotor angle (rad) and the drive torque (N·m).
    pub fn angle_and_torque(&self) -> (f64, f64) {
        let o = match self {
            RotorSimulator::Exact(s) => s.outputs(),
            RotorSimulator::Padded(s) => s.outputs(),
        };
        (o.rotor_angle, o.drive_torque)
    }
}

/// The record of a rotor file's run: every probe's x and y, every rub's
/// normal force and contact, the rotor angle and the drive torque at each
/// sample.
#[derive(Clone, Debug, Default)]
pub struct RotorRecord {
    /// Simulation time of each sample, s.
    pub time: Vec<f64>,
    /// Speed at each sample, rpm.
    pub speed_rpm: Vec<f64>,
    /// Each probe's x and y, m.
    pub probes: Vec<[Vec<f64>; 2]>,
    /// Each rub's normal force, N.
    pub rub_force: Vec<Vec<f64>>,
    /// Whether each rub's disc touches its casing.
    pub rub_contact: Vec<Vec<bool>>,
    /// Rotor angle, rad.
    pub angle: Vec<f64>,
    /// Drive torque, N·m.
    pub torque: Vec<f64>,
}

/// How a record is stepped: `settle` samples at `settle_rpm` not recorded,
/// then `samples` recorded, sample `k` (from 1) at `t0 + k dt` with the
/// speed `speed_rpm(k dt)` over its interval. The settling is stepped at
/// the sample interval too, so the internal step is the same throughout.
pub struct Schedule<F: Fn(f64) -> f64> {
    /// Sample interval, s.
    pub dt: f64,
    /// Samples of settling.
    pub settle: usize,
    /// Speed of the settling, rpm.
    pub settle_rpm: f64,
    /// Samples recorded.
    pub samples: usize,
    /// Time of sample 0 of the record, s.
    pub t0: f64,
    /// Speed of the record against the time from its start, rpm.
    pub speed_rpm: F,
}

/// Runs `sim` through `schedule`, recording every probe, rub, the rotor
/// angle and the drive torque.
pub fn record<F: Fn(f64) -> f64>(sim: &mut RotorSimulator, s: &Schedule<F>) -> Result<RotorRecord, CliError> {
    record_monitored(sim, s, None)
}

/// [`record`], feeding `monitor` through the recorded samples (not the
/// settling) and logging its indicators at each completed revolution.
pub fn record_monitored<F: Fn(f64) -> f64>(
    sim: &mut RotorSimulator,
    s: &Schedule<F>,
    mut monitor: Option<(&mut RunMonitor, &mut Log)>,
) -> Result<RotorRecord, CliError> {
    for _ in 0..s.settle {
        sim.step(s.dt, s.settle_rpm * RPM).map_err(|e| format!("settling at {} rpm: {e}", s.settle_rpm))?;
    }
    let n = sim.readings();
    let samples = s.samples;
    let mut rec = RotorRecord {
        time: Vec::with_capacity(samples),
        speed_rpm: Vec::with_capacity(samples),
        probes: vec![[Vec::with_capacity(samples), Vec::with_capacity(samples)]; n.probes.len()],
        rub_force: vec![Vec::with_capacity(samples); n.rub_force.len()],
        rub_contact: vec![Vec::with_capacity(samples); n.rub_force.len()],
        angle: Vec::with_capacity(samples),
        torque: Vec::with_capacity(samples),
    };
    for k in 1..=samples {
        let t = k as f64 * s.dt;
        let rpm = (s.speed_rpm)(t);
        let stepped = match monitor.as_mut() {
            Some((m, log)) => sim.step_monitored(s.dt, rpm * RPM, m).inspect(|_| log.after_step(s.t0 + t, m)),
            None => sim.step(s.dt, rpm * RPM),
        };
        stepped.map_err(|e| format!("at {:.4} s ({rpm} rpm): {e}", s.t0 + t))?;
        let r = sim.readings();
        rec.time.push(s.t0 + t);
        rec.speed_rpm.push(rpm);
        for (c, p) in rec.probes.iter_mut().zip(&r.probes) {
            c[0].push(p[0]);
            c[1].push(p[1]);
        }
        for (c, f) in rec.rub_force.iter_mut().zip(&r.rub_force) {
            c.push(*f);
        }
        for (c, f) in rec.rub_contact.iter_mut().zip(&r.rub_contact) {
            c.push(*f);
        }
        let (angle, torque) = sim.angle_and_torque();
        rec.angle.push(angle);
        rec.torque.push(torque);
    }
    Ok(rec)
}

/// Writes `rec` as CSV: `time_s, speed_rpm`, each probe's `{probe}_x_m`,
/// `{probe}_y_m`, each rub's `{rub}_normal_force_N`, `{rub}_contact` (0 or
/// 1), `rotor_angle_rad`, `drive_torque_Nm`.
pub fn write_csv(path: &Path, run: &RotorRun, rec: &RotorRecord) -> Result<(), CliError> {
    let io = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
    let mut header = vec!["time_s".to_string(), "speed_rpm".to_string()];
    for p in &run.probes {
        header.extend([format!("{p}_x_m"), format!("{p}_y_m")]);
    }
    for r in &run.rubs {
        header.extend([format!("{r}_normal_force_N"), format!("{r}_contact")]);
    }
    header.extend(["rotor_angle_rad".to_string(), "drive_torque_Nm".to_string()]);
    writeln!(out, "{}", header.join(",")).map_err(io)?;
    for k in 0..rec.time.len() {
        let mut row = format!("{:.6},{}", rec.time[k], rec.speed_rpm[k]);
        for c in &rec.probes {
            row.push_str(&format!(",{:e},{:e}", c[0][k], c[1][k]));
        }
        for (f, c) in rec.rub_force.iter().zip(&rec.rub_contact) {
            row.push_str(&format!(",{:e},{}", f[k], c[k] as u8));
        }
        row.push_str(&format!(",{:e},{:e}", rec.angle[k], rec.torque[k]));
        writeln!(out, "{row}").map_err(io)?;
    }
    out.flush().map_err(io)
}
