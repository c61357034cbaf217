//! Random FMI 3.0 call sequences against a built FMU's shared library.
//!
//! The library is loaded by symbol name, and its `modelDescription.xml`
//! gives the instantiation token, the value references and the capability
//! flags. A sequence instantiates one or two Co-Simulation instances (right,
//! wrong or NULL token, NULL, empty or blank names, `eventModeUsed`, no
//! logger, required intermediate variables) and makes up to 40 calls of all
//! 75 functions of `fmi3Functions.h` on them, in any state, with random
//! arguments: NULL pointers, `nValues` that disagrees with
//! `nValueReferences`, unknown value references, outputs and the
//! independent variable set, NaN, ±∞, ±1e300 and subnormals as values,
//! communication steps of every size including 0 and negative, at wrong
//! points and past the stop time, `fmi3DoStep`'s out-arguments NULL or
//! valid, FMU states got, set, freed, serialized into short buffers,
//! deserialized from mutated bytes and from states of the FMI 2.0 FMU.
//!
//! The driver, the shared functions and the checks are [`crate::fmi`]'s;
//! here are FMI 3.0's Co-Simulation state machine (sections 2.3 and 4.2:
//! Instantiated, Initialization Mode, Step Mode, Step Discarded after
//! `fmi3Discard`, Terminated, and the Error the FMU enters after
//! `fmi3Error`), its status rules (`fmi3Discard` only from `fmi3DoStep` and
//! the get/set functions; never `fmi3Fatal`), and the functions only FMI
//! 3.0 has. Every function of a feature the model description does not
//! declare (event mode, clocks, configuration mode, derivatives,
//! dependencies, Model Exchange, Scheduled Execution) must return
//! `fmi3Error` in every state; the fuzzer refuses to run against an FMU that
//! declares one of them, as it does not model them.
//!
//! After a step that returned `fmi3OK`, `eventHandlingNeeded` and
//! `earlyReturn` must have been written false (no event mode, no early
//! return), `terminateSimulation` written as a Boolean, and
//! `lastSuccessfulTime` the step's end; after `fmi3Discard`, the time the
//! step started from.

use fmi_sys::fmi3::*;
use rand::RngExt;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::Path;
use std::ptr;

use crate::cases::special;
use crate::fmi::{self, exported, Call, Code, Common, Description, Fmi, Handle, Report, Rule, Sequence, St};

/// The functions of `fmi3Functions.h`, in its order (the FMU crate's list
/// of its exports; the test below checks it against the standard header).
pub const FUNCTIONS: [&str; 75] = rotorbed_fmu::fmi3::EXPORTS;

/// The messages of an instance carry its `instanceEnvironment`, a number
/// the fuzzer gives each instance.
unsafe extern "C" fn logger(env: fmi3InstanceEnvironment, status: fmi3Status, _: fmi3String, message: fmi3String) {
    // SAFETY: the FMU passes a NUL-terminated string or NULL.
    let text =
        if message.is_null() { String::new() } else { unsafe { CStr::from_ptr(message) }.to_string_lossy().into() };
    fmi::log_message((env as usize).to_string(), status, text);
}

/// The FMU under test.
pub struct Fmu {
    lib: Fmi3Binding,
    token: CString,
    common: Common,
    /// `resourcePath`: the resources folder with its trailing separator.
    resources: Option<CString>,
}

/// The capability flags of `<CoSimulation>` whose features the fuzzer
/// does not model, and the value each must have.
const NOT_MODELLED: [(&str, &str); 8] = [
    ("hasEventMode", "false"),
    ("providesDirectionalDerivatives", "false"),
    ("providesAdjointDerivatives", "false"),
    ("providesPerElementDependencies", "false"),
    ("providesIntermediateUpdate", "false"),
    ("mightReturnEarlyFromDoStep", "false"),
    ("providesEvaluateDiscreteStates", "false"),
    ("maxOutputDerivativeOrder", "0"),
];

/// Whether `f` gets or sets values of a variable type (not clocks).
fn values_function(f: &str) -> bool {
    (f.starts_with("fmi3Get") || f.starts_with("fmi3Set"))
        && ["Float32", "Float64", "Int8", "Int16", "Int32", "Int64", "Boolean", "String", "Binary"]
            .iter()
            .any(|t| f[7..].trim_start_matches('U') == *t)
}

/// Why a function of a feature the FMU does not declare is refused (`None`
/// for the functions the FMU offers).
fn not_offered(f: &str) -> Option<&'static str> {
    Some(match f {
        "fmi3EnterEventMode" | "fmi3UpdateDiscreteStates" | "fmi3EnterStepMode" => "hasEventMode is false",
        "fmi3GetClock"
        | "fmi3SetClock"
        | "fmi3GetIntervalDecimal"
        | "fmi3GetIntervalFraction"
        | "fmi3GetShiftDecimal"
        | "fmi3GetShiftFraction"
        | "fmi3SetIntervalDecimal"
        | "fmi3SetIntervalFraction"
        | "fmi3SetShiftDecimal"
        | "fmi3SetShiftFraction" => "the FMU has no clocks",
        "fmi3GetNumberOfVariableDependencies" | "fmi3GetVariableDependencies" => {
            "providesPerElementDependencies is false"
        }
        "fmi3GetDirectionalDerivative" => "providesDirectionalDerivatives is false",
        "fmi3GetAdjointDerivative" => "providesAdjointDerivatives is false",
        "fmi3EnterConfigurationMode" | "fmi3ExitConfigurationMode" => "the FMU has no structural parameters",
        "fmi3EvaluateDiscreteStates" => "providesEvaluateDiscreteStates is false",
        "fmi3GetOutputDerivatives" => "maxOutputDerivativeOrder is 0",
        "fmi3ActivateModelPartition" => "a Scheduled Execution function of a Co-Simulation instance",
        "fmi3EnterContinuousTimeMode"
        | "fmi3CompletedIntegratorStep"
        | "fmi3SetTime"
        | "fmi3SetContinuousStates"
        | "fmi3GetContinuousStateDerivatives"
        | "fmi3GetEventIndicators"
        | "fmi3GetContinuousStates"
        | "fmi3GetNominalsOfContinuousStates"
        | "fmi3GetNumberOfEventIndicators"
        | "fmi3GetNumberOfContinuousStates" => "a Model Exchange function of a Co-Simulation instance",
        _ => return None,
    })
}

/// A buffer or NULL (one time in five), for out- and in-arguments the FMU
/// must not touch or must check.
fn buffer_or_null<T>(s: &mut Sequence<Fmu>, b: &mut [T]) -> *mut T {
    if s.r.random_bool(0.2) {
        ptr::null_mut()
    } else {
        b.as_mut_ptr()
    }
}

/// `nValues` of a get/set: mostly `n`, else another length (≤ 8, the
/// buffers' size, or `usize::MAX` with NULL arrays).
fn n_values(s: &mut Sequence<Fmu>, call: &mut Call) -> usize {
    let nv = match s.r.random_range(0..10) {
        0 => s.r.random_range(0..=8),
        1 if call.null_array => usize::MAX,
        _ => call.n,
    };
    if nv != call.n {
        call.refuse("nValues is not nValueReferences (every variable is a scalar)");
    }
    nv
}

/// Get/set of the value types the FMU may have no variables of: the value
/// references come from 0…300, typed buffers of 8.
macro_rules! typed {
    ($lib:expr, $f:expr, $c:expr, $vp:expr, $n:expr, $nv:expr, $null:expr;
     $($get:ident $set:ident: $t:ty;)*) => {
        match $f {
            $(
                stringify!($get) => {
                    let mut b = [<$t>::default(); 8];
                    $lib.$get($c, $vp, $n, if $null { ptr::null_mut() } else { b.as_mut_ptr() }, $nv)
                }
                stringify!($set) => {
                    let b = [<$t>::default(); 8];
                    $lib.$set($c, $vp, $n, if $null { ptr::null() } else { b.as_ptr() }, $nv)
                }
            )*
            _ => unreachable!("not a typed get/set: {}", $f),
        }
    };
}

impl Fmi for Fmu {
    const VERSION: u8 = 3;
    const INSTANTIATE: &'static str = "fmi3InstantiateCoSimulation";
    const STATUS_LEGEND: &'static str = "0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal";
    const PLAIN: [&'static str; 5] =
        ["fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3SetFloat64", "fmi3DoStep", "fmi3Terminate"];
    const TARGETED: bool = true;

    /// Loads `library` and reads `model_description`; refuses an FMU with
    /// a feature the fuzzer does not model (see [`NOT_MODELLED`], clocks,
    /// structural parameters) or without Co-Simulation and FMU states.
    fn load(library: &Path, model_description: &Path, resources: Option<&Path>) -> Result<Self, String> {
        let md = Description::read(model_description)?;
        let token =
            md.attribute(None, "instantiationToken").ok_or("the model description has no instantiationToken")?;
        for (flag, want) in NOT_MODELLED {
            let have = md.attribute(Some("CoSimulation"), flag).unwrap_or_else(|| want.to_string());
            if have != want {
                return Err(format!("{flag}=\"{have}\": the FMI 3.0 fuzzer does not model that feature"));
            }
        }
        for flag in ["canGetAndSetFMUState", "canSerializeFMUState"] {
            if md.attribute(Some("CoSimulation"), flag).as_deref() != Some("true") {
                return Err(format!("the FMI 3.0 fuzzer needs <CoSimulation {flag}=\"true\">"));
            }
        }
        if md.xml.contains("<Clock ") || md.xml.contains("structuralParameter") {
            return Err("the FMI 3.0 fuzzer does not model clocks or structural parameters".into());
        }
        // SAFETY: loading a shared library runs its initialisers; the FMU's are its own.
        let lib = unsafe { Fmi3Binding::new(library) }.map_err(|e| format!("loading {}: {e}", library.display()))?;
        Ok(Self {
            lib,
            token: CString::new(token).map_err(|e| e.to_string())?,
            common: Common { exported: exported(library, &FUNCTIONS)?, variables: md.variables, pool: Vec::new() },
            resources: resources
                .map(|r| CString::new(format!("{}/", r.display())).map_err(|e| e.to_string()))
                .transpose()?,
        })
    }

    fn common(&self) -> &Common {
        &self.common
    }

    fn common_mut(&mut self) -> &mut Common {
        &mut self.common
    }

    /// FMI 3.0, Co-Simulation without event and configuration mode. Where
    /// the standard and the Reference FMUs read differently, no
    /// expectation: getting values in Step Discarded and after an error,
    /// saving a state after an error, setting inputs in Terminated. The
    /// functions of features not offered are refused by their body (with
    /// the capability as the reason).
    fn rule(f: &str, s: St) -> Rule {
        use St::*;
        let only = |states: &[St]| if states.contains(&s) { Rule::Allowed } else { Rule::Refused };
        match f {
            "fmi3SetDebugLogging"
            | "fmi3Reset"
            | "fmi3FreeInstance"
            | "fmi3SetFMUState"
            | "fmi3FreeFMUState"
            | "fmi3SerializedFMUStateSize"
            | "fmi3SerializeFMUState"
            | "fmi3DeserializeFMUState" => Rule::Allowed,
            "fmi3GetFMUState" if s == Error => Rule::Either,
            "fmi3GetFMUState" => Rule::Allowed,
            "fmi3EnterInitializationMode" => only(&[Instantiated]),
            "fmi3ExitInitializationMode" => only(&[InitializationMode]),
            "fmi3Terminate" => only(&[Stepping, StepFailed]),
            "fmi3DoStep" => only(&[Stepping]),
            _ if values_function(f) && f.starts_with("fmi3Get") => match s {
                StepFailed | Error => Rule::Either,
                _ => Rule::Allowed,
            },
            _ if values_function(f) => match s {
                Instantiated | InitializationMode | Stepping => Rule::Allowed,
                Terminated => Rule::Either,
                _ => Rule::Refused,
            },
            _ => Rule::Either,
        }
    }

    fn legal(f: &str, status: Code) -> bool {
        matches!(status, fmi::OK | fmi::WARNING | fmi::ERROR)
            || (status == fmi::DISCARD && (f == "fmi3DoStep" || values_function(f)))
    }

    fn path(s: St) -> &'static [&'static str] {
        match s {
            St::Instantiated => &["fmi3EnterInitializationMode", "fmi3SetFloat64", "fmi3SetBoolean"],
            St::InitializationMode => &["fmi3SetFloat64", "fmi3SetBoolean", "fmi3ExitInitializationMode"],
            St::Stepping => &["fmi3SetFloat64", "fmi3DoStep", "fmi3DoStep", "fmi3GetFloat64", "fmi3GetFMUState"],
            St::StepFailed => &["fmi3DoStep", "fmi3SetFMUState", "fmi3GetFloat64", "fmi3Terminate"],
            St::Terminated | St::Error | St::Unknown => &["fmi3Reset", "fmi3SetFMUState", "fmi3GetFloat64"],
        }
    }

    fn instantiates(f: &str) -> bool {
        f.starts_with("fmi3Instantiate")
    }

    fn takes_array(f: &str) -> bool {
        values_function(f) || not_offered(f).is_some() || matches!(f, "fmi3SetDebugLogging" | "fmi3DeserializeFMUState")
    }

    fn static_string(&self, f: &str) -> Option<(*const c_char, &'static str)> {
        // SAFETY: no arguments; the result is a static string.
        (f == "fmi3GetVersion").then(|| (unsafe { self.lib.fmi3GetVersion() }, "3.0"))
    }

    /// One of the three instantiation functions with random arguments (the
    /// Model Exchange and Scheduled Execution ones must be refused).
    fn instantiate(s: &mut Sequence<Self>, report: &mut Report, f: &'static str) {
        let fmu = s.fmu;
        s.keys += 1;
        let key = s.keys;
        let env = key as *mut c_void;
        let name = CString::new(format!("fuzz-{}-{key}", s.case)).expect("no NUL");
        let wrong = c"{00000000-0000-0000-0000-000000000000}";
        let variant = s.r.random_range(0..100);
        let logging_on = s.r.random_bool(0.3);
        let (visible, early_return) = (s.r.random_bool(0.1), s.r.random_bool(0.5));
        // An FMU that needs none is given none, or one that does not exist.
        let resource = match &fmu.resources {
            Some(r) => r.as_ptr(),
            None if s.r.random_bool(0.5) => ptr::null(),
            None => c"file:///nonexistent/resources/".as_ptr(),
        };
        let log: fmi3LogMessageCallback = if (80..85).contains(&variant) { None } else { Some(logger) };
        let required = [1u32, 2];
        let (mut token, mut instance_name, mut event_mode) = (fmu.token.as_ptr(), name.as_ptr(), false);
        let (mut req, mut n_req) = (ptr::null(), 0);
        // Good arguments, or the one that is bad (None: the standard leaves it open).
        let good = match variant {
            0..85 => Some(true),
            85..89 => (token = wrong.as_ptr(), Some(false)).1,
            89..91 => (token = ptr::null(), Some(false)).1,
            91..93 => (event_mode = true, Some(false)).1,
            93..95 => (instance_name = ptr::null(), Some(false)).1,
            95 => (instance_name = c"".as_ptr(), Some(false)).1,
            96 => (instance_name = c" \t".as_ptr(), Some(false)).1,
            // Intermediate variables required of an FMU without intermediate update.
            97 | 98 => ((req, n_req) = (required.as_ptr(), 2), None).1,
            _ => ((req, n_req) = (ptr::null(), 3), None).1,
        };
        // SAFETY: every pointer is NULL or valid for the call; the FMU must
        // not read `requiredIntermediateVariables` when its length is 0.
        let c = unsafe {
            match f {
                "fmi3InstantiateCoSimulation" => fmu.lib.fmi3InstantiateCoSimulation(
                    instance_name,
                    token,
                    resource,
                    visible,
                    logging_on,
                    event_mode,
                    early_return,
                    req,
                    n_req,
                    env,
                    log,
                    None,
                ),
                "fmi3InstantiateModelExchange" => {
                    fmu.lib.fmi3InstantiateModelExchange(instance_name, token, resource, visible, logging_on, env, log)
                }
                _ => fmu.lib.fmi3InstantiateScheduledExecution(
                    instance_name,
                    token,
                    resource,
                    visible,
                    logging_on,
                    env,
                    log,
                    None,
                    None,
                    None,
                ),
            }
        };
        let good = if f == Self::INSTANTIATE { good } else { Some(false) };
        s.instantiated(report, f, variant, good, fmi::Instance::new(c, key.to_string(), log.is_some()));
    }

    unsafe fn body(s: &mut Sequence<Self>, report: &mut Report, call: &mut Call) -> Code {
        let (fmu, c, n, null) = (s.fmu, call.c, call.n, call.null_array);
        let lib = &fmu.lib;
        if let Some(why) = not_offered(call.f) {
            call.refuse(why);
            // SAFETY: arguments valid for what the functions could read or write.
            return unsafe { not_offered_call(s, call) };
        }
        // SAFETY (all calls): arrays hold at least the lengths passed or are
        // NULL; out-pointers are valid or NULL.
        unsafe {
            match call.f {
                "fmi3EnterInitializationMode" => {
                    let e = s.experiment(call);
                    let (t, stop) = e;
                    let tolerance = if s.r.random_bool(0.5) { special(&mut s.r) } else { 1e-6 };
                    let tolerance_defined = s.r.random_bool(0.3);
                    let st = lib.fmi3EnterInitializationMode(
                        c,
                        tolerance_defined,
                        tolerance,
                        t,
                        stop.is_some(),
                        stop.unwrap_or(f64::NAN),
                    );
                    s.experiment_set(call, e, st);
                    st
                }
                "fmi3ExitInitializationMode" => lib.fmi3ExitInitializationMode(c),
                "fmi3Terminate" => lib.fmi3Terminate(c),
                "fmi3Reset" => lib.fmi3Reset(c),
                "fmi3GetFloat64" => {
                    let nv = n_values(s, call);
                    s.reals(report, call, true, |vp, xp| lib.fmi3GetFloat64(c, vp, n, xp, nv))
                }
                "fmi3SetFloat64" => {
                    let nv = n_values(s, call);
                    s.reals(report, call, false, |vp, xp| lib.fmi3SetFloat64(c, vp, n, xp, nv))
                }
                "fmi3GetBoolean" | "fmi3SetBoolean" => {
                    let nv = n_values(s, call);
                    let get = call.f == "fmi3GetBoolean";
                    s.booleans(call, get, |vp, xp| {
                        // fmi3Boolean is a byte: values 0, 1, 2 as bytes, read as bytes.
                        let mut bytes = [0u8; 8];
                        let bp = if xp.is_null() {
                            ptr::null_mut()
                        } else {
                            for (k, b) in bytes.iter_mut().enumerate() {
                                *b = *xp.add(k) as u8;
                            }
                            bytes.as_mut_ptr() as *mut fmi3Boolean
                        };
                        if get {
                            lib.fmi3GetBoolean(c, vp, n, bp, nv)
                        } else {
                            lib.fmi3SetBoolean(c, vp, n, bp, nv)
                        }
                    })
                }
                "fmi3GetString" | "fmi3SetString" | "fmi3GetBinary" | "fmi3SetBinary" => {
                    let vrs: Vec<u32> = (0..n).map(|_| s.r.random_range(0..300)).collect();
                    if n > 0 {
                        call.refuse("the FMU has no variables of this type");
                    }
                    let nv = n_values(s, call);
                    let vp = if null { ptr::null() } else { vrs.as_ptr() };
                    let mut strs = [c"".as_ptr(); 8];
                    let mut sizes = [0usize; 8];
                    let mut bins = [c"".as_ptr() as fmi3Binary; 8];
                    let (sp, bp) = (buffer_or_null(s, &mut sizes), buffer_or_null(s, &mut bins));
                    let strs = if null { ptr::null_mut() } else { strs.as_mut_ptr() };
                    match call.f {
                        "fmi3GetString" => lib.fmi3GetString(c, vp, n, strs, nv),
                        "fmi3SetString" => lib.fmi3SetString(c, vp, n, strs, nv),
                        "fmi3GetBinary" => lib.fmi3GetBinary(c, vp, n, sp, bp, nv),
                        _ => lib.fmi3SetBinary(c, vp, n, sp, bp as *const fmi3Binary, nv),
                    }
                }
                f if values_function(f) => {
                    let vrs: Vec<u32> = (0..n).map(|_| s.r.random_range(0..300)).collect();
                    if n > 0 {
                        call.refuse("the FMU has no variables of this type");
                    }
                    let nv = n_values(s, call);
                    let vp = if null { ptr::null() } else { vrs.as_ptr() };
                    typed!(lib, f, c, vp, n, nv, null;
                        fmi3GetFloat32 fmi3SetFloat32: f32;
                        fmi3GetInt8 fmi3SetInt8: i8;
                        fmi3GetUInt8 fmi3SetUInt8: u8;
                        fmi3GetInt16 fmi3SetInt16: i16;
                        fmi3GetUInt16 fmi3SetUInt16: u16;
                        fmi3GetInt32 fmi3SetInt32: i32;
                        fmi3GetUInt32 fmi3SetUInt32: u32;
                        fmi3GetInt64 fmi3SetInt64: i64;
                        fmi3GetUInt64 fmi3SetUInt64: u64;
                    )
                }
                "fmi3DoStep" => do_step(s, report, call),
                f => unreachable!("{f} has no body"),
            }
        }
    }

    crate::forward_to_library! {
        free_instance(c: Handle) = fmi3FreeInstance;
        set_debug_logging(c: Handle, on: bool, n: usize, categories: *const *const c_char) -> Code = fmi3SetDebugLogging;
        get_state(c: Handle, out: *mut Handle) -> Code = fmi3GetFMUState;
        set_state(c: Handle, s: Handle) -> Code = fmi3SetFMUState;
        free_state(c: Handle, s: *mut Handle) -> Code = fmi3FreeFMUState;
        state_size(c: Handle, s: Handle, size: *mut usize) -> Code = fmi3SerializedFMUStateSize;
        serialize(c: Handle, s: Handle, bytes: *mut u8, size: usize) -> Code = fmi3SerializeFMUState;
        deserialize(c: Handle, bytes: *const u8, size: usize, out: *mut Handle) -> Code = fmi3DeserializeFMUState;
        exit_initialization(c: Handle) -> Code = fmi3ExitInitializationMode;
        terminate(c: Handle) -> Code = fmi3Terminate;
    }

    unsafe fn plain_instance(&self, key: usize) -> (Handle, String) {
        let name = CString::new(format!("probe-{key}")).expect("no NUL");
        let c = unsafe {
            self.lib.fmi3InstantiateCoSimulation(
                name.as_ptr(),
                self.token.as_ptr(),
                self.resources.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
                false,
                false,
                false,
                false,
                ptr::null(),
                0,
                key as *mut c_void,
                Some(logger),
                None,
            )
        };
        (c, key.to_string())
    }

    unsafe fn enter_initialization(&self, c: Handle) -> Code {
        unsafe { self.lib.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0) }
    }

    unsafe fn set_reals(&self, c: Handle, vrs: &[u32], values: &[f64]) -> Code {
        let n = vrs.len().min(values.len());
        unsafe { self.lib.fmi3SetFloat64(c, vrs.as_ptr(), n, values.as_ptr(), n) }
    }

    unsafe fn get_reals(&self, c: Handle, vrs: &[u32], out: &mut [f64]) -> Code {
        let n = vrs.len().min(out.len());
        unsafe { self.lib.fmi3GetFloat64(c, vrs.as_ptr(), n, out.as_mut_ptr(), n) }
    }

    unsafe fn step(&self, c: Handle, t: f64, h: f64) -> Code {
        let (mut flags, mut last) = ([0u8; 3], 0.0);
        let p = flags.as_mut_ptr() as *mut fmi3Boolean;
        unsafe { self.lib.fmi3DoStep(c, t, h, false, p, p.add(1), p.add(2), &mut last) }
    }
}

/// What a written `fmi3Boolean` out-argument must be: 0 or 1. The buffers
/// start at this byte, so that an argument not written is seen.
const UNWRITTEN: u8 = 0xAA;

/// `fmi3DoStep` with each out-argument NULL (one time in ten) or valid,
/// and the checks of what a step returned in them.
unsafe fn do_step(s: &mut Sequence<Fmu>, report: &mut Report, call: &mut Call) -> Code {
    let (t, h) = s.step_arguments(call);
    let no_set_prior = s.r.random_bool(0.5);
    let mut flags = [UNWRITTEN; 3];
    let mut last = f64::NAN;
    let nulls: [bool; 4] = std::array::from_fn(|_| s.r.random_bool(0.1));
    if nulls.iter().any(|&x| x) {
        call.refuse("a NULL out-argument");
    }
    let p = flags.as_mut_ptr() as *mut fmi3Boolean;
    // SAFETY: each pointer is NULL or points to its own byte or double.
    let st = unsafe {
        let flag = |k: usize| if nulls[k] { ptr::null_mut() } else { p.add(k) };
        let lp = if nulls[3] { ptr::null_mut() } else { &mut last as *mut f64 };
        s.fmu.lib.fmi3DoStep(call.c, t, h, no_set_prior, flag(0), flag(1), flag(2), lp)
    };
    s.stepped(call, t, h, st);
    if nulls.iter().any(|&x| x) {
        return st;
    }
    let expected_time = match st {
        fmi::OK | fmi::WARNING => t + h,
        fmi::DISCARD => t,
        _ => return st,
    };
    let mut wrong = Vec::new();
    let [event, terminate, early] = flags;
    if event != 0 {
        wrong.push(format!("eventHandlingNeeded = {event:#x} (must be written false: no event mode)"));
    }
    if early != 0 {
        wrong.push(format!("earlyReturn = {early:#x} (must be written false: no early return)"));
    }
    if terminate > 1 {
        wrong.push(format!("terminateSimulation = {terminate:#x} (not written)"));
    }
    if last.to_bits() != expected_time.to_bits() {
        wrong.push(format!("lastSuccessfulTime = {last}, expected {expected_time}"));
    }
    if !wrong.is_empty() {
        report.out_arguments.add(s.case, format!("fmi3DoStep -> {st}: {}: {}", wrong.join(", "), s.what()));
    }
    st
}

/// A function of a feature the FMU does not declare, with random
/// arguments: NULL or valid buffers of 8, lengths up to 4 (or NULL arrays
/// with a length), special times.
unsafe fn not_offered_call(s: &mut Sequence<Fmu>, call: &Call) -> Code {
    let (c, n) = (call.c, call.n);
    let lib = &s.fmu.lib;
    let vrs: [u32; 8] = std::array::from_fn(|_| s.r.random_range(0..30));
    let vp = if call.null_array { ptr::null() } else { vrs.as_ptr() };
    let (mut reals, mut reals2) = ([0.0f64; 8], [1.0f64; 8]);
    let (mut words, mut words2) = ([0u64; 8], [1u64; 8]);
    let (mut bytes, mut sizes) = ([UNWRITTEN; 8], [0usize; 8]);
    let mut independents = [0u32; 8];
    let mut kinds = [0 as fmi3DependencyKind; 8];
    let mut qualifiers = [0 as fmi3IntervalQualifier; 8];
    let orders = [1i32; 8];
    let x = buffer_or_null(s, &mut reals);
    let y = buffer_or_null(s, &mut reals2);
    let u = buffer_or_null(s, &mut words);
    let w = buffer_or_null(s, &mut words2);
    let b = buffer_or_null(s, &mut bytes) as *mut fmi3Boolean;
    let z = buffer_or_null(s, &mut sizes);
    let k = buffer_or_null(s, &mut kinds);
    let d = buffer_or_null(s, &mut independents);
    let q = buffer_or_null(s, &mut qualifiers);
    let m = if s.r.random_bool(0.8) { n } else { s.r.random_range(0..=8) };
    let time = if s.r.random_bool(0.5) { s.r.random_range(0.0..1.0) } else { special(&mut s.r) };
    let (flag, vr) = (s.r.random_bool(0.5), vrs[0]);
    // SAFETY: every pointer is NULL or points to a buffer of 8 elements;
    // the lengths passed are at most 8, or 1–4 with NULL arrays.
    unsafe {
        match call.f {
            "fmi3EnterEventMode" => lib.fmi3EnterEventMode(c),
            "fmi3UpdateDiscreteStates" => {
                let p = |i: usize| if b.is_null() { b } else { b.add(i) };
                lib.fmi3UpdateDiscreteStates(c, p(0), p(1), p(2), p(3), p(4), x)
            }
            "fmi3EnterStepMode" => lib.fmi3EnterStepMode(c),
            "fmi3GetClock" => lib.fmi3GetClock(c, vp, n, b),
            "fmi3SetClock" => lib.fmi3SetClock(c, vp, n, b),
            "fmi3GetIntervalDecimal" => lib.fmi3GetIntervalDecimal(c, vp, n, x, q),
            "fmi3GetIntervalFraction" => lib.fmi3GetIntervalFraction(c, vp, n, u, w, q),
            "fmi3GetShiftDecimal" => lib.fmi3GetShiftDecimal(c, vp, n, x),
            "fmi3GetShiftFraction" => lib.fmi3GetShiftFraction(c, vp, n, u, w),
            "fmi3SetIntervalDecimal" => lib.fmi3SetIntervalDecimal(c, vp, n, x),
            "fmi3SetIntervalFraction" => lib.fmi3SetIntervalFraction(c, vp, n, u, w),
            "fmi3SetShiftDecimal" => lib.fmi3SetShiftDecimal(c, vp, n, x),
            "fmi3SetShiftFraction" => lib.fmi3SetShiftFraction(c, vp, n, u, w),
            "fmi3GetNumberOfVariableDependencies" => lib.fmi3GetNumberOfVariableDependencies(c, vr, z),
            "fmi3GetVariableDependencies" => lib.fmi3GetVariableDependencies(c, vr, z, d, z, k, m),
            "fmi3GetDirectionalDerivative" => lib.fmi3GetDirectionalDerivative(c, vp, n, vp, m, x, n, y, m),
            "fmi3GetAdjointDerivative" => lib.fmi3GetAdjointDerivative(c, vp, n, vp, m, x, n, y, m),
            "fmi3EnterConfigurationMode" => lib.fmi3EnterConfigurationMode(c),
            "fmi3ExitConfigurationMode" => lib.fmi3ExitConfigurationMode(c),
            "fmi3EvaluateDiscreteStates" => lib.fmi3EvaluateDiscreteStates(c),
            "fmi3GetOutputDerivatives" => lib.fmi3GetOutputDerivatives(c, vp, n, orders.as_ptr(), x, m),
            "fmi3ActivateModelPartition" => lib.fmi3ActivateModelPartition(c, vr, time),
            "fmi3EnterContinuousTimeMode" => lib.fmi3EnterContinuousTimeMode(c),
            "fmi3CompletedIntegratorStep" => lib.fmi3CompletedIntegratorStep(c, flag, b, b),
            "fmi3SetTime" => lib.fmi3SetTime(c, time),
            "fmi3SetContinuousStates" => lib.fmi3SetContinuousStates(c, x, m),
            "fmi3GetContinuousStateDerivatives" => lib.fmi3GetContinuousStateDerivatives(c, x, m),
            "fmi3GetEventIndicators" => lib.fmi3GetEventIndicators(c, x, m),
            "fmi3GetContinuousStates" => lib.fmi3GetContinuousStates(c, x, m),
            "fmi3GetNominalsOfContinuousStates" => lib.fmi3GetNominalsOfContinuousStates(c, x, m),
            "fmi3GetNumberOfEventIndicators" => lib.fmi3GetNumberOfEventIndicators(c, z),
            "fmi3GetNumberOfContinuousStates" => lib.fmi3GetNumberOfContinuousStates(c, z),
            f => unreachable!("{f} is offered"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The functions of fmi-sys's bindings of `fmi3Functions.h` (the
    /// bindgen output of this build), by name.
    fn header_functions() -> Vec<String> {
        let target = std::env::var("CARGO_TARGET_DIR")
            .map(std::path::PathBuf::from)
            .unwrap_or_else(|_| Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"));
        let mut names = Vec::new();
        for profile in ["release", "debug"] {
            let Ok(dirs) = std::fs::read_dir(target.join(profile).join("build")) else { continue };
            for d in dirs.flatten().filter(|d| d.file_name().to_string_lossy().starts_with("fmi-sys-")) {
                let Ok(text) = std::fs::read_to_string(d.path().join("out/fmi3_bindings.rs")) else { continue };
                names = text
                    .lines()
                    .filter_map(|l| l.trim().strip_prefix("pub unsafe fn "))
                    .filter_map(|l| l.split('(').next())
                    .filter(|n| n.starts_with("fmi3"))
                    .map(str::to_string)
                    .collect();
                if !names.is_empty() {
                    return names;
                }
            }
        }
        names
    }

    #[test]
    fn the_fuzzer_calls_every_function_of_the_standard_header() {
        let mut header = header_functions();
        assert_eq!(header.len(), 75, "fmi-sys's fmi3 bindings not found or changed: {header:?}");
        header.sort();
        let mut ours: Vec<String> = FUNCTIONS.iter().map(|f| f.to_string()).collect();
        ours.sort();
        assert_eq!(ours, header);
        // Each has its rule or its body: offered, or refused with a reason.
        for f in FUNCTIONS {
            let handled = Fmu::instantiates(f)
                || f == "fmi3GetVersion"
                || not_offered(f).is_some()
                || values_function(f)
                || Fmu::rule(f, St::Instantiated) != Rule::Either;
            assert!(handled, "{f}");
        }
    }
}
