//! One FMU instance in safe Rust: the FMI 2.0 Co-Simulation state machine,
//! the variables, the log and the FMU states. The `extern "C"` layer in
//! [`crate::ffi`] only converts pointers and catches panics.
//!
//! No physics here: parameters, steps, outputs and states are the core's.

use std::ffi::{CStr, CString};

use fmi_sys::fmi2::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2Status_fmi2Discard as DISCARD,
    fmi2Status_fmi2Error as ERROR, fmi2Status_fmi2OK as OK, fmi2Status_fmi2Warning as WARNING,
};
use rotorbed_core::params::{BOOLEAN_PARAMETERS, REAL_PARAMETERS};
use rotorbed_core::{Parameters, Simulator, State, StepError};

use crate::variables::{bool_var, real_var, BoolVar, RealVar, LOG_CATEGORIES, REAL_OUTPUTS};

const N_REAL: usize = REAL_PARAMETERS.len();
const N_BOOL: usize = BOOLEAN_PARAMETERS.len();

/// Index of a log category in [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Calls and mode changes.
    Events = 0,
    /// Warnings.
    Warning = 1,
    /// Steps the solver could not complete.
    Discard = 2,
    /// Errors.
    Error = 3,
    /// Fatal errors.
    #[allow(dead_code)]
    Fatal = 4,
    /// Everything.
    All = 5,
}

/// The FMI 2.0 Co-Simulation states this FMU distinguishes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Stepping.
    StepComplete,
    /// After `fmi2Terminate`.
    Terminated,
    /// A call returned `fmi2Error`: only `fmi2SetFMUstate`, `fmi2Reset`,
    /// `fmi2FreeInstance` (and getters, for debugging) are accepted.
    Error,
}

impl Mode {
    fn code(self) -> u8 {
        self as u8
    }
    fn from_code(c: u8) -> Option<Self> {
        [Mode::Instantiated, Mode::InitializationMode, Mode::StepComplete, Mode::Terminated, Mode::Error]
            .get(c as usize)
            .copied()
    }
}

/// Where log messages go.
pub struct Logger {
    /// The master's callback (may be absent).
    pub callback: fmi2CallbackLogger,
    /// Passed back to the callback.
    pub environment: fmi2ComponentEnvironment,
}

/// A saved FMU state: everything needed to continue bit for bit, also in
/// another instance or another process.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    mode: Mode,
    reals: [f64; N_REAL],
    bools: [bool; N_BOOL],
    speed_input: f64,
    start_time: f64,
    state: Option<State>,
}

const SNAPSHOT_MAGIC: &[u8; 8] = b"RBFMUS01";

impl Snapshot {
    /// Bytes of [`Self::to_bytes`].
    pub const BYTES: usize = 8 + 1 + 1 + N_BOOL + 1 + 8 * N_REAL + 8 + 8 + 1 + State::BYTES;

    /// The portable byte form (little-endian doubles, no pointers).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(Self::BYTES);
        out.extend_from_slice(SNAPSHOT_MAGIC);
        out.push(self.mode.code());
        out.push(N_BOOL as u8);
        out.extend(self.bools.iter().map(|&b| b as u8));
        out.push(N_REAL as u8);
        for v in self.reals.iter().chain([self.speed_input, self.start_time].iter()) {
            out.extend_from_slice(&v.to_le_bytes());
        }
        match &self.state {
            Some(s) => {
                out.push(1);
                out.extend_from_slice(&s.to_bytes());
            }
            None => {
                out.push(0);
                out.extend_from_slice(&[0u8; State::BYTES]);
            }
        }
        debug_assert_eq!(out.len(), Self::BYTES);
        out
    }

    /// Back from [`Self::to_bytes`].
    pub fn from_bytes(b: &[u8]) -> Result<Self, String> {
        if b.len() != Self::BYTES {
            return Err(format!("a serialized FMU state of this model is {} bytes, got {}", Self::BYTES, b.len()));
        }
        if &b[..8] != SNAPSHOT_MAGIC || b[9] as usize != N_BOOL || b[10 + N_BOOL] as usize != N_REAL {
            return Err("the bytes are not a serialized FMU state of this model (header mismatch)".into());
        }
        let mode = Mode::from_code(b[8]).ok_or("unknown mode in the serialized FMU state")?;
        let mut bools = [false; N_BOOL];
        for (i, v) in bools.iter_mut().enumerate() {
            *v = match b[10 + i] {
                0 => false,
                1 => true,
                _ => return Err("bad Boolean in the serialized FMU state".into()),
            };
        }
        let mut at = 11 + N_BOOL;
        let mut f = || {
            let v = f64::from_le_bytes(b[at..at + 8].try_into().expect("8 bytes"));
            at += 8;
            v
        };
        let mut reals = [0.0; N_REAL];
        for v in reals.iter_mut() {
            *v = f();
        }
        let (speed_input, start_time) = (f(), f());
        let at = 11 + N_BOOL + 8 * (N_REAL + 2);
        let state = match b[at] {
            0 => None,
            1 => Some(State::from_bytes(&b[at + 1..]).map_err(|e| format!("serialized FMU state: {e}"))?),
            _ => return Err("bad flag in the serialized FMU state".into()),
        };
        Ok(Self { mode, reals, bools, speed_input, start_time, state })
    }
}

/// One instance.
pub struct Instance {
    name: CString,
    logger: Logger,
    categories: [bool; LOG_CATEGORIES.len()],
    mode: Mode,
    reals: [f64; N_REAL],
    bools: [bool; N_BOOL],
    speed_input: f64,
    start_time: f64,
    /// Built from the present parameters (`None`: not yet, or they changed).
    sim: Option<Box<Simulator>>,
}

/// The parameter values of the core's defaults.
fn defaults() -> ([f64; N_REAL], [bool; N_BOOL]) {
    let p = Parameters::default();
    (REAL_PARAMETERS.map(|r| (r.get)(&p)), BOOLEAN_PARAMETERS.map(|b| (b.get)(&p)))
}

/// Builds core parameters from FMU values.
fn parameters(reals: &[f64; N_REAL], bools: &[bool; N_BOOL]) -> Parameters {
    let mut p = Parameters::default();
    for (b, &v) in BOOLEAN_PARAMETERS.iter().zip(bools) {
        (b.set)(&mut p, v);
    }
    for (r, &v) in REAL_PARAMETERS.iter().zip(reals) {
        (r.set)(&mut p, v);
    }
    p
}

/// Whether two parameter sets are the same bit for bit.
fn same(a: &[f64; N_REAL], b: &[f64; N_REAL]) -> bool {
    a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

type Res<T = ()> = Result<T, String>;

impl Instance {
    /// A new instance at the core's default parameters.
    pub fn new(name: CString, logger: Logger, logging_on: bool) -> Self {
        let (reals, bools) = defaults();
        Self {
            name,
            logger,
            categories: [logging_on; LOG_CATEGORIES.len()],
            mode: Mode::Instantiated,
            reals,
            bools,
            speed_input: 0.0,
            start_time: 0.0,
            sim: None,
        }
    }

    /// Present mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Sends a message to the master's logger: discards and errors always,
    /// other messages when their category (or `logAll`) is on.
    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        let on = status >= DISCARD || self.categories[category as usize] || self.categories[Category::All as usize];
        let Some(callback) = self.logger.callback else { return };
        if !on {
            return;
        }
        // The message is the format string: escape '%', drop NULs.
        let text = CString::new(message.replace('%', "%%").replace('\0', "")).unwrap_or_default();
        let cat = CString::new(LOG_CATEGORIES[category as usize].0).unwrap_or_default();
        // SAFETY: every pointer is a valid NUL-terminated string alive for
        // the call; the format string has no conversion left.
        unsafe { callback(self.logger.environment, self.name.as_ptr(), status, cat.as_ptr(), text.as_ptr()) };
    }

    /// Logs an event (`logEvents`).
    pub fn event(&self, message: &str) {
        self.log(OK, Category::Events, message);
    }

    /// Logs the error, enters the error mode, returns `fmi2Error`.
    pub fn fail(&mut self, function: &str, message: &str) -> fmi2Status {
        self.log(ERROR, Category::Error, &format!("{function}: {message}"));
        self.mode = Mode::Error;
        ERROR
    }

    /// Runs `f` and turns its `Err` into a logged `fmi2Error`.
    pub fn run(&mut self, function: &str, f: impl FnOnce(&mut Self) -> Res<fmi2Status>) -> fmi2Status {
        match f(self) {
            Ok(s) => s,
            Err(m) => self.fail(function, &m),
        }
    }

    fn require(&self, allowed: &[Mode]) -> Res {
        if allowed.contains(&self.mode) {
            Ok(())
        } else {
            Err(format!("not allowed in mode {:?} (allowed in {:?})", self.mode, allowed))
        }
    }

    /// `fmi2SetDebugLogging`: `names` empty sets every category.
    pub fn set_debug_logging(&mut self, on: bool, names: &[&CStr]) -> Res<fmi2Status> {
        if names.is_empty() {
            self.categories = [on; LOG_CATEGORIES.len()];
            return Ok(OK);
        }
        for n in names {
            let n = n.to_string_lossy();
            let i = LOG_CATEGORIES.iter().position(|(c, _)| *c == n).ok_or_else(|| {
                format!(
                    "unknown log category `{n}` (declared: {})",
                    LOG_CATEGORIES.iter().map(|c| c.0).collect::<Vec<_>>().join(", ")
                )
            })?;
            self.categories[i] = on;
        }
        Ok(OK)
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, start_time: f64) -> Res<fmi2Status> {
        self.require(&[Mode::Instantiated])?;
        if !start_time.is_finite() {
            return Err(format!("start time {start_time} is not finite"));
        }
        self.start_time = start_time;
        self.event(&format!("fmi2SetupExperiment: start time {start_time} s"));
        Ok(OK)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Res<fmi2Status> {
        self.require(&[Mode::Instantiated])?;
        self.mode = Mode::InitializationMode;
        self.event("fmi2EnterInitializationMode");
        Ok(OK)
    }

    /// Checks every stored parameter value (the core checks all of them,
    /// also those an option leaves unused: nothing is silently ignored) and
    /// builds the simulator if it is not built for them yet.
    fn ensure_simulator(&mut self) -> Res<&mut Simulator> {
        if self.sim.is_none() {
            let sim = Simulator::new(parameters(&self.reals, &self.bools)).map_err(|e| e.to_string())?;
            self.event("simulator built: rotor at rest in its static equilibrium");
            self.sim = Some(Box::new(sim));
        }
        Ok(self.sim.as_mut().expect("just built"))
    }

    /// `fmi2ExitInitializationMode`: validates the parameters, builds the core.
    pub fn exit_initialization_mode(&mut self) -> Res<fmi2Status> {
        self.require(&[Mode::InitializationMode])?;
        self.ensure_simulator()?;
        self.mode = Mode::StepComplete;
        self.event("fmi2ExitInitializationMode");
        Ok(OK)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Res<fmi2Status> {
        self.require(&[Mode::StepComplete])?;
        self.mode = Mode::Terminated;
        self.event("fmi2Terminate");
        Ok(OK)
    }

    /// `fmi2Reset`: as after `fmi2Instantiate`.
    pub fn reset(&mut self) -> Res<fmi2Status> {
        (self.reals, self.bools) = defaults();
        self.speed_input = 0.0;
        self.start_time = 0.0;
        self.sim = None;
        self.mode = Mode::Instantiated;
        self.event("fmi2Reset");
        Ok(OK)
    }

    /// Present simulation time, s.
    pub fn time(&self) -> f64 {
        self.start_time + self.sim.as_ref().map_or(0.0, |s| s.state().time)
    }

    /// `fmi2DoStep`: the speed goes linearly from its value at the last
    /// communication point to the input `speed` over the step.
    pub fn do_step(&mut self, t: f64, h: f64) -> Res<fmi2Status> {
        self.require(&[Mode::StepComplete])?;
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("communication step size {h} s is not a positive finite number"));
        }
        let now = self.time();
        if !t.is_finite() || (t - now).abs() > 1e-9 * now.abs().max(1.0) + 1e-6 * h {
            return Err(format!("currentCommunicationPoint {t} s is not the FMU's time {now} s"));
        }
        let speed = self.speed_input;
        let sim = self.sim.as_mut().ok_or("no simulator (internal)")?;
        match sim.step(h, speed) {
            Ok(()) => Ok(OK),
            // The core keeps its state on a failed step, so the master may
            // retry from here (fmi2Discard), e.g. with a smaller step.
            Err(e @ StepError::Solver { .. }) => {
                self.log(
                    DISCARD,
                    Category::Discard,
                    &format!(
                        "fmi2DoStep: {e}; the state is kept at t = {now} s: retry with a smaller communication \
                         step or a smaller change of speed"
                    ),
                );
                Ok(DISCARD)
            }
            Err(e) => Err(e.to_string()),
        }
    }

    fn settable(&self, what: RealOrBool, name: &str) -> Res {
        match what {
            RealOrBool::Parameter => self
                .require(&[Mode::Instantiated, Mode::InitializationMode])
                .map_err(|_| format!("`{name}` is a fixed parameter: set it before fmi2ExitInitializationMode")),
            RealOrBool::Input => self.require(&[Mode::Instantiated, Mode::InitializationMode, Mode::StepComplete]),
        }
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Res<fmi2Status> {
        for (&vr, &v) in vrs.iter().zip(values) {
            match real_var(vr) {
                Some(RealVar::Speed) => {
                    self.settable(RealOrBool::Input, "speed")?;
                    if !v.is_finite() {
                        return Err(format!("input `speed` = {v} rad/s is not finite"));
                    }
                    self.speed_input = v;
                }
                Some(RealVar::Parameter(i)) => {
                    self.settable(RealOrBool::Parameter, REAL_PARAMETERS[i].name)?;
                    if self.reals[i].to_bits() != v.to_bits() {
                        self.reals[i] = v;
                        self.sim = None;
                    }
                }
                Some(RealVar::Output(i)) => {
                    return Err(format!("`{}` is an output: it cannot be set", REAL_OUTPUTS[i].name))
                }
                None => return Err(format!("no Real variable has value reference {vr}")),
            }
        }
        Ok(OK)
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Res<fmi2Status> {
        for (&vr, &v) in vrs.iter().zip(values) {
            match bool_var(vr) {
                Some(BoolVar::Parameter(i)) => {
                    self.settable(RealOrBool::Parameter, BOOLEAN_PARAMETERS[i].name)?;
                    if self.bools[i] != v {
                        self.bools[i] = v;
                        self.sim = None;
                    }
                }
                Some(BoolVar::Contact) => return Err("`rub.contact` is an output: it cannot be set".into()),
                None => return Err(format!("no Boolean variable has value reference {vr}")),
            }
        }
        Ok(OK)
    }

    fn readable(&mut self) -> Res {
        self.require(&[Mode::InitializationMode, Mode::StepComplete, Mode::Terminated, Mode::Error])
    }

    /// `fmi2GetReal` (in initialization mode the outputs are those of the
    /// simulator built from the parameters set so far).
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Res<fmi2Status> {
        self.readable()?;
        let mut outputs = None;
        for (&vr, v) in vrs.iter().zip(values.iter_mut()) {
            *v = match real_var(vr) {
                Some(RealVar::Speed) => self.speed_input,
                Some(RealVar::Parameter(i)) => self.reals[i],
                Some(RealVar::Output(i)) => {
                    if outputs.is_none() {
                        outputs = Some(self.ensure_simulator()?.outputs());
                    }
                    (REAL_OUTPUTS[i].get)(outputs.as_ref().expect("set"))
                }
                None => return Err(format!("no Real variable has value reference {vr}")),
            };
        }
        Ok(OK)
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Res<fmi2Status> {
        self.readable()?;
        for (&vr, v) in vrs.iter().zip(values.iter_mut()) {
            *v = match bool_var(vr) {
                Some(BoolVar::Parameter(i)) => self.bools[i],
                Some(BoolVar::Contact) => self.ensure_simulator()?.outputs().rub_contact,
                None => return Err(format!("no Boolean variable has value reference {vr}")),
            };
        }
        Ok(OK)
    }

    /// `fmi2GetFMUstate`.
    pub fn snapshot(&mut self) -> Res<Snapshot> {
        self.require(&[Mode::Instantiated, Mode::InitializationMode, Mode::StepComplete, Mode::Terminated])?;
        Ok(Snapshot {
            mode: self.mode,
            reals: self.reals,
            bools: self.bools,
            speed_input: self.speed_input,
            start_time: self.start_time,
            state: self.sim.as_ref().map(|s| s.state()),
        })
    }

    /// `fmi2SetFMUstate`: also into another instance (the simulator is
    /// rebuilt when the parameters differ; the state then continues bit
    /// for bit because everything else is rebuilt from the parameters).
    pub fn restore(&mut self, s: &Snapshot) -> Res<fmi2Status> {
        self.require(&[
            Mode::Instantiated,
            Mode::InitializationMode,
            Mode::StepComplete,
            Mode::Terminated,
            Mode::Error,
        ])?;
        if !(same(&self.reals, &s.reals) && self.bools == s.bools) {
            self.sim = None;
        }
        self.reals = s.reals;
        self.bools = s.bools;
        self.speed_input = s.speed_input;
        self.start_time = s.start_time;
        match &s.state {
            Some(state) => self.ensure_simulator()?.set_state(*state),
            None => self.sim = None,
        }
        self.mode = s.mode;
        self.event(&format!("fmi2SetFMUstate: t = {} s", self.time()));
        Ok(OK)
    }

    /// Reports an unsupported function.
    pub fn unsupported(&mut self, function: &str, why: &str) -> fmi2Status {
        self.fail(function, &format!("not supported: {why}"))
    }

    /// A warning (`logStatusWarning`).
    #[allow(dead_code)]
    pub fn warn(&self, message: &str) -> fmi2Status {
        self.log(WARNING, Category::Warning, message);
        WARNING
    }
}

#[derive(Clone, Copy)]
enum RealOrBool {
    Parameter,
    Input,
}
