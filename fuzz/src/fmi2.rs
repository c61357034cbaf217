//! Random FMI 2.0 call sequences against a built FMU's shared library.
//!
//! The library is loaded as a master loads it (`dlopen`, every `fmi2…`
//! symbol looked up by name), and its `modelDescription.xml` gives the GUID
//! and the value references, so the fuzzer tests whatever FMI layer the
//! library carries. A sequence instantiates one or two instances (with a
//! right or wrong GUID, NULL arguments, the Model Exchange type, no logger)
//! and makes up to 40 calls of every exported Co-Simulation and common
//! function on them, in any order, with random arguments: NULL pointers,
//! array lengths that a NULL array cannot have, unknown value references,
//! outputs set, NaN, ±∞, ±1e300 and subnormals as values, communication
//! steps of every size including 0 and negative, at wrong points and past
//! the stop time, FMU states got, set, freed, serialized into short
//! buffers, deserialized from mutated bytes and from states of the FMI 3.0
//! FMU. Then every instance and state is freed.
//!
//! The driver, the shared functions and the checks are [`crate::fmi`]'s;
//! here are FMI 2.0's state machine (section 4.2.4, tracked per instance,
//! including `stepFailed` after `fmi2Discard`), its status rules (section
//! 2.1.3: never `fmi2Pending`, as the FMU does not run asynchronously, nor
//! `fmi2Fatal`; `fmi2Discard` only from `fmi2Set…`, `fmi2DoStep`,
//! `fmi2Get…Status`), the capability flags (`canInterpolateInputs` read from
//! the model description) and the functions only FMI 2.0 has.

use fmi_sys::fmi2::*;
use rand::RngExt;
use std::ffi::{c_char, CString};
use std::path::Path;
use std::ptr;

use crate::cases::any_double;
use crate::fmi::{self, exported, Call, Causality, Code, Common, Description, Fmi, Handle, Report, Rule, Sequence, St};

/// Collects the records `fmi-sys`'s logger callback forwards to the `log`
/// crate (target = instance name; levels stand for the FMI statuses).
struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        if record.module_path() != Some("logger") {
            return;
        }
        let status = match record.level() {
            log::Level::Info => fmi::OK,
            log::Level::Warn => fmi::WARNING,
            log::Level::Trace => fmi::DISCARD,
            _ => fmi::ERROR, // fmi2Error and fmi2Fatal
        };
        fmi::log_message(record.target().to_string(), status, record.args().to_string());
    }
    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

/// The FMU under test.
pub struct Fmu {
    lib: Fmi2Binding,
    guid: CString,
    common: Common,
    /// `canInterpolateInputs` of its `<CoSimulation>` element: whether
    /// `fmi2SetRealInputDerivatives` (order 1, continuous Real inputs) is offered.
    can_interpolate_inputs: bool,
    callbacks: Box<fmi2CallbackFunctions>,
    no_logger: Box<fmi2CallbackFunctions>,
    /// `fmuResourceLocation`: the resources folder's file URI, or empty.
    resources: CString,
}

/// The functions the fuzzer calls (the common and Co-Simulation ones).
pub const FUNCTIONS: [&str; 35] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
    "fmi2SetTime",
];

/// Whether the standard allows `f` in `s` (the table of section 4.2.4; the
/// state `stepInProgress` never occurs: the FMU never returns `fmi2Pending`).
fn allowed(f: &str, s: St) -> bool {
    use St::*;
    let all = [Instantiated, InitializationMode, Stepping, StepFailed, Terminated, Error];
    let set: &[St] = match f {
        "fmi2SetDebugLogging"
        | "fmi2FreeInstance"
        | "fmi2Reset"
        | "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => &all,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => &[Instantiated],
        "fmi2ExitInitializationMode" => &[InitializationMode],
        "fmi2Terminate" => &[Stepping, StepFailed],
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" | "fmi2GetDirectionalDerivative" => {
            &[InitializationMode, Stepping, StepFailed, Terminated, Error]
        }
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" | "fmi2SetRealInputDerivatives" => {
            &[Instantiated, InitializationMode, Stepping]
        }
        "fmi2GetRealOutputDerivatives" => &[Stepping, StepFailed, Terminated, Error],
        "fmi2DoStep" => &[Stepping],
        "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus" => &[Stepping, StepFailed, Terminated],
        _ => &[], // fmi2CancelStep (stepInProgress only), Model Exchange functions
    };
    set.contains(&s)
}

/// Whether `f` may return `fmi2Discard` (section 2.1.3).
fn may_discard(f: &str) -> bool {
    ["fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString", "fmi2DoStep"].contains(&f)
        || (f.starts_with("fmi2Get") && f.ends_with("Status"))
}

impl Fmi for Fmu {
    const VERSION: u8 = 2;
    const INSTANTIATE: &'static str = "fmi2Instantiate";
    const STATUS_LEGEND: &'static str = "0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal, 5 Pending";
    const PLAIN: [&'static str; 5] =
        ["fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2SetReal", "fmi2DoStep", "fmi2Terminate"];

    fn load(library: &Path, model_description: &Path, resources: Option<&Path>) -> Result<Self, String> {
        let md = Description::read(model_description)?;
        let uri = resources.map(|r| format!("file://{}/", r.display())).unwrap_or_default();
        let guid = md.attribute(None, "guid").ok_or("the model description has no guid")?;
        let can_interpolate_inputs =
            md.attribute(Some("CoSimulation"), "canInterpolateInputs").as_deref() == Some("true");
        // SAFETY: loading a shared library runs its initialisers; the FMU's are its own.
        let lib = unsafe { Fmi2Binding::new(library) }.map_err(|e| format!("loading {}: {e}", library.display()))?;
        let exported = exported(library, &FUNCTIONS)?;
        let _ = log::set_logger(&CAPTURE);
        log::set_max_level(log::LevelFilter::Trace);
        let callbacks = |logger| {
            Box::new(fmi2CallbackFunctions {
                logger,
                allocateMemory: None,
                freeMemory: None,
                stepFinished: None,
                componentEnvironment: ptr::null_mut(),
            })
        };
        Ok(Self {
            lib,
            guid: CString::new(guid).map_err(|e| e.to_string())?,
            common: Common { exported, variables: md.variables, pool: Vec::new() },
            can_interpolate_inputs,
            callbacks: callbacks(Some(fmi_sys::fmi2::logger::callback_logger_handler)),
            no_logger: callbacks(None),
            resources: CString::new(uri).map_err(|e| e.to_string())?,
        })
    }

    fn common(&self) -> &Common {
        &self.common
    }

    fn common_mut(&mut self) -> &mut Common {
        &mut self.common
    }

    fn rule(f: &str, s: St) -> Rule {
        if allowed(f, s) {
            Rule::Allowed
        } else {
            Rule::Refused
        }
    }

    fn legal(f: &str, status: Code) -> bool {
        matches!(status, fmi::OK | fmi::WARNING | fmi::ERROR) || (status == fmi::DISCARD && may_discard(f))
    }

    fn path(s: St) -> &'static [&'static str] {
        match s {
            St::Instantiated => &["fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2SetReal"],
            St::InitializationMode => &["fmi2SetReal", "fmi2SetBoolean", "fmi2ExitInitializationMode"],
            St::Stepping => &["fmi2SetReal", "fmi2DoStep", "fmi2DoStep", "fmi2GetReal", "fmi2GetFMUstate"],
            St::StepFailed => &["fmi2DoStep", "fmi2SetFMUstate", "fmi2GetRealStatus", "fmi2Terminate"],
            St::Terminated | St::Error | St::Unknown => &["fmi2Reset", "fmi2SetFMUstate", "fmi2GetReal"],
        }
    }

    fn instantiates(f: &str) -> bool {
        f == "fmi2Instantiate"
    }

    fn takes_array(f: &str) -> bool {
        matches!(
            f,
            "fmi2SetDebugLogging"
                | "fmi2DeSerializeFMUstate"
                | "fmi2GetReal"
                | "fmi2SetReal"
                | "fmi2GetBoolean"
                | "fmi2SetBoolean"
                | "fmi2GetInteger"
                | "fmi2SetInteger"
                | "fmi2GetString"
                | "fmi2SetString"
        )
    }

    fn static_string(&self, f: &str) -> Option<(*const c_char, &'static str)> {
        // SAFETY: no arguments; the result is a static string.
        unsafe {
            match f {
                "fmi2GetVersion" => Some((self.lib.fmi2GetVersion(), "2.0")),
                "fmi2GetTypesPlatform" => Some((self.lib.fmi2GetTypesPlatform(), "default")),
                _ => None,
            }
        }
    }

    /// `fmi2Instantiate` with random arguments.
    fn instantiate(s: &mut Sequence<Self>, report: &mut Report, f: &'static str) {
        let fmu = s.fmu;
        let name = format!("fuzz-{}-{}", s.case, s.instances.len() + s.trace.len());
        let cname = CString::new(name.clone()).expect("no NUL");
        let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").expect("no NUL");
        let variant = s.r.random_range(0..100);
        let (guid, kind, functions, instance_name, logger): (*const c_char, _, *const fmi2CallbackFunctions, _, _) =
            match variant {
                0..85 => (fmu.guid.as_ptr(), fmi2Type_fmi2CoSimulation, &*fmu.callbacks, cname.as_ptr(), true),
                85..90 => (fmu.guid.as_ptr(), fmi2Type_fmi2CoSimulation, &*fmu.no_logger, cname.as_ptr(), false),
                90..94 => (wrong.as_ptr(), fmi2Type_fmi2CoSimulation, &*fmu.callbacks, cname.as_ptr(), true),
                94..96 => (ptr::null(), fmi2Type_fmi2CoSimulation, &*fmu.callbacks, cname.as_ptr(), true),
                96..98 => (fmu.guid.as_ptr(), fmi2Type_fmi2ModelExchange, &*fmu.callbacks, cname.as_ptr(), true),
                98 => (fmu.guid.as_ptr(), fmi2Type_fmi2CoSimulation, &*fmu.callbacks, ptr::null(), true),
                _ => (fmu.guid.as_ptr(), fmi2Type_fmi2CoSimulation, ptr::null(), cname.as_ptr(), false),
            };
        // SAFETY: every pointer is NULL or valid for the call.
        let c = unsafe { fmu.lib.fmi2Instantiate(instance_name, kind, guid, fmu.resources.as_ptr(), functions, 0, 0) };
        s.instantiated(report, f, variant, Some(variant < 90), fmi::Instance::new(c, name, logger));
    }

    unsafe fn body(s: &mut Sequence<Self>, report: &mut Report, call: &mut Call) -> Code {
        let (fmu, c, n) = (s.fmu, call.c, call.n);
        let lib = &fmu.lib;
        let null_array = call.null_array;
        // SAFETY (all calls): arrays hold at least `n` elements or are NULL;
        // out-pointers are valid or NULL.
        unsafe {
            match call.f {
                "fmi2SetupExperiment" => {
                    let e = s.experiment(call);
                    let (t, stop) = e;
                    let st = lib.fmi2SetupExperiment(c, 0, 0.0, t, stop.is_some() as fmi2Boolean, stop.unwrap_or(0.0));
                    s.experiment_set(call, e, st);
                    st
                }
                "fmi2EnterInitializationMode" => lib.fmi2EnterInitializationMode(c),
                "fmi2ExitInitializationMode" => lib.fmi2ExitInitializationMode(c),
                "fmi2Terminate" => lib.fmi2Terminate(c),
                "fmi2Reset" => lib.fmi2Reset(c),
                "fmi2GetReal" => s.reals(report, call, true, |vp, xp| lib.fmi2GetReal(c, vp, n, xp)),
                "fmi2SetReal" => s.reals(report, call, false, |vp, xp| lib.fmi2SetReal(c, vp, n, xp)),
                "fmi2GetBoolean" => s.booleans(call, true, |vp, xp| lib.fmi2GetBoolean(c, vp, n, xp)),
                "fmi2SetBoolean" => s.booleans(call, false, |vp, xp| lib.fmi2SetBoolean(c, vp, n, xp)),
                "fmi2GetInteger" | "fmi2SetInteger" | "fmi2GetString" | "fmi2SetString" => {
                    let vrs: Vec<u32> = (0..n).map(|_| s.r.random_range(0..300)).collect();
                    if n > 0 {
                        call.refuse("the FMU has no Integer or String variables");
                    }
                    let vp = if null_array { ptr::null() } else { vrs.as_ptr() };
                    let mut ints = [0 as fmi2Integer; 8];
                    let mut strs = [ptr::null::<c_char>(); 8];
                    let empty = c"";
                    let set_strs = [empty.as_ptr(); 8];
                    match call.f {
                        "fmi2GetInteger" => {
                            lib.fmi2GetInteger(c, vp, n, if null_array { ptr::null_mut() } else { ints.as_mut_ptr() })
                        }
                        "fmi2SetInteger" => {
                            lib.fmi2SetInteger(c, vp, n, if null_array { ptr::null() } else { ints.as_ptr() })
                        }
                        "fmi2GetString" => {
                            lib.fmi2GetString(c, vp, n, if null_array { ptr::null_mut() } else { strs.as_mut_ptr() })
                        }
                        _ => lib.fmi2SetString(c, vp, n, if null_array { ptr::null() } else { set_strs.as_ptr() }),
                    }
                }
                "fmi2GetDirectionalDerivative" => {
                    call.refuse("providesDirectionalDerivative is false");
                    let vrs = [1u32; 8];
                    let mut out = [0.0; 8];
                    lib.fmi2GetDirectionalDerivative(
                        c,
                        vrs.as_ptr(),
                        n,
                        vrs.as_ptr(),
                        n,
                        out.as_ptr(),
                        out.as_mut_ptr(),
                    )
                }
                "fmi2SetRealInputDerivatives" if fmu.can_interpolate_inputs => {
                    // Order 1 of continuous Real inputs with finite values is offered;
                    // anything else (another variable, another order, NaN, ±inf) is
                    // refused. Half the calls ask for exactly what is offered.
                    let reals = &fmu.common.variables.reals;
                    let inputs: Vec<u32> =
                        reals.iter().filter(|(_, c)| *c == Causality::Input).map(|(vr, _)| *vr).collect();
                    let (mut vrs, mut order, mut values) = ([0u32; 8], [1 as fmi2Integer; 8], [0.0; 8]);
                    let wanted = !inputs.is_empty() && s.r.random_bool(0.5);
                    for k in 0..n.min(8) {
                        if wanted {
                            vrs[k] = inputs[s.r.random_range(0..inputs.len())];
                            values[k] = s.r.random_range(-2e3..2e3);
                        } else {
                            vrs[k] = reals[s.r.random_range(0..reals.len())].0;
                            order[k] = s.r.random_range(-1..=3);
                            values[k] = any_double(&mut s.r);
                            let offered = inputs.contains(&vrs[k]) && order[k] == 1 && values[k].is_finite();
                            if !offered {
                                call.refuse("derivative of a non-input, of an order other than 1, or not finite");
                            }
                        }
                    }
                    lib.fmi2SetRealInputDerivatives(c, vrs.as_ptr(), n, order.as_ptr(), values.as_ptr())
                }
                "fmi2SetRealInputDerivatives" | "fmi2GetRealOutputDerivatives" => {
                    call.refuse(if call.f == "fmi2SetRealInputDerivatives" {
                        "canInterpolateInputs is false"
                    } else {
                        "maxOutputDerivativeOrder is 0"
                    });
                    let vrs = [0u32; 8];
                    let order = [1 as fmi2Integer; 8];
                    let mut values = [0.0; 8];
                    if call.f == "fmi2SetRealInputDerivatives" {
                        lib.fmi2SetRealInputDerivatives(c, vrs.as_ptr(), n, order.as_ptr(), values.as_ptr())
                    } else {
                        lib.fmi2GetRealOutputDerivatives(c, vrs.as_ptr(), n, order.as_ptr(), values.as_mut_ptr())
                    }
                }
                "fmi2DoStep" => {
                    let (t, h) = s.step_arguments(call);
                    let st = lib.fmi2DoStep(c, t, h, s.r.random_bool(0.5) as fmi2Boolean);
                    s.stepped(call, t, h, st);
                    st
                }
                "fmi2CancelStep" => lib.fmi2CancelStep(c),
                "fmi2GetStatus"
                | "fmi2GetRealStatus"
                | "fmi2GetIntegerStatus"
                | "fmi2GetBooleanStatus"
                | "fmi2GetStringStatus" => {
                    let kind = s.r.random_range(0..5) as fmi2StatusKind;
                    let null_out = s.r.random_bool(0.05);
                    let mut status_out: fmi2Status = 0;
                    let mut real_out = 0.0;
                    let mut int_out: fmi2Integer = 0;
                    let mut bool_out: fmi2Boolean = 0;
                    let mut str_out: fmi2String = ptr::null();
                    match call.f {
                        "fmi2GetStatus" => {
                            lib.fmi2GetStatus(c, kind, if null_out { ptr::null_mut() } else { &mut status_out })
                        }
                        "fmi2GetRealStatus" => {
                            lib.fmi2GetRealStatus(c, kind, if null_out { ptr::null_mut() } else { &mut real_out })
                        }
                        "fmi2GetIntegerStatus" => {
                            lib.fmi2GetIntegerStatus(c, kind, if null_out { ptr::null_mut() } else { &mut int_out })
                        }
                        "fmi2GetBooleanStatus" => {
                            lib.fmi2GetBooleanStatus(c, kind, if null_out { ptr::null_mut() } else { &mut bool_out })
                        }
                        _ => lib.fmi2GetStringStatus(c, kind, if null_out { ptr::null_mut() } else { &mut str_out }),
                    }
                }
                _ => {
                    call.refuse("a Model Exchange function of a Co-Simulation instance");
                    lib.fmi2SetTime(c, 0.0)
                }
            }
        }
    }

    crate::forward_to_library! {
        free_instance(c: Handle) = fmi2FreeInstance;
        set_debug_logging(c: Handle, on: bool, n: usize, categories: *const *const c_char) -> Code = fmi2SetDebugLogging;
        get_state(c: Handle, out: *mut Handle) -> Code = fmi2GetFMUstate;
        set_state(c: Handle, s: Handle) -> Code = fmi2SetFMUstate;
        free_state(c: Handle, s: *mut Handle) -> Code = fmi2FreeFMUstate;
        state_size(c: Handle, s: Handle, size: *mut usize) -> Code = fmi2SerializedFMUstateSize;
        serialize(c: Handle, s: Handle, bytes: *mut u8, size: usize) -> Code = fmi2SerializeFMUstate;
        deserialize(c: Handle, bytes: *const u8, size: usize, out: *mut Handle) -> Code = fmi2DeSerializeFMUstate;
        exit_initialization(c: Handle) -> Code = fmi2ExitInitializationMode;
        terminate(c: Handle) -> Code = fmi2Terminate;
    }

    unsafe fn plain_instance(&self, key: usize) -> (Handle, String) {
        let name = format!("probe-{key}");
        let cname = CString::new(name.clone()).expect("no NUL");
        let c = unsafe {
            self.lib.fmi2Instantiate(
                cname.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                self.guid.as_ptr(),
                self.resources.as_ptr(),
                &*self.callbacks,
                0,
                0,
            )
        };
        (c, name)
    }

    unsafe fn enter_initialization(&self, c: Handle) -> Code {
        unsafe { self.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0).max(self.lib.fmi2EnterInitializationMode(c)) }
    }

    unsafe fn set_reals(&self, c: Handle, vrs: &[u32], values: &[f64]) -> Code {
        unsafe { self.lib.fmi2SetReal(c, vrs.as_ptr(), vrs.len().min(values.len()), values.as_ptr()) }
    }

    unsafe fn get_reals(&self, c: Handle, vrs: &[u32], out: &mut [f64]) -> Code {
        unsafe { self.lib.fmi2GetReal(c, vrs.as_ptr(), vrs.len().min(out.len()), out.as_mut_ptr()) }
    }

    unsafe fn step(&self, c: Handle, t: f64, h: f64) -> Code {
        unsafe { self.lib.fmi2DoStep(c, t, h, 0) }
    }
}
