//! FMI 2.0 Co-Simulation over any [`Model`]: the allowed-states table, the
//! logger, and one generic function per exported function (common and
//! Co-Simulation functions of `fmi2Functions.h`). [`export_fmi2!`] writes
//! the `extern "C"` symbols of a model, each forwarding to its function
//! here; their signatures are checked against the standard's header types
//! of `fmi-sys` at compile time.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::{c_char, CString};
use std::ptr;

pub use fmi_sys::fmi2 as sys;
use sys::*;

use crate::description;
use crate::ffi::{self, array, array_mut, call, guarded, state, text, ModeNames};
use crate::instance::{Instance, Mode, Modes, Sink, Status};
use crate::model::Model;

/// FMI 2.0's names of the modes.
pub const MODE_NAMES: ModeNames =
    ["Instantiated", "InitializationMode", "StepComplete", "StepFailed", "Terminated", "Error"];

const LIVE: Modes = Modes::ANY;
const INSTANTIATED: Modes = Modes::of(&[Mode::Instantiated]);
const SETTABLE: Modes = Modes::of(&[Mode::Instantiated, Mode::InitializationMode, Mode::Stepping]);
const READABLE: Modes =
    Modes::of(&[Mode::InitializationMode, Mode::Stepping, Mode::StepFailed, Mode::Terminated, Mode::Error]);
const SAVABLE: Modes =
    Modes::of(&[Mode::Instantiated, Mode::InitializationMode, Mode::Stepping, Mode::StepFailed, Mode::Terminated]);
const STEPPED: Modes = Modes::of(&[Mode::Stepping, Mode::StepFailed, Mode::Terminated]);

/// The allowed-states table (FMI 2.0, section 4.2.4), one mask a function.
pub mod allowed {
    use super::*;
    crate::__allowed_states! {
        fmi2SetDebugLogging: LIVE;
        fmi2SetupExperiment: INSTANTIATED;
        fmi2EnterInitializationMode: INSTANTIATED;
        fmi2ExitInitializationMode: Modes::of(&[Mode::InitializationMode]);
        fmi2Terminate: Modes::of(&[Mode::Stepping, Mode::StepFailed]);
        fmi2Reset: LIVE;
        fmi2GetReal: READABLE;
        fmi2GetInteger: READABLE;
        fmi2GetBoolean: READABLE;
        fmi2GetString: READABLE;
        fmi2SetReal: SETTABLE;
        fmi2SetInteger: SETTABLE;
        fmi2SetBoolean: SETTABLE;
        fmi2SetString: SETTABLE;
        fmi2GetFMUstate: SAVABLE;
        fmi2SetFMUstate: LIVE;
        fmi2FreeFMUstate: LIVE;
        fmi2SerializedFMUstateSize: LIVE;
        fmi2SerializeFMUstate: LIVE;
        fmi2DeSerializeFMUstate: LIVE;
        fmi2GetDirectionalDerivative: Modes::NONE;
        fmi2SetRealInputDerivatives: SETTABLE;
        fmi2GetRealOutputDerivatives: Modes::NONE;
        fmi2DoStep: Modes::of(&[Mode::Stepping]);
        fmi2CancelStep: Modes::NONE;
        fmi2GetStatus: STEPPED;
        fmi2GetRealStatus: STEPPED;
        fmi2GetIntegerStatus: STEPPED;
        fmi2GetBooleanStatus: STEPPED;
        fmi2GetStringStatus: STEPPED;
    }
}

/// The master's logger (`fmi2CallbackLogger`, whose message is a format
/// string: `%` is escaped).
struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    name: CString,
}

impl Sink for Logger {
    fn emit(&self, status: Status, category: &str, message: &str) {
        let Some(callback) = self.callback else { return };
        let text = CString::new(message.replace('\0', "").replace('%', "%%")).unwrap_or_default();
        let category = CString::new(category).unwrap_or_default();
        // SAFETY: NUL-terminated strings alive for the call; no conversion
        // directive is left in the format string.
        unsafe {
            callback(self.environment, self.name.as_ptr(), status as fmi2Status, category.as_ptr(), text.as_ptr())
        };
    }
}

fn status(s: Status) -> fmi2Status {
    s as fmi2Status
}

/// `call` with FMI 2.0's mode names.
unsafe fn run<M: Model>(
    c: fmi2Component,
    f: &ffi::Function,
    body: impl FnOnce(&mut Instance<M>) -> crate::instance::Res,
) -> fmi2Status {
    status(unsafe { call::<M>(c, f, &MODE_NAMES, body) })
}

/// The model's GUID (a hash of its FMI 2.0 model description).
pub fn guid<M: Model>(def: &'static M::Definition) -> String {
    description::fmi2_guid::<M>(def)
}

pub fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

pub fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

pub unsafe fn fmi2SetDebugLogging<M: Model>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &allowed::fmi2SetDebugLogging, |i| {
            let cats = array("categories", categories, nCategories)?;
            let names =
                cats.iter().map(|&p| text(p)).collect::<Option<Vec<_>>>().ok_or("a category name is a null pointer")?;
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            i.set_debug_logging(loggingOn != 0, &names)
        })
    }
}

pub unsafe fn fmi2Instantiate<M: Model>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    guarded(ptr::null_mut(), || unsafe {
        if functions.is_null() {
            return ptr::null_mut();
        }
        let f = &*functions;
        let name = text(instanceName).unwrap_or_default();
        let logger = Logger {
            callback: f.logger,
            environment: f.componentEnvironment,
            name: CString::new(name.replace('\0', "")).unwrap_or_default(),
        };
        let refuse = |why: &str| {
            logger.emit(Status::Error, "logStatusError", &format!("fmi2Instantiate: {why}"));
            ptr::null_mut()
        };
        if instanceName.is_null() || name.trim().is_empty() {
            return refuse("instanceName must be a non-empty string");
        }
        let resources = text(fmuResourceLocation).and_then(|uri| ffi::resource_folder(&uri));
        let def = match M::define(resources.as_deref()) {
            Ok(def) => def,
            Err(why) => return refuse(&why),
        };
        let expected = guid::<M>(def);
        let given = text(fmuGUID).unwrap_or_default();
        if given != expected {
            return refuse(&format!("GUID `{given}` is not this FMU's `{expected}`"));
        }
        if fmuType != fmi2Type_fmi2CoSimulation {
            return refuse("this FMU supports Co-Simulation only (fmuType must be fmi2CoSimulation)");
        }
        let inst = Instance::<M>::new(def, Box::new(logger), loggingOn != 0);
        inst.event("fmi2Instantiate");
        ffi::register(inst)
    })
}

pub unsafe fn fmi2FreeInstance<M: Model>(c: fmi2Component) {
    unsafe { ffi::free_instance::<M>(c, "fmi2FreeInstance") }
}

pub unsafe fn fmi2SetupExperiment<M: Model>(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &allowed::fmi2SetupExperiment, |i| {
            i.set_experiment(startTime, (stopTimeDefined != 0).then_some(stopTime))
        })
    }
}

pub unsafe fn fmi2EnterInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2EnterInitializationMode, |i| i.enter_initialization_mode()) }
}

pub unsafe fn fmi2ExitInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2ExitInitializationMode, |i| i.exit_initialization_mode()) }
}

pub unsafe fn fmi2Terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2Terminate, |i| i.terminate()) }
}

pub unsafe fn fmi2Reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2Reset, |i| i.reset()) }
}

pub unsafe fn fmi2GetReal<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &allowed::fmi2GetReal, |i| i.get_real(array("vr", vr, nvr)?, array_mut("value", value, nvr)?))
    }
}

pub unsafe fn fmi2GetBoolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &allowed::fmi2GetBoolean, |i| {
            ffi::get_booleans(i, array("vr", vr, nvr)?, array_mut("value", value, nvr)?, |b| b as fmi2Boolean)
        })
    }
}

pub unsafe fn fmi2SetReal<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2SetReal, |i| i.set_real(array("vr", vr, nvr)?, array("value", value, nvr)?)) }
}

pub unsafe fn fmi2SetBoolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &allowed::fmi2SetBoolean, |i| {
            ffi::set_booleans(i, array("vr", vr, nvr)?, array("value", value, nvr)?, |x| x != 0)
        })
    }
}

pub unsafe fn fmi2GetInteger<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2GetInteger, |_| ffi::no_variables(array("vr", vr, nvr)?)) }
}

pub unsafe fn fmi2GetString<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2GetString, |_| ffi::no_variables(array("vr", vr, nvr)?)) }
}

pub unsafe fn fmi2SetInteger<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2Integer,
) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2SetInteger, |_| ffi::no_variables(array("vr", vr, nvr)?)) }
}

pub unsafe fn fmi2SetString<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2SetString, |_| ffi::no_variables(array("vr", vr, nvr)?)) }
}

pub unsafe fn fmi2GetFMUstate<M: Model>(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2GetFMUstate, |i| state::save(i, FMUstate)) }
}

pub unsafe fn fmi2SetFMUstate<M: Model>(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2SetFMUstate, |i| state::restore(i, FMUstate)) }
}

pub unsafe fn fmi2FreeFMUstate<M: Model>(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2FreeFMUstate, |_| state::free::<M>(FMUstate)) }
}

pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2SerializedFMUstateSize, |_| state::size::<M>(FMUstate, size)) }
}

pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &allowed::fmi2SerializeFMUstate, |_| {
            state::serialize::<M>(FMUstate, serializedState as *mut u8, size)
        })
    }
}

pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &allowed::fmi2DeSerializeFMUstate, |i| {
            state::deserialize::<M>(i.definition(), serializedState as *const u8, size, FMUstate)
        })
    }
}

pub unsafe fn fmi2GetDirectionalDerivative<M: Model>(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    // Refused by its empty mask: providesDirectionalDerivative is false.
    unsafe { run::<M>(c, &allowed::fmi2GetDirectionalDerivative, |_| Ok(Status::Ok)) }
}

pub unsafe fn fmi2SetRealInputDerivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &allowed::fmi2SetRealInputDerivatives, |i| {
            i.set_input_rates(array("vr", vr, nvr)?, array("order", order, nvr)?, array("value", value, nvr)?)
        })
    }
}

pub unsafe fn fmi2GetRealOutputDerivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // Refused by its empty mask: maxOutputDerivativeOrder is 0.
    unsafe { run::<M>(c, &allowed::fmi2GetRealOutputDerivatives, |_| Ok(Status::Ok)) }
}

pub unsafe fn fmi2DoStep<M: Model>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2DoStep, |i| i.do_step(currentCommunicationPoint, communicationStepSize)) }
}

pub unsafe fn fmi2CancelStep<M: Model>(c: fmi2Component) -> fmi2Status {
    // Refused by its empty mask: fmi2DoStep never runs asynchronously.
    unsafe { run::<M>(c, &allowed::fmi2CancelStep, |_| Ok(Status::Ok)) }
}

pub unsafe fn fmi2GetStatus<M: Model>(c: fmi2Component, _s: fmi2StatusKind, _value: *mut fmi2Status) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2GetStatus, |_| Err("fmi2DoStep never returns fmi2Pending".into())) }
}

pub unsafe fn fmi2GetRealStatus<M: Model>(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    unsafe {
        run::<M>(c, &allowed::fmi2GetRealStatus, |i| {
            if s != fmi2StatusKind_fmi2LastSuccessfulTime || value.is_null() {
                return Err("only fmi2LastSuccessfulTime is a Real status, with a non-null value".into());
            }
            *value = i.time();
            Ok(Status::Ok)
        })
    }
}

pub unsafe fn fmi2GetIntegerStatus<M: Model>(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &allowed::fmi2GetIntegerStatus, |_| Err("no Integer status is defined for Co-Simulation".into()))
    }
}

pub unsafe fn fmi2GetBooleanStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &allowed::fmi2GetBooleanStatus, |_| {
            if s != fmi2StatusKind_fmi2Terminated || value.is_null() {
                return Err("only fmi2Terminated is a Boolean status, with a non-null value".into());
            }
            *value = fmi2False as fmi2Boolean;
            Ok(Status::Ok)
        })
    }
}

pub unsafe fn fmi2GetStringStatus<M: Model>(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsafe { run::<M>(c, &allowed::fmi2GetStringStatus, |_| Err("fmi2DoStep never returns fmi2Pending".into())) }
}

/// Exports the FMI 2.0 Co-Simulation functions of a [`Model`] from the
/// crate it is invoked in (a `staticlib` linked into the FMU's shared
/// library by `cargo xtask fmu`).
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::__export_fmi2! { $model;
            fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE() -> *const ::std::ffi::c_char;
            fmi2GetVersion: fmi2GetVersionTYPE() -> *const ::std::ffi::c_char;
            fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE(c: fmi2Component, on: fmi2Boolean, n: usize, categories: *const fmi2String) -> fmi2Status;
            fmi2Instantiate: fmi2InstantiateTYPE(name: fmi2String, ty: fmi2Type, guid: fmi2String, location: fmi2String,
                functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, on: fmi2Boolean) -> fmi2Component;
            fmi2FreeInstance: fmi2FreeInstanceTYPE(c: fmi2Component) -> ();
            fmi2SetupExperiment: fmi2SetupExperimentTYPE(c: fmi2Component, tol_defined: fmi2Boolean, tol: fmi2Real, start: fmi2Real,
                stop_defined: fmi2Boolean, stop: fmi2Real) -> fmi2Status;
            fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE(c: fmi2Component) -> fmi2Status;
            fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE(c: fmi2Component) -> fmi2Status;
            fmi2Terminate: fmi2TerminateTYPE(c: fmi2Component) -> fmi2Status;
            fmi2Reset: fmi2ResetTYPE(c: fmi2Component) -> fmi2Status;
            fmi2GetReal: fmi2GetRealTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Real) -> fmi2Status;
            fmi2GetInteger: fmi2GetIntegerTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Integer) -> fmi2Status;
            fmi2GetBoolean: fmi2GetBooleanTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Boolean) -> fmi2Status;
            fmi2GetString: fmi2GetStringTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2String) -> fmi2Status;
            fmi2SetReal: fmi2SetRealTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Real) -> fmi2Status;
            fmi2SetInteger: fmi2SetIntegerTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Integer) -> fmi2Status;
            fmi2SetBoolean: fmi2SetBooleanTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Boolean) -> fmi2Status;
            fmi2SetString: fmi2SetStringTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2String) -> fmi2Status;
            fmi2GetFMUstate: fmi2GetFMUstateTYPE(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
            fmi2SetFMUstate: fmi2SetFMUstateTYPE(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status;
            fmi2FreeFMUstate: fmi2FreeFMUstateTYPE(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
            fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status;
            fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE(c: fmi2Component, s: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status;
            fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE(c: fmi2Component, bytes: *const fmi2Byte, size: usize, s: *mut fmi2FMUstate) -> fmi2Status;
            fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE(c: fmi2Component, unknowns: *const fmi2ValueReference, n_unknowns: usize,
                knowns: *const fmi2ValueReference, n_knowns: usize, dv_known: *const fmi2Real,
                dv_unknown: *mut fmi2Real) -> fmi2Status;
            fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                order: *const fmi2Integer, v: *const fmi2Real) -> fmi2Status;
            fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                order: *const fmi2Integer, v: *mut fmi2Real) -> fmi2Status;
            fmi2DoStep: fmi2DoStepTYPE(c: fmi2Component, t: fmi2Real, h: fmi2Real, no_set_prior: fmi2Boolean) -> fmi2Status;
            fmi2CancelStep: fmi2CancelStepTYPE(c: fmi2Component) -> fmi2Status;
            fmi2GetStatus: fmi2GetStatusTYPE(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status;
            fmi2GetRealStatus: fmi2GetRealStatusTYPE(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status;
            fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Integer) -> fmi2Status;
            fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status;
            fmi2GetStringStatus: fmi2GetStringStatusTYPE(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2String) -> fmi2Status;
        }
    };
}

/// The names [`export_fmi2!`] exports, in its order.
pub const EXPORTS: [&str; 34] = [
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
];

#[macro_export]
#[doc(hidden)]
macro_rules! __export_fmi2 {
    ($model:ty; $($rest:tt)*) => {
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        mod fmi2_exports {
            #[allow(unused_imports)]
            use super::*;
            #[allow(unused_imports)]
            use $crate::fmi2::sys::*;
            $crate::__export_each! { $crate::fmi2, $model; $($rest)* }
        }
    };
}

/// One `#[no_mangle]` function per entry `name: nameTYPE(args) -> ret;`,
/// forwarding to `$module::name` (generic over the model unless it has no
/// argument), with a compile-time check that its type is the standard
/// header's `nameTYPE`.
#[macro_export]
#[doc(hidden)]
macro_rules! __export_each {
    ($module:path, $model:ty;) => {};
    ($module:path, $model:ty; $name:ident: $check:ident() -> $ret:ty; $($rest:tt)*) => {
        #[no_mangle]
        pub extern "C" fn $name() -> $ret {
            use $module as m;
            m::$name()
        }
        const _: $check = Some($name);
        $crate::__export_each! { $module, $model; $($rest)* }
    };
    ($module:path, $model:ty; $name:ident: $check:ident($($arg:ident: $ty:ty),*) -> $ret:ty; $($rest:tt)*) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            use $module as m;
            // SAFETY: the master's promises on the arguments (FMI).
            unsafe { m::$name::<$model>($($arg),*) }
        }
        const _: $check = Some($name);
        $crate::__export_each! { $module, $model; $($rest)* }
    };
}
