//! One FMU instance in safe Rust, the same for every FMI version: modes,
//! variable values by value reference, time, logging and FMU states, over a
//! [`Model`]. The version layers ([`crate::fmi2`], [`crate::fmi3`]) check
//! which calls a mode allows, convert C arguments and call these methods;
//! an `Err` they turn into a logged error and the Error mode.

use crate::model::{Kind, Model, StepFailure, Variable, TIME_VALUE_REFERENCE};

/// Status of a call (the numbers of `fmi2Status` and `fmi3Status`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// All well.
    Ok = 0,
    /// Done, with a warning logged.
    Warning = 1,
    /// The step was not done; the state is as before it.
    Discard = 2,
    /// The call failed; the instance is in the Error mode.
    Error = 3,
    /// The instance is unusable.
    Fatal = 4,
}

/// Result of the instance's methods: an `Err` is an error message.
pub type Res<T = Status> = Result<T, String>;

/// The modes of an instance. FMI 2.0 calls `Stepping` StepComplete and
/// `StepFailed` StepFailed; FMI 3.0 calls them StepMode and StepDiscarded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// After instantiation or reset.
    Instantiated = 0,
    /// Between entering and exiting initialization.
    InitializationMode = 1,
    /// Ready for the next step.
    Stepping = 2,
    /// The last step was discarded: the master may read, save or restore a
    /// state, terminate or reset.
    StepFailed = 3,
    /// After terminate.
    Terminated = 4,
    /// A call failed: reset, free, restore a state, or read for debugging.
    Error = 5,
}

impl Mode {
    const ALL: [Mode; 6] =
        [Mode::Instantiated, Mode::InitializationMode, Mode::Stepping, Mode::StepFailed, Mode::Terminated, Mode::Error];
}

/// A set of modes: where a function may be called.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Modes(u8);

impl Modes {
    /// No mode.
    pub const NONE: Modes = Modes(0);
    /// Every mode.
    pub const ANY: Modes = Modes(0x3f);

    /// The set of `modes`.
    pub const fn of(modes: &[Mode]) -> Modes {
        let mut bits = 0;
        let mut i = 0;
        while i < modes.len() {
            bits |= 1 << modes[i] as u8;
            i += 1;
        }
        Modes(bits)
    }

    /// Whether `mode` is in the set.
    pub fn contains(self, mode: Mode) -> bool {
        self.0 & (1 << mode as u8) != 0
    }

    /// The modes in the set.
    pub fn iter(self) -> impl Iterator<Item = Mode> {
        Mode::ALL.into_iter().filter(move |m| self.contains(*m))
    }
}

/// Log categories, the same for both FMI versions, in the order of
/// [`Category`].
pub const LOG_CATEGORIES: [(&str, &str); 6] = [
    ("logEvents", "Calls and mode changes (instantiation, initialization, FMU states, ...)"),
    ("logStatusWarning", "Messages with status Warning"),
    (
        "logStatusDiscard",
        "Messages with status Discard: a step the solver could not complete, state kept (always reported)",
    ),
    ("logStatusError", "Messages with status Error (always reported)"),
    ("logStatusFatal", "Messages with status Fatal (always reported)"),
    ("logAll", "Every message"),
];

/// Index of a category in [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Calls and mode changes.
    Events = 0,
    /// Warnings.
    Warning = 1,
    /// Discarded steps.
    Discard = 2,
    /// Errors.
    Error = 3,
    /// Fatal errors.
    Fatal = 4,
    /// Everything.
    All = 5,
}

/// Where log messages go: the master's callback, wrapped by the version layer.
pub trait Sink {
    /// Passes one message on (plain text, no format directives).
    fn emit(&self, status: Status, category: &str, message: &str);
}

/// The values a master sets and the model they build, at one moment.
struct Values<M: Model> {
    parameters: M::Parameters,
    inputs: M::Inputs,
    /// First time derivatives of the Real inputs (FMI 2.0 interpolation).
    rates: M::Inputs,
    start_time: f64,
    time: f64,
}

impl<M: Model> Values<M> {
    fn start(def: &'static M::Definition) -> Self {
        let inputs = M::default_inputs();
        let mut rates = inputs;
        for v in M::variables(def) {
            if let Kind::RealInput { set, .. } = &v.kind {
                set(&mut rates, 0.0);
            }
        }
        Self { parameters: M::default_parameters(def), inputs, rates, start_time: 0.0, time: 0.0 }
    }
}

impl<M: Model> Clone for Values<M> {
    fn clone(&self) -> Self {
        Self { parameters: self.parameters.clone(), ..*self }
    }
}

/// One instance.
pub struct Instance<M: Model> {
    /// What the model is made over.
    def: &'static M::Definition,
    sink: Box<dyn Sink>,
    categories: [bool; LOG_CATEGORIES.len()],
    mode: Mode,
    values: Values<M>,
    /// Built from the present parameters (`None`: not yet, or they changed).
    model: Option<M>,
    /// The stop time of the experiment, s, if the master defined one: no
    /// step may go past it. A setting of the experiment, not of the FMU
    /// state: restoring a state keeps it; reset clears it.
    stop_time: Option<f64>,
}

/// The variable of value reference `vr`.
pub fn variable<M: Model>(def: &'static M::Definition, vr: u32) -> Option<&'static Variable<M>> {
    M::variables(def).iter().find(|v| v.value_reference == vr)
}

/// Whether two parameter sets hold the same values bit for bit.
fn same_parameters<M: Model>(def: &'static M::Definition, a: &M::Parameters, b: &M::Parameters) -> bool {
    M::variables(def).iter().all(|v| match &v.kind {
        Kind::RealParameter { get, .. } => get(a).to_bits() == get(b).to_bits(),
        Kind::BooleanParameter { get, .. } => get(a) == get(b),
        _ => true,
    })
}

impl<M: Model> Instance<M> {
    /// A new instance of `def` at the start values.
    pub fn new(def: &'static M::Definition, sink: Box<dyn Sink>, logging_on: bool) -> Self {
        Self {
            def,
            sink,
            categories: [logging_on; LOG_CATEGORIES.len()],
            mode: Mode::Instantiated,
            values: Values::start(def),
            model: None,
            stop_time: None,
        }
    }

    /// What the model is made over.
    pub fn definition(&self) -> &'static M::Definition {
        self.def
    }

    /// Present mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Present time, s: the last communication point reached.
    pub fn time(&self) -> f64 {
        self.values.time
    }

    /// Sends a message to the master: discards, errors and fatal errors
    /// always, others when their category (or `logAll`) is on.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        let on =
            status >= Status::Discard || self.categories[category as usize] || self.categories[Category::All as usize];
        if on {
            self.sink.emit(status, LOG_CATEGORIES[category as usize].0, message);
        }
    }

    /// Logs an event (`logEvents`).
    pub fn event(&self, message: &str) {
        self.log(Status::Ok, Category::Events, message);
    }

    /// Logs `function: message` as an error, enters the Error mode.
    pub fn fail(&mut self, function: &str, message: &str) -> Status {
        self.log(Status::Error, Category::Error, &format!("{function}: {message}"));
        self.mode = Mode::Error;
        Status::Error
    }

    /// `SetDebugLogging`: no names sets every category.
    pub fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> Res {
        if names.is_empty() {
            self.categories = [on; LOG_CATEGORIES.len()];
        }
        for n in names {
            let i = LOG_CATEGORIES.iter().position(|(c, _)| c == n).ok_or_else(|| {
                let all: Vec<_> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                format!("unknown log category `{n}` (declared: {})", all.join(", "))
            })?;
            self.categories[i] = on;
        }
        Ok(Status::Ok)
    }

    /// Sets the start time and the stop time, if defined (FMI 2.0
    /// `fmi2SetupExperiment`, FMI 3.0 `fmi3EnterInitializationMode`): "if
    /// the environment tries to compute past stopTime the FMU has to return
    /// Error" (both standards), so [`Self::do_step`] refuses a step past it.
    pub fn set_experiment(&mut self, start: f64, stop: Option<f64>) -> Res {
        if !start.is_finite() {
            return Err(format!("start time {start} s is not finite"));
        }
        if let Some(stop) = stop.filter(|s| s.is_nan() || *s < start) {
            return Err(format!("stop time {stop} s is not at or after the start time {start} s"));
        }
        self.values.start_time = start;
        self.values.time = start;
        self.stop_time = stop;
        Ok(Status::Ok)
    }

    /// Enters the initialization mode.
    pub fn enter_initialization_mode(&mut self) -> Res {
        self.mode = Mode::InitializationMode;
        Ok(Status::Ok)
    }

    /// Builds the model from the parameters if it is not built for them yet
    /// (the model checks every value).
    fn model(&mut self) -> Res<&mut M> {
        if self.model.is_none() {
            self.model = Some(M::new(self.def, &self.values.parameters)?);
            self.event("model built from the parameters");
        }
        Ok(self.model.as_mut().expect("just built"))
    }

    /// Leaves the initialization mode: builds the model, ready to step.
    pub fn exit_initialization_mode(&mut self) -> Res {
        self.model()?;
        self.values.time = self.values.start_time;
        self.mode = Mode::Stepping;
        Ok(Status::Ok)
    }

    /// Terminates.
    pub fn terminate(&mut self) -> Res {
        self.mode = Mode::Terminated;
        Ok(Status::Ok)
    }

    /// Back to the state after instantiation (logging settings stay).
    pub fn reset(&mut self) -> Res {
        self.values = Values::start(self.def);
        self.model = None;
        self.stop_time = None;
        self.mode = Mode::Instantiated;
        Ok(Status::Ok)
    }

    /// Error unless parameters may be set now (they are fixed).
    fn parameter_settable(&self, name: &str) -> Res<()> {
        match self.mode {
            Mode::Instantiated | Mode::InitializationMode => Ok(()),
            _ => Err(format!("`{name}` is a fixed parameter: set it before leaving the initialization mode")),
        }
    }

    /// Sets Real variables.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Res {
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.settable(vr, "Real")?;
            match &v.kind {
                Kind::RealParameter { get, set, .. } => {
                    self.parameter_settable(v.name)?;
                    if get(&self.values.parameters).to_bits() != x.to_bits() {
                        set(&mut self.values.parameters, x);
                        self.model = None;
                    }
                }
                Kind::RealInput { set, .. } => {
                    if !x.is_finite() {
                        return Err(format!("input `{}` = {x} is not finite", v.name));
                    }
                    set(&mut self.values.inputs, x);
                }
                _ => return Err(format!("`{}` is not a Real variable", v.name)),
            }
        }
        Ok(Status::Ok)
    }

    /// Sets Boolean variables.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Res {
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.settable(vr, "Boolean")?;
            match &v.kind {
                Kind::BooleanParameter { get, set } => {
                    self.parameter_settable(v.name)?;
                    if get(&self.values.parameters) != x {
                        set(&mut self.values.parameters, x);
                        self.model = None;
                    }
                }
                Kind::BooleanInput { set, .. } => set(&mut self.values.inputs, x),
                _ => return Err(format!("`{}` is not a Boolean variable", v.name)),
            }
        }
        Ok(Status::Ok)
    }

    /// The variable `vr` if a master may set it.
    fn settable(&self, vr: u32, ty: &str) -> Res<&'static Variable<M>> {
        if vr == TIME_VALUE_REFERENCE {
            return Err("`time` is the independent variable: it cannot be set".into());
        }
        let v = variable::<M>(self.def, vr).ok_or_else(|| format!("no {ty} variable has value reference {vr}"))?;
        match &v.kind {
            Kind::RealOutput { .. } | Kind::BooleanOutput { .. } => {
                Err(format!("`{}` is an output: it cannot be set", v.name))
            }
            _ => Ok(v),
        }
    }

    /// Sets first time derivatives of Real inputs (FMI 2.0
    /// `fmi2SetRealInputDerivatives`): each holds until set again.
    pub fn set_input_rates(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Res {
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = variable::<M>(self.def, vr).ok_or_else(|| format!("no Real variable has value reference {vr}"))?;
            let Kind::RealInput { set, .. } = &v.kind else {
                return Err(format!("`{}` is not a continuous Real input", v.name));
            };
            if order != 1 {
                return Err(format!(
                    "derivative order {order} of `{}` refused: this FMU interpolates inputs linearly and takes the \
                     first derivative only (order 1)",
                    v.name
                ));
            }
            if !x.is_finite() {
                return Err(format!("derivative of `{}` = {x} is not finite", v.name));
            }
            set(&mut self.values.rates, x);
        }
        Ok(Status::Ok)
    }

    /// Reads Real variables (outputs from the model, built if needed).
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Res {
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            if vr == TIME_VALUE_REFERENCE {
                *o = self.values.time;
                continue;
            }
            let v = variable::<M>(self.def, vr).ok_or_else(|| format!("no Real variable has value reference {vr}"))?;
            *o = match &v.kind {
                Kind::RealParameter { get, .. } => get(&self.values.parameters),
                Kind::RealInput { get, .. } => get(&self.values.inputs),
                Kind::RealOutput { get, .. } => get(self.model()?),
                _ => return Err(format!("`{}` is not a Real variable", v.name)),
            };
        }
        Ok(Status::Ok)
    }

    /// Reads Boolean variables.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Res {
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            let v =
                variable::<M>(self.def, vr).ok_or_else(|| format!("no Boolean variable has value reference {vr}"))?;
            *o = match &v.kind {
                Kind::BooleanParameter { get, .. } => get(&self.values.parameters),
                Kind::BooleanInput { get, .. } => get(&self.values.inputs),
                Kind::BooleanOutput { get } => get(self.model()?),
                _ => return Err(format!("`{}` is not a Boolean variable", v.name)),
            };
        }
        Ok(Status::Ok)
    }

    /// One communication step from `t` (which must be the present time) of
    /// `h` seconds. The inputs are those set for `t`, with their
    /// derivatives. A step the model cannot complete is discarded: the state
    /// stays, the mode becomes [`Mode::StepFailed`].
    pub fn do_step(&mut self, t: f64, h: f64) -> Res {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("communication step size {h} s is not a positive finite number"));
        }
        let now = self.values.time;
        if !t.is_finite() || (t - now).abs() > 1e-9 * now.abs().max(1.0) + 1e-6 * h {
            return Err(format!("currentCommunicationPoint {t} s is not the FMU's time {now} s"));
        }
        if !(now + h).is_finite() {
            return Err(format!("a step of {h} s from {now} s ends beyond the largest time"));
        }
        // Past the stop time by more than the tolerance of a communication point.
        if let Some(stop) = self.stop_time.filter(|&s| now + h - s > 1e-9 * s.abs().max(1.0) + 1e-6 * h) {
            return Err(format!("a step of {h} s from {now} s goes past the stop time {stop} s"));
        }
        let (inputs, rates) = (self.values.inputs, self.values.rates);
        match self.model()?.step(h, &inputs, &rates) {
            Ok(()) => {
                self.values.time = now + h;
                Ok(Status::Ok)
            }
            Err(StepFailure::Discard(why)) => {
                self.log(
                    Status::Discard,
                    Category::Discard,
                    &format!(
                        "step from {now} s of {h} s discarded: {why}; the state is kept at {now} s: restore a saved \
                         state and retry with a smaller step or a smaller change of the inputs"
                    ),
                );
                self.mode = Mode::StepFailed;
                Ok(Status::Discard)
            }
            Err(StepFailure::Error(why)) => Err(why),
        }
    }

    /// The present state (`GetFMUstate`).
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            def: self.def,
            mode: self.mode,
            values: self.values.clone(),
            state: self.model.as_ref().map(|m| m.state()),
        }
    }

    /// Continues from a saved state, also one of another instance or
    /// process (`SetFMUstate`). The model is rebuilt when the parameters
    /// differ; it then continues bit for bit, as everything else is built
    /// from the parameters.
    pub fn restore(&mut self, s: &Snapshot<M>) -> Res {
        if layout_hash::<M>(s.def) != layout_hash::<M>(self.def) {
            return Err("the FMU state is of an instance with other variables (another rotor)".into());
        }
        if !same_parameters::<M>(self.def, &self.values.parameters, &s.values.parameters) {
            self.model = None;
        }
        self.values = s.values.clone();
        match &s.state {
            Some(bytes) => self.model()?.set_state(bytes)?,
            None => self.model = None,
        }
        self.mode = s.mode;
        self.event(&format!("FMU state restored: t = {} s", self.values.time));
        Ok(Status::Ok)
    }
}

/// A saved FMU state: mode, values, and the model's state bytes.
pub struct Snapshot<M: Model> {
    def: &'static M::Definition,
    mode: Mode,
    values: Values<M>,
    state: Option<Vec<u8>>,
}

impl<M: Model> Clone for Snapshot<M> {
    fn clone(&self) -> Self {
        Self { def: self.def, mode: self.mode, values: self.values.clone(), state: self.state.clone() }
    }
}

const SNAPSHOT_MAGIC: &[u8; 8] = b"FMUSTAT1";

/// A hash of the model's identifier and variables: a serialized state of
/// another model, or of another interface, is refused.
fn layout_hash<M: Model>(def: &'static M::Definition) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h = (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    eat(M::INFO.identifier.as_bytes());
    for v in M::variables(def) {
        eat(v.name.as_bytes());
        eat(&v.value_reference.to_le_bytes());
        eat(&[kind_code(&v.kind)]);
    }
    eat(&(M::state_bytes(def) as u64).to_le_bytes());
    h
}

fn kind_code<M: Model>(k: &Kind<M>) -> u8 {
    match k {
        Kind::RealParameter { .. } => 0,
        Kind::BooleanParameter { .. } => 1,
        Kind::RealInput { .. } => 2,
        Kind::BooleanInput { .. } => 3,
        Kind::RealOutput { .. } => 4,
        Kind::BooleanOutput { .. } => 5,
    }
}

impl<M: Model> Snapshot<M> {
    /// Size of [`Self::to_bytes`].
    pub fn bytes(&self) -> usize {
        Self::bytes_of(self.def)
    }

    fn bytes_of(def: &'static M::Definition) -> usize {
        let values: usize = M::variables(def)
            .iter()
            .map(|v| match v.kind {
                Kind::RealParameter { .. } => 8,
                Kind::RealInput { .. } => 16,
                Kind::BooleanParameter { .. } | Kind::BooleanInput { .. } => 1,
                _ => 0,
            })
            .sum();
        8 + 8 + 1 + 16 + values + 1 + M::state_bytes(def)
    }

    /// The portable byte form: little-endian doubles, no pointers.
    pub fn to_bytes(&self) -> Vec<u8> {
        let def = self.def;
        let mut out = Vec::with_capacity(Self::bytes_of(def));
        out.extend_from_slice(SNAPSHOT_MAGIC);
        out.extend_from_slice(&layout_hash::<M>(def).to_le_bytes());
        out.push(self.mode as u8);
        let v = &self.values;
        for x in [v.start_time, v.time] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        for var in M::variables(def) {
            match &var.kind {
                Kind::RealParameter { get, .. } => out.extend_from_slice(&get(&v.parameters).to_le_bytes()),
                Kind::BooleanParameter { get, .. } => out.push(get(&v.parameters) as u8),
                Kind::RealInput { get, .. } => {
                    out.extend_from_slice(&get(&v.inputs).to_le_bytes());
                    out.extend_from_slice(&get(&v.rates).to_le_bytes());
                }
                Kind::BooleanInput { get, .. } => out.push(get(&v.inputs) as u8),
                _ => {}
            }
        }
        match &self.state {
            Some(s) if s.len() == M::state_bytes(def) => {
                out.push(1);
                out.extend_from_slice(s);
            }
            _ => {
                out.push(0);
                out.resize(out.len() + M::state_bytes(def), 0);
            }
        }
        out
    }

    /// Back from [`Self::to_bytes`], checking every field.
    pub fn from_bytes(def: &'static M::Definition, b: &[u8]) -> Res<Self> {
        if b.len() != Self::bytes_of(def) {
            return Err(format!(
                "a serialized FMU state of this model is {} bytes, got {}",
                Self::bytes_of(def),
                b.len()
            ));
        }
        if &b[..8] != SNAPSHOT_MAGIC || b[8..16] != layout_hash::<M>(def).to_le_bytes() {
            return Err("the bytes are not a serialized FMU state of this model (header mismatch)".into());
        }
        let mode = match b[16] {
            0 => Mode::Instantiated,
            1 => Mode::InitializationMode,
            2 => Mode::Stepping,
            3 => Mode::StepFailed,
            4 => Mode::Terminated,
            m => return Err(format!("mode {m} in the serialized FMU state is not a mode a state is saved in")),
        };
        let mut r = Reader { b, at: 17 };
        let mut values = Values::<M>::start(def);
        values.start_time = r.real("the start time", true)?;
        values.time = r.real("the time", true)?;
        for var in M::variables(def) {
            match &var.kind {
                // Parameters are checked when the model is built from them.
                Kind::RealParameter { set, .. } => set(&mut values.parameters, r.real(var.name, false)?),
                Kind::RealInput { set, .. } => {
                    set(&mut values.inputs, r.real(var.name, true)?);
                    set(&mut values.rates, r.real(var.name, true)?);
                }
                Kind::BooleanParameter { set, .. } => set(&mut values.parameters, r.boolean()?),
                Kind::BooleanInput { set, .. } => set(&mut values.inputs, r.boolean()?),
                _ => {}
            }
        }
        let state = r.boolean()?.then(|| b[r.at..].to_vec());
        Ok(Self { def, mode, values, state })
    }
}

/// Reads a serialized FMU state field by field.
struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn real(&mut self, what: &str, finite: bool) -> Res<f64> {
        let x = f64::from_le_bytes(self.b[self.at..self.at + 8].try_into().expect("8 bytes"));
        self.at += 8;
        if finite && !x.is_finite() {
            return Err(format!("`{what}` = {x} in the serialized FMU state is not finite"));
        }
        Ok(x)
    }

    fn boolean(&mut self) -> Res<bool> {
        let x = self.b[self.at];
        self.at += 1;
        match x {
            0 | 1 => Ok(x == 1),
            _ => Err(format!("Boolean byte {x} in the serialized FMU state is neither 0 nor 1")),
        }
    }
}
