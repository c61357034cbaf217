//! What the FMI 2.0 and FMI 3.0 call-sequence fuzzers share: the log the
//! FMU writes to, the variables of a model description, the Co-Simulation
//! states an instance is tracked in, the report, and the sequence driver
//! with the argument generators and checks of the functions both versions
//! have (debug logging, Real/Float64 and Boolean get/set, FMU states and
//! their serialization, the communication step).
//!
//! A version ([`crate::fmi2`], [`crate::fmi3`]) implements [`Fmi`]: its
//! function names, its allowed-states table ([`Fmi::rule`]), its status
//! rules, its instantiation, the functions only it has, and a plain master
//! API (instantiate, initialize, step, FMU states) through which the shared
//! code calls the library.
//!
//! Each call is checked:
//!
//! * the status is legal for the call ([`Fmi::legal`]);
//! * a call the standard does not allow in the instance's state, a call
//!   the capability flags rule out, and a call with an argument that cannot
//!   be right returns `Error`; one that succeeds instead is counted as
//!   *lenient*;
//! * an `Error` is logged exactly once, with status `Error`, naming the
//!   function; a call that succeeds logs no error; a `Discard` is logged;
//! * every output read with `OK` is finite, and so are the out-arguments a
//!   version checks;
//! * a serialized FMU state, of this library or of the other FMI version's
//!   (the two FMUs share one format), is accepted unchanged and restored in
//!   the mode it was saved in; every accepted blob, mutated or not, is
//!   *probed*: restored into a fresh instance, whose next step is finite or
//!   returns `Discard` or `Error`;
//! * nothing crashes (a crash ends the process: the last case printed on
//!   stderr names it) and nothing hangs (the watchdog).

// Every `unsafe fn` here calls the library with pointers that are NULL or
// valid for what the C function reads or writes; the one contract is stated
// on `Fmi`, not repeated on each.
#![allow(clippy::missing_safety_doc)]

use rand::rngs::StdRng;
use rand::RngExt;
use std::collections::{BTreeMap, BTreeSet};
use std::ffi::{c_char, c_void, CStr};
use std::path::Path;
use std::ptr;
use std::sync::Mutex;
use std::time::Duration;

use crate::cases::{any_double, guarded, log_uniform, rng, special, Findings};
use crate::watchdog::Watchdog;

/// A status as the C functions return it (the same numbers in both versions).
pub type Code = u32;
/// `fmi2OK`, `fmi3OK`.
pub const OK: Code = 0;
/// `…Warning`.
pub const WARNING: Code = 1;
/// `…Discard`.
pub const DISCARD: Code = 2;
/// `…Error`.
pub const ERROR: Code = 3;

/// An instance or FMU state handle (`fmi2Component`, `fmi3Instance`,
/// `fmi2FMUstate`, `fmi3FMUState`).
pub type Handle = *mut c_void;

// ------------------------------------------------------------------ the log

/// One message the FMU sent: (the key naming the instance, status, message).
pub type LogEntry = (String, Code, String);

static LOG: Mutex<Vec<LogEntry>> = Mutex::new(Vec::new());

/// Records a message of the instance `key` (its name in FMI 2.0, its
/// `instanceEnvironment` in FMI 3.0).
pub fn log_message(key: String, status: Code, message: String) {
    LOG.lock().unwrap_or_else(|e| e.into_inner()).push((key, status, message));
}

/// The messages since the last call.
pub fn take_log() -> Vec<LogEntry> {
    std::mem::take(&mut *LOG.lock().unwrap_or_else(|e| e.into_inner()))
}

// ---------------------------------------------------------------- the model

/// What a variable is, from the model description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// The independent variable (time): read, never set.
    Independent,
    /// An input (settable while stepping).
    Input,
    /// An output.
    Output,
    /// A fixed parameter (settable before the end of initialization).
    Parameter,
    /// Anything else.
    Other,
}

/// The variables of a model description by type: (value reference, causality).
#[derive(Clone, Debug, Default)]
pub struct Variables {
    /// FMI 2.0 `Real`, FMI 3.0 `Float64`.
    pub reals: Vec<(u32, Causality)>,
    /// `Boolean`.
    pub booleans: Vec<(u32, Causality)>,
}

impl Variables {
    /// The value references of the Real outputs.
    pub fn real_outputs(&self) -> Vec<u32> {
        self.reals.iter().filter(|(_, c)| *c == Causality::Output).map(|(v, _)| *v).collect()
    }

    /// The value reference of the first Real input, if any.
    pub fn real_input(&self) -> Option<u32> {
        self.reals.iter().find(|(_, c)| *c == Causality::Input).map(|(v, _)| *v)
    }

    /// The value reference of the independent variable, if any.
    pub fn independent(&self) -> Option<u32> {
        self.reals.iter().find(|(_, c)| *c == Causality::Independent).map(|(v, _)| *v)
    }
}

/// A model description: its text, read once, and its variables (FMI 2.0
/// `<ScalarVariable>` with a typed child, FMI 3.0 typed elements, both
/// under `<ModelVariables>`).
pub struct Description {
    /// The XML.
    pub xml: String,
    /// Its variables.
    pub variables: Variables,
}

impl Description {
    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self, String> {
        let xml = std::fs::read_to_string(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
        let doc = roxmltree::Document::parse(&xml).map_err(|e| format!("parsing the model description: {e}"))?;
        let mut variables = Variables::default();
        let list = doc.descendants().find(|n| n.has_tag_name("ModelVariables")).ok_or("no <ModelVariables>")?;
        for v in list.children().filter(|n| n.is_element()) {
            let vr: u32 = v.attribute("valueReference").and_then(|s| s.parse().ok()).ok_or("bad valueReference")?;
            let causality = match v.attribute("causality") {
                Some("independent") => Causality::Independent,
                Some("input") => Causality::Input,
                Some("output") => Causality::Output,
                Some("parameter") => Causality::Parameter,
                _ => Causality::Other,
            };
            let ty = if v.has_tag_name("ScalarVariable") {
                v.children().find(|c| c.is_element()).map(|c| c.tag_name().name())
            } else {
                Some(v.tag_name().name())
            };
            match ty {
                Some("Real" | "Float64") => variables.reals.push((vr, causality)),
                Some("Boolean") => variables.booleans.push((vr, causality)),
                _ => {}
            }
        }
        drop(doc);
        Ok(Self { xml, variables })
    }

    /// An attribute of the root element or of the first element `tag`.
    pub fn attribute(&self, tag: Option<&str>, name: &str) -> Option<String> {
        let doc = roxmltree::Document::parse(&self.xml).ok()?;
        let node = match tag {
            None => doc.root_element(),
            Some(t) => doc.descendants().find(|n| n.has_tag_name(t))?,
        };
        node.attribute(name).map(str::to_string)
    }
}

/// The functions of `names` that `library` exports (looked up by name, as
/// a master does).
pub fn exported(library: &Path, names: &[&'static str]) -> Result<Vec<&'static str>, String> {
    // SAFETY: loading a shared library runs its initialisers; the FMU's are its own.
    let lib =
        unsafe { libloading::Library::new(library) }.map_err(|e| format!("loading {}: {e}", library.display()))?;
    // SAFETY: the symbols are only looked up, never called through this handle.
    Ok(names.iter().copied().filter(|n| unsafe { lib.get::<*const c_void>(n.as_bytes()) }.is_ok()).collect())
}

// -------------------------------------------------------- the state machine

/// The Co-Simulation states an instance can be in; FMI 2.0 and FMI 3.0
/// name them differently ([`St::name`]) but have the same ones here (this
/// FMU offers neither event nor configuration mode).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum St {
    /// After instantiation or reset.
    Instantiated,
    /// Between enter and exit initialization mode.
    InitializationMode,
    /// FMI 2.0 `stepComplete`, FMI 3.0 Step Mode.
    Stepping,
    /// After a step returned `Discard`: FMI 2.0 `stepFailed`, FMI 3.0
    /// Step Discarded.
    StepFailed,
    /// After terminate.
    Terminated,
    /// After an `Error`.
    Error,
    /// Set from a state whose mode the fuzzer cannot know (deserialized
    /// from mutated bytes): no state-dependent expectation until a reset.
    Unknown,
}

impl St {
    /// The state's name in FMI `version` (2 or 3).
    pub fn name(self, version: u8) -> &'static str {
        match (self, version) {
            (St::Stepping, 2) => "StepComplete",
            (St::Stepping, _) => "StepMode",
            (St::StepFailed, 2) => "StepFailed",
            (St::StepFailed, _) => "StepDiscarded",
            (St::Instantiated, _) => "Instantiated",
            (St::InitializationMode, _) => "InitializationMode",
            (St::Terminated, _) => "Terminated",
            (St::Error, _) => "Error",
            (St::Unknown, _) => "Unknown",
        }
    }
}

/// The states a live instance can be in (and be driven to).
pub const STATES: [St; 6] =
    [St::Instantiated, St::InitializationMode, St::Stepping, St::StepFailed, St::Terminated, St::Error];

/// What the standard says of a function in a state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// Allowed (the call may still be refused for its arguments).
    Allowed,
    /// Not allowed: the FMU must return `Error`.
    Refused,
    /// The standard does not settle it: no expectation.
    Either,
}

// ---------------------------------------------------------- one version

/// What the fuzzer knows of a library, whatever its FMI version.
#[derive(Debug, Default)]
pub struct Common {
    /// The functions the fuzzer calls that the library exports.
    pub exported: Vec<&'static str>,
    /// The variables of its model description.
    pub variables: Variables,
    /// Serialized FMU states of short runs of this library and of the
    /// other FMI version's (see [`harvest`]), mutated and deserialized
    /// besides the states of the sequences.
    pub pool: Vec<Blob>,
}

/// One FMI version's side of the fuzzer.
///
/// # Safety
/// The `unsafe fn`s call the library: their pointer arguments are NULL or
/// valid for what the C function reads or writes.
pub trait Fmi: Sized {
    /// `2` or `3`.
    const VERSION: u8;
    /// The function that instantiates for Co-Simulation.
    const INSTANTIATE: &'static str;
    /// The names of the statuses, for the report.
    const STATUS_LEGEND: &'static str;
    /// The names of the functions the plain API's `enter_initialization`,
    /// `exit_initialization`, `set_reals`, `step` and `terminate` call.
    const PLAIN: [&'static str; 5];
    /// Whether odd cases are *targeted*: they drive a good instance along
    /// the standard's path to a state and call one function there, so that
    /// every function is called in every state however rare the state is
    /// for random calls (cycling through the pairs case by case).
    const TARGETED: bool = false;

    /// Loads `library` (by symbol name) and reads `model_description`;
    /// `resources` is the FMU's resources folder, passed to every
    /// instantiation meant to succeed (a rotor file's FMU reads its rotor
    /// there; `None`: the FMU needs none).
    fn load(library: &Path, model_description: &Path, resources: Option<&Path>) -> Result<Self, String>;
    /// What the fuzzer knows of the library.
    fn common(&self) -> &Common;
    /// The same, to add the pool.
    fn common_mut(&mut self) -> &mut Common;
    /// The allowed-states table.
    fn rule(f: &str, s: St) -> Rule;
    /// Whether `status` is legal as a return of `f`.
    fn legal(f: &str, status: Code) -> bool;
    /// The usual next calls from `s` (half the calls follow them, so that
    /// sequences get deep: stepping, discards, states at speed).
    fn path(s: St) -> &'static [&'static str];
    /// Whether `f` instantiates.
    fn instantiates(f: &str) -> bool;
    /// Whether `f` takes an array with a length (so the length can
    /// disagree with a NULL array).
    fn takes_array(f: &str) -> bool;
    /// For a function without an instance that returns a static string:
    /// the string and what it must be.
    fn static_string(&self, f: &str) -> Option<(*const c_char, &'static str)>;
    /// An instantiation with random arguments.
    fn instantiate(s: &mut Sequence<Self>, report: &mut Report, f: &'static str);
    /// The call `c.f` of a function only this version has, or whose
    /// arguments differ between the versions, with its arguments generated
    /// and its expectation recorded in `c`: its status.
    unsafe fn body(s: &mut Sequence<Self>, report: &mut Report, c: &mut Call) -> Code;

    // The plain master API, for the functions both versions share.
    /// `FreeInstance`.
    unsafe fn free_instance(&self, c: Handle);
    /// `SetDebugLogging`.
    unsafe fn set_debug_logging(&self, c: Handle, on: bool, n: usize, categories: *const *const c_char) -> Code;
    /// `GetFMUstate`.
    unsafe fn get_state(&self, c: Handle, out: *mut Handle) -> Code;
    /// `SetFMUstate`.
    unsafe fn set_state(&self, c: Handle, s: Handle) -> Code;
    /// `FreeFMUstate`.
    unsafe fn free_state(&self, c: Handle, s: *mut Handle) -> Code;
    /// `SerializedFMUstateSize`.
    unsafe fn state_size(&self, c: Handle, s: Handle, size: *mut usize) -> Code;
    /// `SerializeFMUstate`.
    unsafe fn serialize(&self, c: Handle, s: Handle, bytes: *mut u8, size: usize) -> Code;
    /// `DeSerializeFMUstate`.
    unsafe fn deserialize(&self, c: Handle, bytes: *const u8, size: usize, out: *mut Handle) -> Code;
    /// A Co-Simulation instance with good arguments and a logger, whose
    /// messages carry `key`.
    unsafe fn plain_instance(&self, key: usize) -> (Handle, String);
    /// Enter initialization mode (FMI 2.0: after `fmi2SetupExperiment`), start time 0.
    unsafe fn enter_initialization(&self, c: Handle) -> Code;
    /// Exit initialization mode.
    unsafe fn exit_initialization(&self, c: Handle) -> Code;
    /// `SetReal` / `SetFloat64` with valid arrays.
    unsafe fn set_reals(&self, c: Handle, vrs: &[u32], values: &[f64]) -> Code;
    /// `GetReal` / `GetFloat64` with valid arrays.
    unsafe fn get_reals(&self, c: Handle, vrs: &[u32], out: &mut [f64]) -> Code;
    /// `DoStep` from `t` of `h` with valid out-arguments.
    unsafe fn step(&self, c: Handle, t: f64, h: f64) -> Code;
    /// `Terminate`.
    unsafe fn terminate(&self, c: Handle) -> Code;
}

/// Implements the plain master API functions that call one C function with
/// the same arguments (cast to the version's types) in both versions:
/// `method(arguments) -> result = C function;`.
#[macro_export]
#[doc(hidden)]
macro_rules! forward_to_library {
    ($($method:ident($($a:ident: $t:ty),*) $(-> $r:ty)? = $f:ident;)*) => {$(
        unsafe fn $method(&self, $($a: $t),*) $(-> $r)? {
            // SAFETY: the caller's, as the trait states.
            unsafe { self.lib.$f($($a as _),*) }
        }
    )*};
}

// ---------------------------------------------------------------- a sequence

/// An instance of the sequence, as the fuzzer tracks it.
pub struct Instance {
    /// Its handle.
    pub c: Handle,
    /// What its log messages carry.
    pub key: String,
    /// Its state per the standard.
    pub state: St,
    /// Its time: the last communication point reached.
    pub time: f64,
    /// The stop time of its experiment, if defined.
    pub stop: Option<f64>,
    /// Whether it has a logger.
    pub logger: bool,
}

impl Instance {
    /// A new instance (`c` may be NULL: refused).
    pub fn new(c: Handle, key: String, logger: bool) -> Self {
        Self { c, key, state: St::Instantiated, time: 0.0, stop: None, logger }
    }
}

/// A saved FMU state: its handle, and the mode and time it holds.
pub struct Saved {
    handle: Handle,
    state: St,
    time: f64,
}

/// A serialized FMU state and the mode and time it holds.
#[derive(Clone, Debug)]
pub struct Blob {
    /// The FMI version of the library that wrote it.
    pub version: u8,
    /// The bytes.
    pub bytes: Vec<u8>,
    /// The mode of the state.
    pub state: St,
    /// Its time, s.
    pub time: f64,
}

/// What was done to serialized FMU states, and what the probes found.
#[derive(Debug, Default)]
pub struct StateBytes {
    /// `DeserializeFMUstate` calls with bytes (not a NULL pointer).
    pub deserialized: u64,
    /// Of those, accepted.
    pub accepted: u64,
    /// Blobs of the other FMI version deserialized, and accepted.
    pub foreign: (u64, u64),
    /// Random bytes (mutated or not).
    pub random: u64,
    /// Real blobs changed by the fuzzer (a bit, a truncation, a special double).
    pub mutated: u64,
    /// Probes of accepted blobs by outcome.
    pub probes: BTreeMap<&'static str, u64>,
    /// Calls the probes made.
    pub probe_calls: u64,
    /// A valid serialized state refused; a restored state whose step is not
    /// finite, or whose mode is not the one saved.
    pub findings: Findings,
}

/// The outcome of a run.
#[derive(Debug, Default)]
pub struct Report {
    /// `fmi2` or `fmi3`.
    pub version: &'static str,
    /// The status names.
    pub legend: &'static str,
    /// Sequences run.
    pub sequences: u64,
    /// Calls made, by function.
    pub calls: BTreeMap<&'static str, u64>,
    /// Statuses returned, by function and status.
    pub statuses: BTreeMap<(&'static str, Code), u64>,
    /// The states each function taking an instance was called in (on a
    /// live instance in a known state); every exported one to start with.
    pub coverage: BTreeMap<&'static str, BTreeSet<St>>,
    /// A status that is not legal for its call.
    pub illegal_status: Findings,
    /// A call that should have returned `Error` and succeeded, by
    /// function, state and reason.
    pub lenient: BTreeMap<String, Findings>,
    /// An error not logged exactly once with status `Error` and the
    /// function's name, or a success that logged an error, or an
    /// unlogged discard.
    pub logging: Findings,
    /// A NaN or infinite output read with `OK`.
    pub non_finite: Findings,
    /// An out-argument not written, or wrong (FMI 3.0 `fmi3DoStep`).
    pub out_arguments: Findings,
    /// A panic in the fuzzer's own code (a bug of the fuzzer or a Rust
    /// panic that unwound out of the FMU).
    pub panics: Findings,
    /// An instantiation returning an instance for bad arguments, or NULL
    /// for good ones.
    pub instantiate: Findings,
    /// Serialized states and their probes.
    pub states: StateBytes,
}

impl Report {
    fn new<V: Fmi>(fmu: &V) -> Self {
        let coverage = (fmu.common().exported.iter())
            .filter(|&&f| !V::instantiates(f) && fmu.static_string(f).is_none())
            .map(|&f| (f, BTreeSet::new()))
            .collect();
        Self {
            version: if V::VERSION == 2 { "fmi2" } else { "fmi3" },
            legend: V::STATUS_LEGEND,
            coverage,
            ..Self::default()
        }
    }

    /// Calls made.
    pub fn total_calls(&self) -> u64 {
        self.calls.values().sum()
    }

    /// Whether nothing broke: no illegal status, no NaN output or wrong
    /// out-argument, no panic, no instance for bad arguments nor NULL for
    /// good ones, no state-bytes finding (a crash or a hang ends the
    /// process). With `strict`, also no logging finding and no leniency.
    pub fn clean(&self, strict: bool) -> bool {
        let hard = self.illegal_status.count
            + self.non_finite.count
            + self.out_arguments.count
            + self.panics.count
            + self.instantiate.count
            + self.states.findings.count;
        let conformance = self.logging.count + self.lenient.values().map(|f| f.count).sum::<u64>();
        hard == 0 && (!strict || conformance == 0)
    }

    /// Prints the report.
    pub fn print(&self) {
        println!("{}: {} sequences, {} calls", self.version, self.sequences, self.total_calls());
        let mut by_status: BTreeMap<Code, u64> = BTreeMap::new();
        for ((_, s), n) in &self.statuses {
            *by_status.entry(*s).or_default() += n;
        }
        println!("  statuses ({}): {by_status:?}", self.legend);
        println!("  calls by function: {:?}", self.calls);
        let states = STATES;
        let covered: usize = self.coverage.values().map(BTreeSet::len).sum();
        println!(
            "  functions × states called (a live instance in each of the {} states): {covered} of {}",
            states.len(),
            self.coverage.len() * states.len()
        );
        let short: Vec<_> = self.coverage.iter().filter(|(_, s)| s.len() < states.len()).collect();
        if short.len() > 10 {
            println!("    {} functions not called in every state (a short run)", short.len());
        } else {
            for (f, seen) in short {
                println!("    {f} never in {:?}", states.iter().filter(|s| !seen.contains(s)).collect::<Vec<_>>());
            }
        }
        self.illegal_status.print("illegal statuses");
        self.logging.print("logging findings");
        self.non_finite.print("NaN or infinite outputs");
        self.out_arguments.print("out-arguments not written or wrong");
        self.panics.print("panics");
        self.instantiate.print("instantiation findings");
        let s = &self.states;
        println!(
            "  serialized states: {} deserialized ({} random, {} mutated, {} of the other FMI version), {} accepted \
             ({} of the other version); probes {:?} in {} calls",
            s.deserialized, s.random, s.mutated, s.foreign.0, s.accepted, s.foreign.1, s.probes, s.probe_calls
        );
        s.findings.print("state findings (valid bytes refused, a restored state not finite or in another mode)");
        let lenient: u64 = self.lenient.values().map(|f| f.count).sum();
        println!("  lenient (accepted where the standard or the capability flags call for Error): {lenient}");
        for (what, f) in &self.lenient {
            println!("    {what}: {} (first: case {})", f.count, f.first.first().map_or(0, |x| x.case));
        }
    }
}

/// One call being made: the function, the instance, the arguments every
/// call draws, and what it expects.
pub struct Call {
    /// The function.
    pub f: &'static str,
    /// The instance (index in the sequence), `None` for a NULL handle.
    pub i: Option<usize>,
    /// Its handle (NULL if none).
    pub c: Handle,
    /// Its state.
    pub state: St,
    /// The array length of the call (0–4).
    pub n: usize,
    /// Whether the arrays are NULL (with `n > 0`).
    pub null_array: bool,
    /// `Some(reason)` when only `Error` is right.
    pub expect: Option<String>,
}

impl Call {
    /// Only `Error` is right, for `why` (the first reason counts).
    pub fn refuse(&mut self, why: &str) {
        if self.expect.is_none() {
            self.expect = Some(why.to_string());
        }
    }
}

/// One sequence's generator, instances, states and the calls so far.
pub struct Sequence<'a, V: Fmi> {
    /// The library under test.
    pub fmu: &'a V,
    /// The generator.
    pub r: StdRng,
    /// A second generator, for draws added after regression cases were
    /// kept: the kept `(seed, case)` pairs stay the sequences they were.
    pub extra: StdRng,
    /// The case.
    pub case: u64,
    /// Live instances.
    pub instances: Vec<Instance>,
    saved: Vec<Saved>,
    blobs: Vec<Blob>,
    pub(crate) trace: Vec<String>,
    /// A buffer that is no FMU state nor instance (a foreign pointer).
    pub foreign: Box<[u64; 16]>,
    /// A state to probe after the present call is checked.
    probe: Option<(usize, Option<St>)>,
    /// Keys handed to instances so far (FMI 3.0 `instanceEnvironment`).
    pub keys: usize,
}

impl<'a, V: Fmi> Sequence<'a, V> {
    fn new(fmu: &'a V, seed: u64, case: u64) -> Self {
        Self {
            fmu,
            r: rng(seed, case),
            extra: rng(seed ^ 0x5EED_0FE4_7A00, case),
            case,
            instances: Vec::new(),
            saved: Vec::new(),
            blobs: Vec::new(),
            trace: Vec::new(),
            foreign: Box::new([0; 16]),
            probe: None,
            keys: 0,
        }
    }

    /// The calls so far.
    pub fn what(&self) -> String {
        self.trace.join("; ")
    }

    /// Checks one call's status and log against what it expects.
    pub fn check(
        &mut self,
        report: &mut Report,
        f: &'static str,
        i: Option<usize>,
        status: Code,
        expect: Option<String>,
    ) {
        *report.calls.entry(f).or_default() += 1;
        *report.statuses.entry((f, status)).or_default() += 1;
        self.trace.push(format!("{f} -> {status}"));
        let log = take_log();
        let (key, state, logger) = match i {
            Some(i) => (self.instances[i].key.clone(), self.instances[i].state, self.instances[i].logger),
            None => (String::new(), St::Unknown, false),
        };
        let state_name = state.name(V::VERSION);
        if !V::legal(f, status) {
            report.illegal_status.add(self.case, format!("{f} returned {status} in {state_name}: {}", self.what()));
        }
        if let (Some(reason), OK | WARNING) = (&expect, status) {
            report.lenient.entry(format!("{f} in {state_name}: {reason}")).or_default().add(self.case, self.what());
        }
        if i.is_none() || !logger {
            return;
        }
        let errors: Vec<&String> = log.iter().filter(|(n, s, _)| *n == key && *s == ERROR).map(|(_, _, m)| m).collect();
        let discards = log.iter().filter(|(n, s, _)| *n == key && *s == DISCARD).count();
        match status {
            ERROR if errors.len() != 1 || !errors[0].contains(f) => report
                .logging
                .add(self.case, format!("{f} returned Error with error messages {errors:?}: {}", self.what())),
            OK | WARNING if !errors.is_empty() => {
                report.logging.add(self.case, format!("{f} succeeded but logged errors {errors:?}: {}", self.what()))
            }
            DISCARD if discards == 0 => {
                report.logging.add(self.case, format!("{f} returned Discard without a message: {}", self.what()))
            }
            _ => {}
        }
    }

    /// The state after a call of `f` on instance `i` that returned `status`
    /// (the names after the `fmi2`/`fmi3` prefix are the same in both).
    fn transition(&mut self, f: &str, i: usize, status: Code) {
        let inst = &mut self.instances[i];
        inst.state = match (status, &f[4..]) {
            (ERROR, _) => St::Error,
            (OK | WARNING, "EnterInitializationMode") => St::InitializationMode,
            (OK | WARNING, "ExitInitializationMode") => St::Stepping,
            (OK | WARNING, "Terminate") => St::Terminated,
            (OK | WARNING, "Reset") => {
                inst.time = 0.0;
                inst.stop = None;
                St::Instantiated
            }
            (OK | WARNING, "DoStep") => St::Stepping,
            (DISCARD, "DoStep") => St::StepFailed,
            _ => inst.state,
        };
    }

    fn pick_instance(&mut self) -> Option<usize> {
        (!self.instances.is_empty()).then(|| self.r.random_range(0..self.instances.len()))
    }

    /// Records an instantiation (variant `variant`, `good` when its
    /// arguments were right, `None` when the standard leaves it open) that
    /// returned `inst.c`.
    pub fn instantiated(
        &mut self,
        report: &mut Report,
        f: &'static str,
        variant: u32,
        good: Option<bool>,
        inst: Instance,
    ) {
        let null = inst.c.is_null();
        *report.calls.entry(f).or_default() += 1;
        self.trace.push(format!("{f}(variant {variant}) -> {}", if null { "NULL" } else { "instance" }));
        let log = take_log();
        if good == Some(null) {
            report.instantiate.add(self.case, format!("variant {variant}: {}", self.what()));
        }
        if null && inst.logger && good == Some(false) && log.iter().filter(|(_, s, _)| *s == ERROR).count() != 1 {
            report.logging.add(self.case, format!("a refused {f} logged {log:?}: {}", self.what()));
        }
        if !null {
            self.instances.push(inst);
        }
    }

    /// A value reference: known (of the given causality if any) or unknown.
    fn vr(&mut self, reals: bool) -> (u32, Option<Causality>) {
        let vars = &self.fmu.common().variables;
        let table = if reals { &vars.reals } else { &vars.booleans };
        if self.r.random_bool(0.8) && !table.is_empty() {
            let (vr, c) = table[self.r.random_range(0..table.len())];
            (vr, Some(c))
        } else {
            let vr = if self.r.random_bool(0.5) { self.r.random() } else { self.r.random_range(0..300) };
            (vr, table.iter().find(|(v, _)| *v == vr).map(|(_, c)| *c))
        }
    }

    /// A speed or parameter value: mostly plausible, sometimes anything.
    fn real_value(&mut self) -> f64 {
        match self.r.random_range(0..10) {
            0..6 => self.r.random_range(-2100.0..2100.0),
            6..8 => special(&mut self.r),
            _ => any_double(&mut self.r),
        }
    }

    /// A targeted start (see [`Fmi::TARGETED`]): a good instance with a
    /// logger, driven to `target` (enter and exit initialization; a jump of
    /// the input to 1e9 rad/s and a 1 ms step, which is discarded;
    /// terminate; or a refused call), then `f` called on it.
    fn targeted(&mut self, report: &mut Report, target: St, f: &'static str) {
        self.trace.push(format!("targeted: {f} in {}", target.name(V::VERSION)));
        self.keys += 1;
        // SAFETY: good arguments.
        let (c, key) = unsafe { self.fmu.plain_instance(self.keys) };
        self.instantiated(report, V::INSTANTIATE, 0, Some(true), Instance::new(c, key, true));
        if c.is_null() {
            return;
        }
        let i = self.instances.len() - 1;
        let fmu = self.fmu;
        let [enter, exit, set, step, terminate] = V::PLAIN;
        let input = fmu.common().variables.real_input();
        // SAFETY: a live instance, valid arrays.
        unsafe {
            if target != St::Instantiated {
                self.made(report, enter, i, fmu.enter_initialization(c), None);
            }
            if !matches!(target, St::Instantiated | St::InitializationMode) {
                self.made(report, exit, i, fmu.exit_initialization(c), None);
            }
            match (target, input) {
                (St::StepFailed, Some(u)) => {
                    self.made(report, set, i, fmu.set_reals(c, &[u], &[1e9]), None);
                    self.made(report, step, i, fmu.step(c, 0.0, 1e-3), None);
                }
                (St::Terminated, _) => self.made(report, terminate, i, fmu.terminate(c), None),
                (St::Error, _) => {
                    let refused = Some("not allowed in this state".to_string());
                    self.made(report, enter, i, fmu.enter_initialization(c), refused);
                }
                _ => {}
            }
        }
        self.call(report, Some((f, i)));
    }

    /// Checks a call the fuzzer made to drive instance `i`, and follows
    /// its state.
    fn made(&mut self, report: &mut Report, f: &'static str, i: usize, status: Code, expect: Option<String>) {
        self.check(report, f, Some(i), status, expect);
        self.transition(f, i, status);
    }

    /// Calls one random function on a random instance (or NULL), or the
    /// `forced` function on the instance of that index.
    fn call(&mut self, report: &mut Report, forced: Option<(&'static str, usize)>) {
        if let Some((f, i)) = forced {
            return self.call_on(report, f, Some(i));
        }
        let Some(f) = self.pick_function(report) else { return };
        let null_component = self.instances.is_empty() || self.r.random_bool(0.03);
        let i = if null_component { None } else { self.pick_instance() };
        self.call_on(report, f, i);
    }

    /// A random function: half the time one of the usual path's from the
    /// state of the first instance. An instantiation or a function without
    /// instance is made here (`None`).
    fn pick_function(&mut self, report: &mut Report) -> Option<&'static str> {
        let exported = &self.fmu.common().exported;
        let mut f: &'static str = exported[self.r.random_range(0..exported.len())];
        if let (true, Some(inst)) = (self.r.random_bool(0.5), self.instances.first()) {
            let path = V::path(inst.state);
            let pick = path[self.r.random_range(0..path.len())];
            if exported.contains(&pick) {
                f = pick;
            }
        }
        if V::instantiates(f) {
            V::instantiate(self, report, f);
            return None;
        }
        if let Some((s, want)) = self.fmu.static_string(f) {
            // SAFETY: a static NUL-terminated string or NULL.
            let text = (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned());
            *report.calls.entry(f).or_default() += 1;
            if text.as_deref() != Some(want) {
                report.illegal_status.add(self.case, format!("{f} returned {text:?}, not {want:?}"));
            }
            return None;
        }
        Some(f)
    }

    /// Calls `f` on instance `i` (`None`: a NULL handle) with random
    /// arguments, checks it, and follows the state it leaves.
    fn call_on(&mut self, report: &mut Report, f: &'static str, i: Option<usize>) {
        let state = i.map_or(St::Unknown, |i| self.instances[i].state);
        let mut call = Call {
            f,
            i,
            c: i.map_or(ptr::null_mut(), |i| self.instances[i].c),
            state,
            n: 0,
            null_array: false,
            expect: None,
        };
        if i.is_some() && state != St::Unknown {
            report.coverage.entry(f).or_default().insert(state);
        }
        if i.is_none() {
            call.refuse("NULL instance");
        } else if state != St::Unknown && V::rule(f, state) == Rule::Refused {
            call.refuse("not allowed in this state");
        }
        call.n = self.r.random_range(0..=4usize);
        call.null_array = call.n > 0 && self.r.random_bool(0.05) && V::takes_array(f);
        if call.null_array {
            call.refuse("NULL array with a length");
        }
        let empty = V::takes_array(f) && call.n == 0;
        // SAFETY: the calls pass arrays of at least `n` elements or NULL,
        // valid or NULL out-pointers, and FMU states that are live handles
        // of this library, NULL, or the foreign buffer. The functions both
        // versions have with the same arguments are made here, the others
        // by the version (the names differ in case: `fmi2GetFMUstate`,
        // `fmi3GetFMUState`).
        let status = unsafe {
            match f[4..].to_ascii_lowercase().as_str() {
                "freeinstance" => return self.free_instance(report, &call),
                "setdebuglogging" => self.debug_logging(&mut call),
                "getfmustate" => self.get_state(&mut call),
                "setfmustate" => self.set_state(&mut call),
                "freefmustate" => self.free_state(&mut call),
                "serializedfmustatesize" => self.serialize(&mut call, true),
                "serializefmustate" => self.serialize(&mut call, false),
                "deserializefmustate" => self.deserialize(report, &mut call),
                _ => V::body(self, report, &mut call),
            }
        };
        let expect = call.expect.map(|e| if empty { format!("{e} (n = 0)") } else { e });
        self.check(report, f, i, status, expect);
        if let Some(i) = i {
            self.transition(f, i, status);
        }
        if let Some((k, mode)) = self.probe.take() {
            self.probe_state(report, k, mode);
        }
    }

    // ------------------------------------------------- the shared functions

    /// `SetDebugLogging` with known, unknown and NULL category names.
    unsafe fn debug_logging(&mut self, call: &mut Call) -> Code {
        let names = [c"logEvents", c"logStatusError", c"logAll", c"noSuchCategory"];
        let mut ptrs: Vec<*const c_char> =
            (0..call.n).map(|_| names[self.r.random_range(0..names.len())].as_ptr()).collect();
        if call.n > 0 && self.r.random_bool(0.05) {
            ptrs[0] = ptr::null();
            call.refuse("a NULL category");
        }
        // SAFETY: the pointers are NULL or static strings.
        if ptrs.iter().any(|&p| !p.is_null() && unsafe { CStr::from_ptr(p) } == c"noSuchCategory") {
            call.refuse("an unknown category");
        }
        let arr = if call.null_array { ptr::null() } else { ptrs.as_ptr() };
        let on = self.r.random_bool(0.5);
        unsafe { self.fmu.set_debug_logging(call.c, on, call.n, arr) }
    }

    /// Get or set `call.n` Real variables; `ffi` makes the C call with the
    /// value references and values (NULL for a NULL array).
    pub fn reals(
        &mut self,
        report: &mut Report,
        call: &mut Call,
        get: bool,
        ffi: impl FnOnce(*const u32, *mut f64) -> Code,
    ) -> Code {
        let mut vrs = [0u32; 8];
        let mut values = [0.0f64; 8];
        let mut causes = Vec::new();
        for k in 0..call.n {
            let (vr, causality) = self.vr(true);
            vrs[k] = vr;
            values[k] = self.real_value();
            causes.push(causality);
            self.refuse_set(call, get, causality);
            if !get && causality == Some(Causality::Input) && !values[k].is_finite() {
                call.refuse("a non-finite input");
            }
        }
        let (vp, xp) =
            if call.null_array { (ptr::null(), ptr::null_mut()) } else { (vrs.as_ptr(), values.as_mut_ptr()) };
        let s = ffi(vp, xp);
        if get && s == OK {
            for k in 0..call.n {
                if causes[k] == Some(Causality::Output) && !values[k].is_finite() {
                    report.non_finite.add(self.case, format!("output {} = {}: {}", vrs[k], values[k], self.what()));
                }
            }
        }
        s
    }

    /// Get or set `call.n` Boolean variables (values 0, 1 and 2 as set);
    /// `ffi` makes the C call.
    pub fn booleans(&mut self, call: &mut Call, get: bool, ffi: impl FnOnce(*const u32, *mut i32) -> Code) -> Code {
        let mut vrs = [0u32; 8];
        let mut values = [0i32; 8];
        for k in 0..call.n {
            let (vr, causality) = self.vr(false);
            vrs[k] = vr;
            values[k] = self.r.random_range(0..3);
            self.refuse_set(call, get, causality);
        }
        let (vp, xp) =
            if call.null_array { (ptr::null(), ptr::null_mut()) } else { (vrs.as_ptr(), values.as_mut_ptr()) };
        ffi(vp, xp)
    }

    /// The refusals of a value reference of `causality` (`None`: unknown).
    fn refuse_set(&self, call: &mut Call, get: bool, causality: Option<Causality>) {
        match causality {
            None => call.refuse("an unknown value reference"),
            Some(Causality::Output) if !get => call.refuse("an output set"),
            Some(Causality::Independent) if !get => call.refuse("the independent variable set"),
            Some(Causality::Parameter)
                if !get && !matches!(call.state, St::Instantiated | St::InitializationMode | St::Unknown) =>
            {
                call.refuse("a fixed parameter set after initialization")
            }
            _ => {}
        }
    }

    /// `GetFMUstate` into a new or a reused slot, or a NULL pointer.
    unsafe fn get_state(&mut self, call: &mut Call) -> Code {
        let k = self.r.random_range(0..=self.saved.len());
        if k == self.saved.len() {
            self.saved.push(Saved { handle: ptr::null_mut(), state: St::Unknown, time: 0.0 });
        }
        let null_out = self.r.random_bool(0.05);
        if null_out {
            call.refuse("a NULL FMUstate pointer");
        }
        let out: *mut Handle = if null_out { ptr::null_mut() } else { &mut self.saved[k].handle };
        let s = unsafe { self.fmu.get_state(call.c, out) };
        if let (Some(i), OK | WARNING, false) = (call.i, s, null_out) {
            self.saved[k].state = self.instances[i].state;
            self.saved[k].time = self.instances[i].time;
        }
        s
    }

    /// `SetFMUstate` from a live state, NULL or a foreign pointer.
    unsafe fn set_state(&mut self, call: &mut Call) -> Code {
        let live: Vec<usize> = (0..self.saved.len()).filter(|&k| !self.saved[k].handle.is_null()).collect();
        let (handle, k) = match self.r.random_range(0..10) {
            0 => (ptr::null_mut(), None),
            1 => (self.foreign.as_mut_ptr() as Handle, None),
            _ if live.is_empty() => (ptr::null_mut(), None),
            _ => {
                let k = live[self.r.random_range(0..live.len())];
                (self.saved[k].handle, Some(k))
            }
        };
        if k.is_none() {
            call.refuse("not an FMU state");
        }
        let s = unsafe { self.fmu.set_state(call.c, handle) };
        if let (Some(i), Some(k), OK | WARNING) = (call.i, k, s) {
            self.instances[i].state = self.saved[k].state;
            self.instances[i].time = self.saved[k].time;
        }
        s
    }

    /// `FreeFMUstate` of a slot (live or freed) or of a NULL pointer.
    unsafe fn free_state(&mut self, call: &mut Call) -> Code {
        if self.saved.is_empty() || self.r.random_bool(0.1) {
            unsafe { self.fmu.free_state(call.c, ptr::null_mut()) }
        } else {
            let k = self.r.random_range(0..self.saved.len());
            let s = unsafe { self.fmu.free_state(call.c, &mut self.saved[k].handle) };
            if matches!(s, OK | WARNING) && self.saved[k].handle.is_null() {
                self.saved.remove(k);
            }
            s
        }
    }

    /// `SerializedFMUstateSize` (`size_only`) or `SerializeFMUstate` into
    /// an exact, short, long or NULL buffer; serialized bytes join the
    /// sequence's blobs.
    unsafe fn serialize(&mut self, call: &mut Call, size_only: bool) -> Code {
        let live: Vec<usize> = (0..self.saved.len()).filter(|&k| !self.saved[k].handle.is_null()).collect();
        let k = (!live.is_empty() && self.r.random_bool(0.9)).then(|| live[self.r.random_range(0..live.len())]);
        let handle = k.map_or(ptr::null_mut(), |k| self.saved[k].handle);
        if k.is_none() {
            call.refuse("not an FMU state");
        }
        let fmu = self.fmu;
        let mut size = 0usize;
        unsafe {
            if size_only {
                return fmu.state_size(call.c, handle, &mut size);
            }
            let Some(k) = k else {
                let mut buf = [0u8; 64];
                return fmu.serialize(call.c, handle, buf.as_mut_ptr(), buf.len());
            };
            // The size of a live state (allowed in every state, no change of state).
            fmu.state_size(call.c, handle, &mut size);
            let _ = take_log();
            let (len, short) = match self.r.random_range(0..10) {
                0 => (size.saturating_sub(1), true),
                1 => (size + 16, false),
                _ => (size, false),
            };
            if short {
                call.refuse("a buffer shorter than the state");
            }
            let mut buf = vec![0u8; len.max(1)];
            let null_buf = self.r.random_bool(0.03);
            if null_buf {
                call.refuse("a NULL buffer");
            }
            let bp = if null_buf { ptr::null_mut() } else { buf.as_mut_ptr() };
            let s = fmu.serialize(call.c, handle, bp, len);
            if let (OK | WARNING, false) = (s, short || null_buf) {
                buf.truncate(size);
                let (state, time) = (self.saved[k].state, self.saved[k].time);
                self.blobs.push(Blob { version: V::VERSION, bytes: buf, state, time });
            }
            s
        }
    }

    /// `DeSerializeFMUstate` from a blob of this sequence or of the pool
    /// (this library's and the other FMI version's), unchanged or mutated (a bit flipped, truncated, a
    /// special double written), or from random bytes; into a new slot or a
    /// NULL pointer. An unchanged blob must be accepted; an accepted one is
    /// probed after the call is checked.
    unsafe fn deserialize(&mut self, report: &mut Report, call: &mut Call) -> Code {
        let (mut blob, mut known) = if self.blobs.is_empty() || self.r.random_bool(0.1) {
            let len = self.r.random_range(0..1200);
            let bytes = (0..len).map(|_| self.r.random()).collect();
            (Blob { version: V::VERSION, bytes, state: St::Unknown, time: 0.0 }, false)
        } else {
            (self.blobs[self.r.random_range(0..self.blobs.len())].clone(), true)
        };
        let pool = &self.fmu.common().pool;
        if !pool.is_empty() && self.extra.random_bool(0.3) {
            (blob, known) = (pool[self.extra.random_range(0..pool.len())].clone(), true);
        }
        let other = blob.version != V::VERSION;
        let (random, bytes) = (!known, &mut blob.bytes);
        if self.r.random_bool(0.5) && !bytes.is_empty() {
            known = false;
            match self.r.random_range(0..3) {
                0 => {
                    let b = self.r.random_range(0..bytes.len() * 8);
                    bytes[b / 8] ^= 1 << (b % 8);
                }
                1 => bytes.truncate(self.r.random_range(0..bytes.len())),
                _ => {
                    let at = self.r.random_range(0..bytes.len().saturating_sub(8).max(1));
                    let v = special(&mut self.r).to_le_bytes();
                    let end = (at + 8).min(bytes.len());
                    bytes[at..end].copy_from_slice(&v[..end - at]);
                }
            }
        }
        // Unchanged bytes are valid; their mode is known unless it was not
        // known when they were saved.
        let mode = if known { blob.state } else { St::Unknown };
        let k = self.saved.len();
        self.saved.push(Saved { handle: ptr::null_mut(), state: mode, time: blob.time });
        let null_out = self.r.random_bool(0.03);
        if null_out {
            call.refuse("a NULL FMUstate pointer");
        }
        let out: *mut Handle = if null_out { ptr::null_mut() } else { &mut self.saved[k].handle };
        let bp = if call.null_array { ptr::null() } else { blob.bytes.as_ptr() };
        let len = if call.null_array { blob.bytes.len().max(1) } else { blob.bytes.len() };
        let s = unsafe { self.fmu.deserialize(call.c, bp, len, out) };
        if call.null_array || null_out {
            return s;
        }
        let st = &mut report.states;
        st.deserialized += 1;
        st.random += random as u64;
        st.mutated += (!known && !random) as u64;
        st.foreign.0 += other as u64;
        if matches!(s, OK | WARNING) {
            st.accepted += 1;
            st.foreign.1 += other as u64;
            self.probe = Some((k, (mode != St::Unknown).then_some(mode)));
        } else if known && call.expect.is_none() {
            st.findings
                .add(self.case, format!("a valid serialized state (other version: {other}) refused: {}", self.what()));
        }
        s
    }

    /// A communication point (mostly the instance's time) and a step size
    /// of every kind: 1 ms, 50 µs, log-uniform 1e-7…0.02 s, 0, −0,
    /// negative, NaN, ∞, 1e300, ±5e-324.
    pub fn step_arguments(&mut self, call: &mut Call) -> (f64, f64) {
        let now = call.i.map_or(0.0, |i| self.instances[i].time);
        let t = if self.r.random_bool(0.85) { now } else { now + self.r.random_range(-1.0..1.0) };
        if t != now {
            call.refuse("a wrong communication point");
        }
        let h = match self.r.random_range(0..20) {
            0..8 => 1e-3,
            8..11 => 5e-5,
            11..15 => log_uniform(&mut self.r, 1e-7, 0.02),
            _ => [0.0, -0.0, -1e-3, f64::NAN, f64::INFINITY, 1e300, 5e-324, -5e-324][self.r.random_range(0..8)],
        };
        if !(h.is_finite() && h > 0.0) {
            call.refuse("a step size that is not positive and finite");
        }
        if let Some(stop) = call.i.and_then(|i| self.instances[i].stop) {
            if t + h - stop > 1e-9 * stop.abs().max(1.0) + 1e-6 * h {
                call.refuse("a step past the stop time");
            }
        }
        (t, h)
    }

    /// After `DoStep(t, h)` returned `s`: the instance's time.
    pub fn stepped(&mut self, call: &Call, t: f64, h: f64, s: Code) {
        if let (Some(i), OK | WARNING) = (call.i, s) {
            self.instances[i].time = t + h;
        }
    }

    /// A start time (finite mostly, sometimes special) and, drawn from the
    /// second generator, a stop time: undefined mostly, else within 50 ms
    /// of the start (so that steps reach it), before the start, NaN or ∞.
    pub fn experiment(&mut self, call: &mut Call) -> (f64, Option<f64>) {
        let t = if self.r.random_bool(0.8) { self.r.random_range(-10.0..10.0) } else { special(&mut self.r) };
        if !t.is_finite() {
            call.refuse("a non-finite start time");
        }
        let stop = match self.extra.random_range(0..10) {
            0..7 => None,
            7 | 8 => Some(t + self.extra.random_range(0.0..0.05)),
            _ => Some([t - 1.0, f64::NAN, f64::INFINITY][self.extra.random_range(0..3)]),
        };
        if stop.is_some_and(|s| s.is_nan() || s < t) {
            call.refuse("a stop time before the start time, or NaN");
        }
        (t, stop)
    }

    /// After the call that set the experiment returned `s`.
    pub fn experiment_set(&mut self, call: &Call, (t, stop): (f64, Option<f64>), s: Code) {
        if let (Some(i), OK | WARNING) = (call.i, s) {
            self.instances[i].time = t;
            self.instances[i].stop = stop;
        }
    }

    /// `FreeInstance` of instance `call.i` or of NULL.
    unsafe fn free_instance(&mut self, report: &mut Report, call: &Call) {
        *report.calls.entry(call.f).or_default() += 1;
        unsafe {
            match call.i {
                Some(i) => {
                    self.free_states_of_all_if_last(i);
                    self.fmu.free_instance(call.c);
                    let _ = take_log();
                    self.trace.push(call.f.into());
                    self.instances.remove(i);
                }
                None => self.fmu.free_instance(ptr::null_mut()),
            }
        }
    }

    /// Restores the accepted state of slot `k` into a fresh instance and
    /// steps it 1 ms from its time: the step is finite or returns `Discard`
    /// or `Error`. Of a blob whose mode is `known`: the time is the one
    /// saved, and a mode other than stepping refuses the step.
    fn probe_state(&mut self, report: &mut Report, k: usize, known: Option<St>) {
        let (handle, saved_time) = (self.saved[k].handle, self.saved[k].time);
        if handle.is_null() {
            return;
        }
        let fmu = self.fmu;
        let vars = &fmu.common().variables;
        let (Some(time_vr), outputs) = (vars.independent(), vars.real_outputs()) else { return };
        let mut calls = 0;
        let mut finding = None;
        // SAFETY: a fresh instance, a live state handle, valid arrays.
        let outcome = unsafe {
            let (p, _) = fmu.plain_instance(usize::MAX);
            let outcome = 'probe: {
                if p.is_null() {
                    finding = Some("a fresh instance was refused".to_string());
                    break 'probe "no instance";
                }
                calls += 1;
                if fmu.set_state(p, handle) != OK {
                    if known.is_some() {
                        finding = Some("a valid state was not restored".into());
                    }
                    break 'probe "restore refused";
                }
                let mut t = [0.0];
                calls += 1;
                if fmu.get_reals(p, &[time_vr], &mut t) != OK {
                    if known.is_some_and(|m| m != St::Instantiated) {
                        finding = Some(format!("the time of a restored state in {known:?} not readable"));
                    }
                    break 'probe "time not readable";
                }
                let t = t[0];
                if known.is_some() && t.to_bits() != saved_time.to_bits() {
                    finding = Some(format!("restored at {t} s, saved at {saved_time} s"));
                }
                calls += 1;
                let s = fmu.step(p, t, 1e-3);
                if known.is_some_and(|m| m != St::Stepping) && s != ERROR {
                    finding = Some(format!("a state saved in {known:?} stepped ({s})"));
                }
                match s {
                    OK | WARNING => {
                        let mut y = vec![0.0; outputs.len()];
                        let mut now = [0.0];
                        calls += 2;
                        let read =
                            fmu.get_reals(p, &outputs, &mut y) == OK && fmu.get_reals(p, &[time_vr], &mut now) == OK;
                        if !read || y.iter().any(|v| !v.is_finite()) || now[0] != t + 1e-3 {
                            finding = Some(format!("after the step: read {read}, outputs {y:?}, time {}", now[0]));
                        }
                        "step finite"
                    }
                    DISCARD => "step discarded",
                    _ if known.is_some_and(|m| m != St::Stepping) => {
                        "step refused (saved in a mode that does not step)"
                    }
                    _ => "step refused",
                }
            };
            if !p.is_null() {
                fmu.free_instance(p);
            }
            outcome
        };
        let _ = take_log();
        *report.states.probes.entry(outcome).or_default() += 1;
        report.states.probe_calls += calls;
        if let Some(f) = finding {
            report.states.findings.add(self.case, format!("probe: {f}: {}", self.what()));
        }
    }

    /// Frees every live FMU state through instance `i` when it is the last
    /// instance (the states would otherwise outlive every instance).
    fn free_states_of_all_if_last(&mut self, i: usize) {
        if self.instances.len() != 1 {
            return;
        }
        let c = self.instances[i].c;
        for s in self.saved.iter_mut().filter(|s| !s.handle.is_null()) {
            // SAFETY: a live handle of this library, freed once.
            unsafe { self.fmu.free_state(c, &mut s.handle) };
        }
        self.saved.clear();
        let _ = take_log();
    }

    /// Frees what is left.
    fn finish(&mut self) {
        while let Some(i) = self.instances.len().checked_sub(1) {
            self.free_states_of_all_if_last(i);
            // SAFETY: a live instance, freed once.
            unsafe { self.fmu.free_instance(self.instances[i].c) };
            self.instances.pop();
        }
        let _ = take_log();
    }
}

/// Runs sequence `case` of `seed`: one or two instantiations, then 1–40
/// calls; the calls are printed to stderr with `trace`.
pub fn sequence<V: Fmi>(fmu: &V, report: &mut Report, seed: u64, case: u64, trace: bool) {
    let mut s = Sequence::new(fmu, seed, case);
    let targets: Vec<&'static str> = report.coverage.keys().copied().collect();
    let result = guarded(|| {
        if V::TARGETED && case % 2 == 1 && !targets.is_empty() {
            let k = (case / 2) as usize;
            let states = STATES;
            s.targeted(report, states[k % states.len()], targets[(k / states.len()) % targets.len()]);
        } else {
            V::instantiate(&mut s, report, V::INSTANTIATE);
            if s.r.random_bool(0.3) {
                V::instantiate(&mut s, report, V::INSTANTIATE);
            }
        }
        let calls = s.r.random_range(1..=40);
        for _ in 0..calls {
            s.call(report, None);
        }
    });
    if let Err(panic) = result {
        report.panics.add(case, format!("{panic}: {}", s.what()));
    }
    if trace {
        eprintln!("{} seed {seed} case {case}: {}", report.version, s.what());
    }
    s.finish();
    report.sequences += 1;
}

/// Runs `sequences` sequences from `seed` (progress on stderr every 1000,
/// so that a crash names the block it happened in).
pub fn run<V: Fmi>(fmu: &V, seed: u64, sequences: u64, trace: bool) -> Report {
    let mut report = Report::new(fmu);
    let dog = Watchdog::start(report.version, seed, Duration::from_secs(60));
    for case in 0..sequences {
        dog.case(case);
        if case % 1000 == 0 {
            eprintln!("{} --seed {seed}: case {case}", report.version);
        }
        sequence(fmu, &mut report, seed, case, trace);
    }
    report
}

/// Replays the `(seed, case)` pairs of a regression file (lines
/// `seed case  # comment`).
pub fn replay<V: Fmi>(fmu: &V, text: &str, trace: bool) -> Report {
    let mut report = Report::new(fmu);
    for line in text.lines() {
        let fields: Vec<u64> =
            line.split('#').next().unwrap_or("").split_whitespace().filter_map(|w| w.parse().ok()).collect();
        if let [seed, case] = fields[..] {
            sequence(fmu, &mut report, seed, case, trace);
        }
    }
    report
}

/// Serialized FMU states of a short run of `fmu` in each mode a state is
/// saved in: Instantiated, InitializationMode, stepping at 0 and along
/// 20 ms at 3000 rpm, StepFailed after a discarded jump to 1e9 rad/s,
/// Terminated: the pool of [`Common::pool`], of this version's fuzzer and
/// of the other's. A run that fails part way gives the states before.
pub fn harvest<V: Fmi>(fmu: &V) -> Result<Vec<Blob>, String> {
    let vars = &fmu.common().variables;
    let input = vars.real_input().ok_or("no Real input")?;
    let mut blobs = Vec::new();
    // SAFETY: one fresh instance, valid arrays, states freed after use.
    unsafe {
        let (c, _) = fmu.plain_instance(usize::MAX - 1);
        if c.is_null() {
            return Err("the library refused an instance".into());
        }
        let mut save = |state: St, time: f64| -> Result<(), String> {
            let mut s: Handle = ptr::null_mut();
            let mut size = 0;
            if fmu.get_state(c, &mut s) != OK || fmu.state_size(c, s, &mut size) != OK {
                return Err(format!("no FMU state in {state:?}"));
            }
            let mut bytes = vec![0u8; size];
            let ok = fmu.serialize(c, s, bytes.as_mut_ptr(), size) == OK;
            fmu.free_state(c, &mut s);
            ok.then(|| blobs.push(Blob { version: V::VERSION, bytes, state, time }))
                .ok_or_else(|| format!("not serialized in {state:?}"))
        };
        let mut t = 0.0;
        let result = (|| {
            save(St::Instantiated, t)?;
            if fmu.enter_initialization(c) != OK {
                return Err("initialization refused".to_string());
            }
            save(St::InitializationMode, t)?;
            if fmu.exit_initialization(c) != OK {
                return Err("initialization refused".to_string());
            }
            save(St::Stepping, t)?;
            fmu.set_reals(c, &[input], &[3000.0 * std::f64::consts::PI / 30.0]);
            for k in 0..20 {
                if fmu.step(c, t, 1e-3) != OK {
                    return Err(format!("step {k} failed"));
                }
                t += 1e-3;
                if k % 5 == 4 {
                    save(St::Stepping, t)?;
                }
            }
            fmu.set_reals(c, &[input], &[1e9]);
            match fmu.step(c, t, 1e-3) {
                DISCARD => save(St::StepFailed, t)?,
                // Another model may take the jump (its input is no speed).
                OK => {
                    t += 1e-3;
                    save(St::Stepping, t)?;
                }
                _ => return Err("the jump's step refused".to_string()),
            }
            if fmu.terminate(c) == OK {
                save(St::Terminated, t)?;
            }
            Ok(())
        })();
        fmu.free_instance(c);
        let _ = take_log();
        // A run that stops early (another model, whose input is not a
        // speed) still gives the states saved so far.
        if let Err(why) = result {
            eprintln!("the pool's run stopped early: {why}; {} states", blobs.len());
        }
        Ok(blobs)
    }
}
