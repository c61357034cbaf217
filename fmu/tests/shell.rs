//! The FMI shell over a second, analytic model: an integrator
//! `x' = gain·u`, whose exact solution over a step with the input
//! `u + u̇ (t − t_c)` is `x + gain (u h + u̇ h²/2)`. The model knows nothing
//! of FMI; these tests drive it through the shell's generic FMI 2.0 and 3.0
//! functions (as the exported symbols do): input timing, modes, states,
//! logging, and a random sequence of calls with random arguments that must
//! give a legal status and never a panic.

use std::ffi::{c_char, c_void, CStr};
use std::ptr;
use std::sync::OnceLock;

use fmi_sys::fmi2::*;
use rotorbed_fmu::description::{self, Version};
use rotorbed_fmu::fmi2 as f2;
use rotorbed_fmu::fmi3 as f3;
use rotorbed_fmu::model::{
    DisplayUnit, Experiment, Kind, Model, ModelInfo, ReferenceExperiment, StepFailure, Variable,
};

#[derive(Clone)]
struct Gains {
    gain: f64,
    frozen_at_start: bool,
}

#[derive(Clone, Copy)]
struct Drive {
    u: f64,
    frozen: bool,
}

struct Integrator {
    gain: f64,
    x: f64,
}

/// A step of `u·h` beyond this is "too much for the solver": discarded.
const LIMIT: f64 = 1e6;

impl Model for Integrator {
    type Parameters = Gains;
    type Inputs = Drive;
    type Definition = ();
    const INFO: ModelInfo = ModelInfo {
        name: "integrator",
        identifier: "integrator",
        description: "x' = gain u",
        version: "1",
        experiment: Experiment { start: 0.0, stop: 1.0, step: 0.1 },
        reference: ReferenceExperiment { description: "u = 1", stop: 1.0, step: 0.1, inputs: &[("u", 1.0)] },
        display_units: &[DisplayUnit { unit: "m/s", name: "km/h", factor: 3.6 }],
        direct_feedthrough: false,
        documentation: "<p>An integrator.</p>",
    };
    fn define(_: Option<&std::path::Path>) -> Result<&'static (), String> {
        Ok(&())
    }

    fn state_bytes(_: &()) -> usize {
        8
    }

    fn variables(_: &'static ()) -> &'static [Variable<Self>] {
        static V: OnceLock<Vec<Variable<Integrator>>> = OnceLock::new();
        V.get_or_init(|| {
            vec![
                Variable {
                    name: "u",
                    value_reference: 1,
                    description: "rate",
                    kind: Kind::RealInput {
                        unit: "m/s",
                        display_unit: Some("km/h"),
                        get: Box::new(|d: &Drive| d.u),
                        set: Box::new(|d: &mut Drive, x| d.u = x),
                    },
                },
                Variable {
                    name: "frozen",
                    value_reference: 2,
                    description: "x holds",
                    kind: Kind::BooleanInput {
                        get: Box::new(|d: &Drive| d.frozen),
                        set: Box::new(|d: &mut Drive, x| d.frozen = x),
                    },
                },
                Variable {
                    name: "x",
                    value_reference: 3,
                    description: "integral",
                    kind: Kind::RealOutput { unit: "m", get: Box::new(|m: &Integrator| m.x) },
                },
                Variable {
                    name: "positive",
                    value_reference: 4,
                    description: "x > 0",
                    kind: Kind::BooleanOutput { get: Box::new(|m: &Integrator| m.x > 0.0) },
                },
                Variable {
                    name: "gain",
                    value_reference: 5,
                    description: "gain",
                    kind: Kind::RealParameter {
                        unit: "1",
                        get: Box::new(|p: &Gains| p.gain),
                        set: Box::new(|p: &mut Gains, x| p.gain = x),
                    },
                },
                Variable {
                    name: "frozen_at_start",
                    value_reference: 6,
                    description: "unused flag",
                    kind: Kind::BooleanParameter {
                        get: Box::new(|p: &Gains| p.frozen_at_start),
                        set: Box::new(|p: &mut Gains, x| p.frozen_at_start = x),
                    },
                },
            ]
        })
    }

    fn default_parameters(_: &()) -> Gains {
        Gains { gain: 1.0, frozen_at_start: false }
    }

    fn default_inputs() -> Drive {
        Drive { u: 0.0, frozen: false }
    }

    fn new(_: &'static (), p: &Gains) -> Result<Self, String> {
        if !(p.gain.is_finite() && p.gain > 0.0) {
            return Err(format!("parameter `gain` = {} is invalid: it must be positive", p.gain));
        }
        Ok(Self { gain: p.gain, x: 0.0 })
    }

    fn step(&mut self, h: f64, u: &Drive, rate: &Drive) -> Result<(), StepFailure> {
        if h > 100.0 {
            return Err(StepFailure::Error(format!("a step of {h} s is too long for this model")));
        }
        if (u.u * h).abs() > LIMIT {
            return Err(StepFailure::Discard("the change is too large".into()));
        }
        if !u.frozen {
            self.x += self.gain * (u.u * h + 0.5 * rate.u * h * h);
        }
        Ok(())
    }

    fn state(&self) -> Vec<u8> {
        self.x.to_le_bytes().to_vec()
    }

    fn set_state(&mut self, b: &[u8]) -> Result<(), String> {
        self.x = f64::from_le_bytes(b.try_into().map_err(|_| "8 bytes".to_string())?);
        Ok(())
    }
}

type M = Integrator;

/// The messages an instance logged: (status, category, message).
#[derive(Default)]
struct Log(Vec<(u32, String, String)>);

/// The logger (fmi2CallbackLogger is variadic; a message without format
/// directives needs none of the variadic arguments, which stable Rust cannot
/// define: the function is called through the variadic type, as ctypes'
/// callbacks are).
unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    let log = unsafe { &mut *(env as *mut Log) };
    let s = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    log.0.push((status, s(category), s(message)));
}

struct Fmu {
    c: fmi2Component,
    log: Box<Log>,
    t: f64,
}

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

impl Fmu {
    fn new(logging: bool) -> Self {
        let mut log = Box::new(Log::default());
        let functions = fmi2CallbackFunctions {
            // SAFETY: see `logger`.
            logger: Some(unsafe {
                std::mem::transmute::<
                    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String),
                    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
                >(logger)
            }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &mut *log as *mut Log as *mut c_void,
        };
        let guid = std::ffi::CString::new(f2::guid::<M>(&())).unwrap();
        let c = unsafe {
            f2::fmi2Instantiate::<M>(
                c"i".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &functions,
                0,
                logging as i32,
            )
        };
        assert!(!c.is_null());
        Self { c, log, t: 0.0 }
    }

    fn start(logging: bool) -> Self {
        let f = Self::new(logging);
        unsafe {
            assert_eq!(f2::fmi2SetupExperiment::<M>(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(f2::fmi2EnterInitializationMode::<M>(f.c), OK);
            assert_eq!(f2::fmi2ExitInitializationMode::<M>(f.c), OK);
        }
        f
    }

    fn set_u(&self, u: f64) -> fmi2Status {
        unsafe { f2::fmi2SetReal::<M>(self.c, &1, 1, &u) }
    }

    fn set_rate(&self, order: i32, rate: f64) -> fmi2Status {
        unsafe { f2::fmi2SetRealInputDerivatives::<M>(self.c, &1, 1, &order, &rate) }
    }

    fn step(&mut self, h: f64) -> fmi2Status {
        let s = unsafe { f2::fmi2DoStep::<M>(self.c, self.t, h, 0) };
        if s == OK {
            self.t += h;
        }
        s
    }

    fn x(&self) -> f64 {
        let mut x = f64::NAN;
        assert_eq!(unsafe { f2::fmi2GetReal::<M>(self.c, &3, 1, &mut x) }, OK);
        x
    }

    fn errors(&self) -> Vec<&str> {
        self.log.0.iter().filter(|e| e.0 >= ERROR).map(|e| e.2.as_str()).collect()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { f2::fmi2FreeInstance::<M>(self.c) };
    }
}

#[test]
fn held_input_is_the_value_set_at_the_communication_point() {
    let mut f = Fmu::start(false);
    assert_eq!(f.set_u(2.0), OK);
    assert_eq!(f.step(0.5), OK);
    assert_eq!(f.x(), 1.0);
    // The next value acts from the next communication point on.
    assert_eq!(f.set_u(3.0), OK);
    assert_eq!(f.step(0.25), OK);
    assert_eq!(f.x(), 1.75);
    // Held over further steps until set again.
    assert_eq!(f.step(0.25), OK);
    assert_eq!(f.x(), 2.5);
}

#[test]
fn input_derivative_ramps_the_input_over_the_step_and_holds_until_set_again() {
    let mut f = Fmu::start(false);
    f.set_u(1.0);
    assert_eq!(f.set_rate(1, 4.0), OK);
    assert_eq!(f.step(0.5), OK);
    // ∫₀^½ (1 + 4t) dt = 0.5 + 0.5
    assert_eq!(f.x(), 1.0);
    // The master continues the ramp: u = 3 at t = 0.5, the derivative held.
    f.set_u(3.0);
    assert_eq!(f.step(0.5), OK);
    assert_eq!(f.x(), 1.0 + 1.5 + 0.5);
    // Derivative 0 holds the input again.
    f.set_rate(1, 0.0);
    assert_eq!(f.step(0.5), OK);
    assert_eq!(f.x(), 3.0 + 1.5);
    // The value read back is the one set (the input at the last communication point).
    let mut u = 0.0;
    unsafe { f2::fmi2GetReal::<M>(f.c, &1, 1, &mut u) };
    assert_eq!(u, 3.0);
}

#[test]
fn higher_derivative_orders_and_other_variables_are_refused_with_a_reason() {
    let f = Fmu::start(false);
    assert_eq!(f.set_rate(2, 1.0), ERROR);
    assert!(f.errors()[0].contains("order 2") && f.errors()[0].contains("order 1"), "{:?}", f.errors());
    let f = Fmu::start(false);
    assert_eq!(f.set_rate(0, 1.0), ERROR);
    let f = Fmu::start(false);
    assert_eq!(unsafe { f2::fmi2SetRealInputDerivatives::<M>(f.c, &3, 1, &1, &1.0) }, ERROR);
    assert!(f.errors()[0].contains("`x` is not a continuous Real input"), "{:?}", f.errors());
    let f = Fmu::start(false);
    assert_eq!(f.set_rate(1, f64::NAN), ERROR);
    assert!(f.errors()[0].contains("not finite"));
}

#[test]
fn calls_out_of_their_modes_are_refused_naming_the_function_and_the_modes() {
    let mut f = Fmu::new(false);
    assert_eq!(f.step(0.1), ERROR);
    assert_eq!(f.errors(), ["fmi2DoStep: not allowed in Instantiated (only in StepComplete)"]);
    // Error mode: reset brings the instance back.
    assert_eq!(unsafe { f2::fmi2Reset::<M>(f.c) }, OK);
    let f = Fmu::start(false);
    assert_eq!(
        unsafe {
            f2::fmi2GetDirectionalDerivative::<M>(f.c, ptr::null(), 0, ptr::null(), 0, ptr::null(), ptr::null_mut())
        },
        ERROR
    );
    assert!(f.errors()[0].starts_with("fmi2GetDirectionalDerivative: never allowed"), "{:?}", f.errors());
    // A fixed parameter after initialization.
    let f = Fmu::start(false);
    assert_eq!(unsafe { f2::fmi2SetReal::<M>(f.c, &5, 1, &2.0) }, ERROR);
    assert!(f.errors()[0].contains("`gain` is a fixed parameter"));
    // An output, the independent variable, an unknown reference.
    for (vr, words) in [(3, "`x` is an output"), (0, "`time` is the independent variable"), (99, "value reference 99")]
    {
        let f = Fmu::start(false);
        assert_eq!(unsafe { f2::fmi2SetReal::<M>(f.c, &vr, 1, &2.0) }, ERROR);
        assert!(f.errors()[0].contains(words), "{:?}", f.errors());
    }
}

#[test]
fn a_bad_parameter_is_refused_when_the_model_is_built() {
    let f = Fmu::new(false);
    unsafe {
        f2::fmi2EnterInitializationMode::<M>(f.c);
        assert_eq!(f2::fmi2SetReal::<M>(f.c, &5, 1, &-1.0), OK);
        assert_eq!(f2::fmi2ExitInitializationMode::<M>(f.c), ERROR);
    }
    assert!(f.errors()[0].contains("parameter `gain` = -1 is invalid"), "{:?}", f.errors());
}

#[test]
fn a_discarded_step_keeps_the_state_and_a_restored_state_retries_it() {
    let mut f = Fmu::start(false);
    f.set_u(1.0);
    f.step(1.0);
    let mut saved: fmi2FMUstate = ptr::null_mut();
    assert_eq!(unsafe { f2::fmi2GetFMUstate::<M>(f.c, &mut saved) }, OK);
    f.set_u(2e6);
    assert_eq!(f.step(1.0), DISCARD);
    let discards: Vec<_> = f.log.0.iter().filter(|e| e.0 == DISCARD).collect();
    assert_eq!(discards.len(), 1);
    assert_eq!(discards[0].1, "logStatusDiscard");
    let mut last = 0.0;
    assert_eq!(unsafe { f2::fmi2GetRealStatus::<M>(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut last) }, OK);
    assert_eq!((last, f.x()), (1.0, 1.0));
    // StepFailed: no further step without restoring a state (FMI 2.0).
    assert_eq!(f.step(1.0), ERROR);
    assert!(f.errors()[0].contains("not allowed in Error") || f.errors()[0].contains("StepFailed"));
    assert_eq!(unsafe { f2::fmi2SetFMUstate::<M>(f.c, saved) }, OK);
    f.set_u(1.0);
    assert_eq!(f.step(1.0), OK);
    assert_eq!(f.x(), 2.0);
    assert_eq!(unsafe { f2::fmi2FreeFMUstate::<M>(f.c, &mut saved) }, OK);
    assert!(saved.is_null());
}

#[test]
fn serialized_states_carry_values_derivatives_and_the_model_and_refuse_corruption() {
    let mut a = Fmu::start(false);
    a.set_u(1.0);
    a.set_rate(1, 2.0);
    a.step(0.5);
    let mut s: fmi2FMUstate = ptr::null_mut();
    let mut n = 0usize;
    let bytes = unsafe {
        f2::fmi2GetFMUstate::<M>(a.c, &mut s);
        assert_eq!(f2::fmi2SerializedFMUstateSize::<M>(a.c, s, &mut n), OK);
        let mut b = vec![0u8; n];
        assert_eq!(f2::fmi2SerializeFMUstate::<M>(a.c, s, b.as_mut_ptr() as *mut c_char, n), OK);
        f2::fmi2FreeFMUstate::<M>(a.c, &mut s);
        b
    };
    a.step(0.5);
    // Into a fresh instance (other parameters, not initialized).
    let mut b = Fmu::new(false);
    unsafe {
        let mut r: fmi2FMUstate = ptr::null_mut();
        assert_eq!(f2::fmi2DeSerializeFMUstate::<M>(b.c, bytes.as_ptr() as *const c_char, n, &mut r), OK);
        assert_eq!(f2::fmi2SetFMUstate::<M>(b.c, r), OK);
        f2::fmi2FreeFMUstate::<M>(b.c, &mut r);
    }
    b.t = 0.5;
    assert_eq!(b.step(0.5), OK);
    assert_eq!(b.x(), a.x());
    // Corrupt bytes: a wrong length, a flipped header, a NaN input, a bad Boolean.
    let mut nan = bytes.clone();
    nan[17 + 16..17 + 24].copy_from_slice(&f64::NAN.to_le_bytes());
    let mut flag = bytes.clone();
    flag[17 + 16 + 16] = 7;
    for (bad, word) in
        [(bytes[..n - 1].to_vec(), "bytes"), (vec![0u8; n], "header"), (nan, "not finite"), (flag, "Boolean")]
    {
        let f = Fmu::start(false);
        let mut r: fmi2FMUstate = ptr::null_mut();
        let st = unsafe { f2::fmi2DeSerializeFMUstate::<M>(f.c, bad.as_ptr() as *const c_char, bad.len(), &mut r) };
        assert_eq!(st, ERROR);
        assert!(r.is_null());
        assert!(f.errors()[0].contains(word), "{word}: {:?}", f.errors());
    }
}

#[test]
fn logging_follows_the_categories_and_errors_always_go_through() {
    let f = Fmu::start(true);
    assert!(f.log.0.iter().any(|e| e.1 == "logEvents"));
    let g = Fmu::start(false);
    assert!(g.log.0.is_empty());
    let cats = [c"logEvents".as_ptr()];
    unsafe { assert_eq!(f2::fmi2SetDebugLogging::<M>(g.c, 1, 1, cats.as_ptr()), OK) };
    unsafe { f2::fmi2Terminate::<M>(g.c) };
    assert_eq!(g.log.0.last().map(|e| e.1.as_str()), Some("logEvents"));
    let bad = [c"logNothing".as_ptr()];
    unsafe { assert_eq!(f2::fmi2SetDebugLogging::<M>(g.c, 1, 1, bad.as_ptr()), ERROR) };
    assert!(g.errors()[0].contains("unknown log category `logNothing`"));
    // '%' reaches a printf-style logger as text.
    let h = Fmu::start(false);
    let pct = [c"100%s".as_ptr()];
    unsafe { f2::fmi2SetDebugLogging::<M>(h.c, 1, 1, pct.as_ptr()) };
    assert!(h.errors()[0].contains("100%%s"), "{:?}", h.errors());
}

#[test]
fn the_description_of_another_model_declares_its_variables() {
    let x2 = description::xml::<M>(&(), Version::Fmi2);
    assert!(x2.contains(r#"<DisplayUnit name="km/h" factor="3.6"/>"#));
    assert!(x2.contains(r#"name="frozen" valueReference="2" causality="input" variability="discrete""#));
    let x3 = description::xml::<M>(&(), Version::Fmi3);
    assert!(x3.contains(r#"<Boolean name="positive" valueReference="4" causality="output" variability="discrete""#));
    assert!(x3.contains(&format!(r#"instantiationToken="{}""#, f3::token::<M>(&()))));
}

/// A small deterministic generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn real(&mut self) -> f64 {
        [0.0, -0.0, 1.0, -1e-3, 1e-300, 1e300, f64::NAN, f64::INFINITY, -f64::INFINITY, 0.5, 2e6]
            [self.below(11) as usize]
    }
}

#[test]
fn random_calls_with_random_arguments_give_legal_statuses_and_never_panic() {
    let mut rng = Rng(7);
    let mut states: Vec<fmi2FMUstate> = vec![ptr::null_mut(), 0x10 as fmi2FMUstate];
    for _round in 0..40 {
        let mut f = Fmu::new(rng.below(2) == 0);
        for _ in 0..150 {
            let vrs = [rng.below(8) as u32, rng.below(8) as u32];
            let n = rng.below(3) as usize;
            let vr_ptr = if rng.below(6) == 0 { ptr::null() } else { vrs.as_ptr() };
            let mut reals = [rng.real(), rng.real()];
            let mut ints = [rng.below(4) as i32 - 1, 1];
            let real_ptr = if rng.below(6) == 0 { ptr::null_mut() } else { reals.as_mut_ptr() };
            let state = states[rng.below(states.len() as u64) as usize];
            let s = unsafe {
                match rng.below(18) {
                    0 => f2::fmi2SetupExperiment::<M>(f.c, 0, 0.0, rng.real(), 0, 0.0),
                    1 => f2::fmi2EnterInitializationMode::<M>(f.c),
                    2 => f2::fmi2ExitInitializationMode::<M>(f.c),
                    3 => f2::fmi2DoStep::<M>(f.c, if rng.below(2) == 0 { f.t } else { rng.real() }, rng.real(), 0),
                    4 => f2::fmi2SetReal::<M>(f.c, vr_ptr, n, real_ptr),
                    5 => f2::fmi2GetReal::<M>(f.c, vr_ptr, n, real_ptr),
                    6 => f2::fmi2SetBoolean::<M>(f.c, vr_ptr, n, ints.as_ptr()),
                    7 => f2::fmi2GetBoolean::<M>(f.c, vr_ptr, n, ints.as_mut_ptr()),
                    8 => f2::fmi2SetRealInputDerivatives::<M>(f.c, vr_ptr, n, ints.as_ptr(), real_ptr),
                    9 => {
                        let mut s = state;
                        let st = f2::fmi2GetFMUstate::<M>(f.c, &mut s);
                        states.push(s);
                        st
                    }
                    10 => f2::fmi2SetFMUstate::<M>(f.c, state),
                    11 => {
                        let i = rng.below(states.len() as u64) as usize;
                        f2::fmi2FreeFMUstate::<M>(f.c, &mut states[i])
                    }
                    12 => {
                        let mut buf = vec![0u8; rng.below(200) as usize];
                        f2::fmi2SerializeFMUstate::<M>(f.c, state, buf.as_mut_ptr() as *mut c_char, buf.len())
                    }
                    13 => {
                        let buf = vec![rng.below(256) as u8; rng.below(120) as usize];
                        let mut s = ptr::null_mut();
                        f2::fmi2DeSerializeFMUstate::<M>(f.c, buf.as_ptr() as *const c_char, buf.len(), &mut s)
                    }
                    14 => f2::fmi2Terminate::<M>(f.c),
                    15 => f2::fmi2Reset::<M>(f.c),
                    16 => f2::fmi2GetRealStatus::<M>(f.c, rng.below(5) as u32, real_ptr),
                    _ => f2::fmi2SetDebugLogging::<M>(f.c, 1, n, ptr::null()),
                }
            };
            assert!(s <= 4, "status {s}");
            if s == OK {
                f.t = unsafe {
                    let mut t = 0.0;
                    f2::fmi2GetReal::<M>(f.c, &0, 1, &mut t);
                    t
                };
            }
        }
        let panics: Vec<_> = f.log.0.iter().filter(|e| e.2.contains("panic")).collect();
        assert!(panics.is_empty(), "{panics:?}");
    }
    // Calls on a freed instance and on foreign pointers are refused without a crash.
    let f = Fmu::new(false);
    let c = f.c;
    drop(f);
    unsafe {
        assert_eq!(f2::fmi2DoStep::<M>(c, 0.0, 1.0, 0), ERROR);
        assert_eq!(f2::fmi2DoStep::<M>(ptr::null_mut(), 0.0, 1.0, 0), ERROR);
        f2::fmi2FreeInstance::<M>(c);
        f3::fmi3FreeInstance::<M>(0x1234 as *mut c_void);
    }
}

/// An FMI 3.0 Co-Simulation instance of `M` named "i", without logging,
/// asking for event mode or not.
unsafe fn instantiate_fmi3(token: &std::ffi::CStr, event_mode: bool) -> *mut c_void {
    unsafe {
        f3::fmi3InstantiateCoSimulation::<M>(
            c"i".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            event_mode,
            false,
            ptr::null(),
            0,
            ptr::null_mut(),
            None,
            None,
        )
    }
}

#[test]
fn fmi3_steps_report_the_last_successful_time_and_check_value_counts() {
    let token = std::ffi::CString::new(f3::token::<M>(&())).unwrap();
    unsafe {
        let c = instantiate_fmi3(&token, false);
        assert!(!c.is_null());
        assert_eq!(f3::fmi3EnterInitializationMode::<M>(c, false, 0.0, 2.0, false, 0.0), 0);
        assert_eq!(f3::fmi3ExitInitializationMode::<M>(c), 0);
        assert_eq!(f3::fmi3SetFloat64::<M>(c, &1, 1, &4.0, 1), 0);
        let (mut e, mut t, mut r, mut last) = (true, true, true, 0.0);
        assert_eq!(f3::fmi3DoStep::<M>(c, 2.0, 0.5, false, &mut e, &mut t, &mut r, &mut last), 0);
        assert_eq!((e, t, r, last), (false, false, false, 2.5));
        let mut x = [0.0; 2];
        assert_eq!(f3::fmi3GetFloat64::<M>(c, [0, 3].as_ptr(), 2, x.as_mut_ptr(), 2), 0);
        assert_eq!(x, [2.5, 2.0]);
        // nValues ≠ nValueReferences, NULL outputs of fmi3DoStep: errors, then reset.
        assert_eq!(f3::fmi3GetFloat64::<M>(c, [0, 3].as_ptr(), 2, x.as_mut_ptr(), 1), 3);
        f3::fmi3Reset::<M>(c);
        // Binary, of which the model has no variables: nValues is checked too
        // (none for no value reference).
        let (mut sizes, mut bins) = ([0usize; 2], [ptr::null::<u8>(); 2]);
        assert_eq!(f3::fmi3GetBinary::<M>(c, ptr::null(), 0, sizes.as_mut_ptr(), bins.as_mut_ptr(), 0), 0);
        assert_eq!(f3::fmi3GetBinary::<M>(c, ptr::null(), 0, sizes.as_mut_ptr(), bins.as_mut_ptr(), 2), 3);
        f3::fmi3Reset::<M>(c);
        assert_eq!(f3::fmi3SetBinary::<M>(c, ptr::null(), 0, sizes.as_ptr(), bins.as_ptr(), 1), 3);
        f3::fmi3Reset::<M>(c);
        assert_eq!(f3::fmi3EnterInitializationMode::<M>(c, false, 0.0, 0.0, false, 0.0), 0);
        f3::fmi3ExitInitializationMode::<M>(c);
        assert_eq!(f3::fmi3DoStep::<M>(c, 0.0, 0.5, false, ptr::null_mut(), &mut t, &mut r, &mut last), 3);
        // A discarded step: StepDiscarded, the last successful time kept.
        f3::fmi3Reset::<M>(c);
        f3::fmi3EnterInitializationMode::<M>(c, false, 0.0, 0.0, false, 0.0);
        f3::fmi3ExitInitializationMode::<M>(c);
        f3::fmi3SetFloat64::<M>(c, &1, 1, &1e7, 1);
        assert_eq!(f3::fmi3DoStep::<M>(c, 0.0, 0.5, false, &mut e, &mut t, &mut r, &mut last), 2);
        assert_eq!(last, 0.0);
        assert_eq!(f3::fmi3Terminate::<M>(c), 0);
        f3::fmi3FreeInstance::<M>(c);
        // Event mode is refused at instantiation.
        let c = instantiate_fmi3(&token, true);
        assert!(c.is_null());
    }
}

#[test]
fn no_step_goes_past_a_defined_stop_time() {
    // FMI 2.0: fmi2SetupExperiment(stopTimeDefined, stopTime).
    let mut f = Fmu::new(true);
    unsafe {
        assert_eq!(f2::fmi2SetupExperiment::<M>(f.c, 0, 0.0, 1.0, 1, 0.5), ERROR);
        assert!(f.errors().iter().any(|e| e.contains("fmi2SetupExperiment") && e.contains("stop time 0.5 s")));
        assert_eq!(f2::fmi2Reset::<M>(f.c), OK);
        assert_eq!(f2::fmi2SetupExperiment::<M>(f.c, 0, 0.0, 0.0, 1, f64::NAN), ERROR);
        assert_eq!(f2::fmi2Reset::<M>(f.c), OK);
        assert_eq!(f2::fmi2SetupExperiment::<M>(f.c, 0, 0.0, 0.0, 1, 0.3), OK);
        assert_eq!(f2::fmi2EnterInitializationMode::<M>(f.c), OK);
        assert_eq!(f2::fmi2ExitInitializationMode::<M>(f.c), OK);
    }
    // Three steps of 0.1 s end at the stop time (to rounding); one more goes past it.
    for _ in 0..3 {
        assert_eq!(f.step(0.1), OK);
    }
    assert_eq!(f.step(1e-3), ERROR);
    assert!(f.errors().last().unwrap().contains("goes past the stop time 0.3 s"));
    // Reset forgets the stop time.
    unsafe {
        assert_eq!(f2::fmi2Reset::<M>(f.c), OK);
        assert_eq!(f2::fmi2SetupExperiment::<M>(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        f2::fmi2EnterInitializationMode::<M>(f.c);
        f2::fmi2ExitInitializationMode::<M>(f.c);
    }
    f.t = 0.0;
    assert_eq!(f.step(1.0), OK);

    // FMI 3.0: fmi3EnterInitializationMode(…, stopTimeDefined, stopTime).
    let token = std::ffi::CString::new(f3::token::<M>(&())).unwrap();
    unsafe {
        let c = instantiate_fmi3(&token, false);
        assert_eq!(f3::fmi3EnterInitializationMode::<M>(c, false, 0.0, 2.0, true, 1.0), 3);
        f3::fmi3Reset::<M>(c);
        assert_eq!(f3::fmi3EnterInitializationMode::<M>(c, false, 0.0, 2.0, true, 2.5), 0);
        assert_eq!(f3::fmi3ExitInitializationMode::<M>(c), 0);
        let (mut e, mut t, mut r, mut last) = (true, true, true, 0.0);
        assert_eq!(f3::fmi3DoStep::<M>(c, 2.0, 0.5, false, &mut e, &mut t, &mut r, &mut last), 0);
        assert_eq!(last, 2.5);
        assert_eq!(f3::fmi3DoStep::<M>(c, 2.5, 0.5, false, &mut e, &mut t, &mut r, &mut last), 3);
        f3::fmi3FreeInstance::<M>(c);
    }
}
