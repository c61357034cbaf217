//! # rotorbed-embedded
//!
//! The rotorbed core on a Cortex-M, under QEMU (`mps2-an386`, Cortex-M4F;
//! or `mps2-an500`, Cortex-M7 with the double-precision FPU), printing over
//! semihosting what the host test (`tests/embedded_qemu.rs`) compares bit
//! for bit with the host core. The rotor is the core's paper rotor, or the
//! model image named by `ROTORBED_IMAGE` at build time (build.rs writes it
//! as the module `rotor`).
//!
//! ```text
//! rotorbed-embedded 1                       format version
//! rotor <name> <H> <N> <NL>                 an image's rotor and its simulator's sizes
//! cpuid <hex>                               SCB CPUID of the core that ran
//! h <f64 bits>                              the interval of every step (= the internal step)
//! run <name> <initial speed bits> <steps>   a simulator built at rest at that speed
//! start <name> <hex bytes>                  ... continued from this State::to_bytes()
//! o <name> <k> <speed bits> <outputs>       outputs after k steps (k = 0: as built), the
//!                                           step's target speed, every output as f64 bits:
//!                                           the paper rotor's the 14 of Outputs::NAMES in
//!                                           their order (rub.contact 0.0/1.0); an image's
//!                                           each probe's x and y, each rub's normal force,
//!                                           each rub's contact (0.0/1.0), the rotor angle,
//!                                           the drive torque (Simulator::readings)
//! state <name> <hex bytes>                  State::to_bytes() at the end of the run (an image's:
//!                                           every number of the state, see `state_bytes`)
//! ticks <name> <new> <first step> <rest>    SysTick ticks: building the simulator (in place,
//!                                           Simulator::rebuild), the first step (builds the
//!                                           step operator), the other steps
//! calibrate <instructions> <ticks>          a loop of known instruction count, timed
//! stackphase <name> <new> <first> <rest>   peak stack, bytes, of each phase (repainted between)
//! main sp <bytes>                          stack in use on entry to main
//! stack <peak bytes> <available bytes>      peak stack of the printed and timed passes, by painting
//! size simulator <bytes>                    size_of::<Simulator>()
//! size monitor <bytes>                      size_of::<Monitor>() (rotor::PROBES probes, RING revolutions)
//! end ok                                    then exit code 0 (any failure: a line `error ...`
//!                                           or `panic ...` and a non-zero exit code)
//! ```
//!
//! The monitored runs (after the runs above; `step_monitored`, a monitor
//! of `WINDOW` revolutions, docs/embedded.md has the lines' contents):
//!
//! ```text
//! mrun <name> <initial rpm bits> <final rpm bits> <steps>
//!                                           a simulator built at rest (then `start`, as above),
//!                                           its monitor started at its state, `steps` steps, the
//!                                           target speed linear in rpm from initial to final
//! m <name> <k> <rev> <n> <rpm> (<ecc> <att>)… <contact>… <impacts>… <lift>…
//!                                           revolution `rev` completed in step k (printed in
//!                                           the tick after it)
//! mp <name> <rev> <probe> <alert> <danger> <x: 1X µm, 1X °, ½X µm, direct µm, gap µm> <y: …> <smax µm>
//!                                           each probe's, after that `m` line (one a tick)
//! worst <name> <ticks> <k> <ticks> <ticks>  the worst tick (k ≥ 2: its step and telemetry), its
//!                                           k, the worst tick in which no revolution completed,
//!                                           the worst telemetry piece alone
//! ```
//!
//! Every run is done three times: once printing each step's outputs, once
//! timed without printing (so the tick counts hold only the simulator's
//! work), once measuring the stack of each phase; a monitored run twice,
//! printed (each step timed on its own for `worst`) and timed.
#![no_std]
#![no_main]

use core::fmt::{self, Write};
use core::panic::PanicInfo;
use core::sync::atomic::{AtomicU32, Ordering};

use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::{SCB, SYST};
use cortex_m_rt::{entry, exception, ExceptionFrame};
use cortex_m_semihosting::debug::{self, EXIT_FAILURE, EXIT_SUCCESS};
use cortex_m_semihosting::hio;
use rotorbed_core::monitor::{AlarmSettings, Indicators, Monitor};
use rotorbed_core::params::RPM;
use rotorbed_core::simulator::BuildError;
use rotorbed_core::stepper::NewmarkError;
use rotorbed_core::{Parameters, State, StepError};

/// The rotor: its name, sizes, simulator type `Sim`, parameters and
/// `new_in` (written by build.rs).
#[allow(unused_imports)]
mod rotor {
    include!(concat!(env!("OUT_DIR"), "/rotor.rs"));
}
use rotor::Sim;

/// The bytes of a state as printed and compared: the paper rotor's
/// `State::to_bytes()`.
#[cfg(not(rotorbed_image))]
const STATE_BYTES: usize = State::BYTES;
#[cfg(not(rotorbed_image))]
fn state_bytes(s: &State) -> [u8; STATE_BYTES] {
    s.to_bytes()
}

/// An image's (the byte form is the paper rotor's only): every number of
/// the state as little-endian f64 — displacements, velocities,
/// accelerations, then the rotor angle, speed, time, multiplier, contact
/// force and drive torque.
#[cfg(rotorbed_image)]
const STATE_BYTES: usize = 8 * (3 * rotor::N + 6);
#[cfg(rotorbed_image)]
fn state_bytes(s: &State<{ rotor::N }>) -> [u8; STATE_BYTES] {
    let k = &s.kinematics;
    let scalars = [s.rotor_angle, s.speed, s.time, s.multiplier, s.contact_force, s.drive_torque];
    let numbers = k.displacement.iter().chain(k.velocity.iter()).chain(k.acceleration.iter()).chain(scalars.iter());
    let mut out = [0; STATE_BYTES];
    for (chunk, v) in out.chunks_exact_mut(8).zip(numbers) {
        chunk.copy_from_slice(&v.to_le_bytes());
    }
    out
}

/// Internal steps of each run (unmonitored).
const STEPS: u32 = 200;

/// The monitor's window, revolutions (even: ½X).
const WINDOW: usize = 8;
/// The monitor's ring, revolutions: the window's, no more. Each
/// revolution kept is one record of 23 f32 a probe (`rotor::PROBES` of
/// them) and a few more, ~0.5 KB for five probes; the ring is most of the
/// monitor's RAM.
const RING: usize = 8;
/// The firmware's monitor: room for the rotor's probes (an image's own
/// count, not the core's capacity), a ring of `RING`.
type Mon = Monitor<{ rotor::PROBES }, RING>;

/// Internal steps of a monitored run: 11 revolutions at 3000 rpm, 320
/// steps each (the window filled after the first whole revolution, then
/// rolled over at least twice), or at 8000 rpm, 120 steps each.
const STEPS_3000: u32 = 3520;
const STEPS_8000: u32 = 1320;

/// What a run steps: built at rest at `initial_rpm` (and continued from
/// the state `start`, if given), then `steps` steps of one internal step
/// each, the target speed going linearly from `initial_rpm` to `final_rpm`
/// (constant when they are equal).
struct Run {
    name: &'static str,
    initial_rpm: f64,
    final_rpm: f64,
    start: Option<&'static [u8; STATE_BYTES]>,
    steps: u32,
}

/// The settled motion at 3000 rpm (disc 2 rubbing all round) and at
/// 8000 rpm (clear of the casing), computed by build.rs.
#[cfg(not(rotorbed_image))]
static SETTLED_3000: [u8; STATE_BYTES] = *include_bytes!(concat!(env!("OUT_DIR"), "/settled3000.bin"));
#[cfg(not(rotorbed_image))]
static SETTLED_8000: [u8; STATE_BYTES] = *include_bytes!(concat!(env!("OUT_DIR"), "/settled8000.bin"));

/// An image's rotor: from its static equilibrium (no settled states: the
/// host settles only the paper rotor), at constant speed at 3000 and
/// 8000 rpm and in a run-up 3000 → 3100 rpm, the paper rotor's start-up
/// runs of the same names.
#[cfg(rotorbed_image)]
const RUNS: [Run; 3] = [
    Run { name: "const3000", initial_rpm: 3000.0, final_rpm: 3000.0, start: None, steps: STEPS },
    Run { name: "const8000", initial_rpm: 8000.0, final_rpm: 8000.0, start: None, steps: STEPS },
    Run { name: "ramp3000", initial_rpm: 3000.0, final_rpm: 3100.0, start: None, steps: STEPS },
];

/// An image's monitored runs: those of `RUNS`, longer.
#[cfg(rotorbed_image)]
const MONITORED: [Run; 3] = [
    Run { name: "mconst3000", initial_rpm: 3000.0, final_rpm: 3000.0, start: None, steps: STEPS_3000 },
    Run { name: "mconst8000", initial_rpm: 8000.0, final_rpm: 8000.0, start: None, steps: STEPS_8000 },
    Run { name: "mramp3000", initial_rpm: 3000.0, final_rpm: 3100.0, start: None, steps: STEPS_3000 },
];

#[cfg(not(rotorbed_image))]
const RUNS: [Run; 7] = [
    // From the static equilibrium: the start-up, into the rub.
    Run { name: "const3000", initial_rpm: 3000.0, final_rpm: 3000.0, start: None, steps: STEPS },
    Run { name: "const4500", initial_rpm: 4500.0, final_rpm: 4500.0, start: None, steps: STEPS },
    Run { name: "const8000", initial_rpm: 8000.0, final_rpm: 8000.0, start: None, steps: STEPS },
    Run { name: "ramp3000", initial_rpm: 3000.0, final_rpm: 3100.0, start: None, steps: STEPS },
    // From the settled motion: what a step costs in steady operation,
    // rubbing, and in a run-up (the speed changes every step).
    Run { name: "steady8000", initial_rpm: 8000.0, final_rpm: 8000.0, start: Some(&SETTLED_8000), steps: STEPS },
    Run { name: "rubbing3000", initial_rpm: 3000.0, final_rpm: 3000.0, start: Some(&SETTLED_3000), steps: STEPS },
    Run { name: "ramp8000", initial_rpm: 8000.0, final_rpm: 8100.0, start: Some(&SETTLED_8000), steps: STEPS },
];

/// The settled runs, monitored (and longer: the window fills).
#[cfg(not(rotorbed_image))]
const MONITORED: [Run; 3] = [
    Run { name: "msteady8000", initial_rpm: 8000.0, final_rpm: 8000.0, start: Some(&SETTLED_8000), steps: STEPS_8000 },
    Run { name: "mrubbing3000", initial_rpm: 3000.0, final_rpm: 3000.0, start: Some(&SETTLED_3000), steps: STEPS_3000 },
    Run { name: "mramp8000", initial_rpm: 8000.0, final_rpm: 8100.0, start: Some(&SETTLED_8000), steps: STEPS_8000 },
];

impl Run {
    /// Target speed of step `k` (1-based), rad/s.
    fn speed(&self, k: u32) -> f64 {
        let rpm = self.initial_rpm + (self.final_rpm - self.initial_rpm) * (k as f64 / self.steps as f64);
        rpm * RPM
    }
}

// ---------------------------------------------------------------- output

/// Capacity of the output buffer: a line longer than this (the state's hex)
/// goes out in several semihosting writes.
const LINE_CAPACITY: usize = 256;

/// One line of output, written to the host's stdout in semihosting calls
/// of up to [`LINE_CAPACITY`] bytes.
struct Line {
    buf: heapless::String<LINE_CAPACITY>,
    started: bool,
}

/// (Its methods out of line: the output is not timed, and inlined at
/// every call it would take kilobytes of flash.)
impl Line {
    fn new() -> Self {
        Self { buf: heapless::String::new(), started: false }
    }

    #[inline(never)]
    fn push(&mut self, c: char) {
        if self.buf.push(c).is_err() {
            self.flush();
            let _ = self.buf.push(c);
        }
        self.started = true;
    }

    fn flush(&mut self) {
        send_str(&self.buf);
        self.buf.clear();
    }

    #[inline(never)]
    fn hex(&mut self, value: u64, digits: u32) {
        for i in (0..digits).rev() {
            self.push(char::from(b"0123456789abcdef"[((value >> (4 * i)) & 0xf) as usize]));
        }
    }

    #[inline(never)]
    fn word(&mut self, s: &str) -> &mut Self {
        if self.started {
            self.push(' ');
        }
        for c in s.chars() {
            self.push(c);
        }
        self
    }

    #[inline(never)]
    fn bits(&mut self, v: f64) -> &mut Self {
        self.push(' ');
        self.hex(v.to_bits(), 16);
        self
    }

    #[inline(never)]
    fn num(&mut self, v: u64) -> &mut Self {
        let _ = write!(self, " {v}");
        self
    }

    #[inline(never)]
    fn send(&mut self) {
        self.push('\n');
        self.flush();
        self.started = false;
    }
}

impl fmt::Write for Line {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for c in s.chars() {
            self.push(c);
        }
        Ok(())
    }
}

fn send_str(text: &str) {
    if let Ok(mut out) = hio::hstdout() {
        let _ = out.write_all(text.as_bytes());
    }
}

fn fail(args: fmt::Arguments) -> ! {
    let mut line = Line::new();
    let _ = line.write_str("error ");
    let _ = line.write_fmt(args);
    line.send();
    debug::exit(EXIT_FAILURE);
    #[allow(clippy::empty_loop)]
    loop {}
}

fn outputs_line(line: &mut Line, name: &str, k: u32, speed: f64, sim: &Sim) {
    line.word("o").word(name).num(k as u64).bits(speed);
    // All 14 outputs in the order of `Outputs::NAMES` (rub.contact as 0.0/1.0).
    #[cfg(not(rotorbed_image))]
    for v in sim.outputs().values() {
        line.bits(v);
    }
    // Any layout's readings, then the rotor angle and the drive torque.
    #[cfg(rotorbed_image)]
    {
        let r = sim.readings();
        for p in &r.probes {
            line.bits(p[0]).bits(p[1]);
        }
        for &f in &r.rub_force {
            line.bits(f);
        }
        for &c in &r.rub_contact {
            line.bits(if c { 1.0 } else { 0.0 });
        }
        let o = sim.outputs();
        line.bits(o.rotor_angle).bits(o.drive_torque);
    }
    line.send();
}

// ---------------------------------------------------------------- timing

/// SysTick wraps (24-bit counter at the core clock).
static WRAPS: AtomicU32 = AtomicU32::new(0);
const RELOAD: u32 = 0x00ff_ffff;

#[exception]
fn SysTick() {
    WRAPS.fetch_add(1, Ordering::Relaxed);
}

fn start_systick(mut syst: SYST) {
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(RELOAD);
    syst.clear_current();
    syst.enable_interrupt();
    syst.enable_counter();
}

/// SysTick ticks since `start_systick`, 64-bit. A wrap that happened but
/// whose exception is still pending is counted from the pending bit.
fn ticks() -> u64 {
    cortex_m::interrupt::free(|_| {
        let wraps = WRAPS.load(Ordering::Relaxed);
        let current = SYST::get_current();
        let wraps = if SCB::is_pendst_pending() && current > RELOAD / 2 { wraps + 1 } else { wraps };
        wraps as u64 * (RELOAD as u64 + 1) + (RELOAD - current) as u64
    })
}

/// Ticks taken by a loop of exactly `2 * n` instructions (`subs`, `bne`),
/// to convert ticks into instructions under `-icount`.
fn calibrate(n: u32) -> u64 {
    let t0 = ticks();
    // SAFETY: a register-only countdown loop.
    unsafe {
        core::arch::asm!("1:", "subs {0}, {0}, #1", "bne 1b", inout(reg) n => _, options(nomem, nostack));
    }
    ticks() - t0
}

// ---------------------------------------------------------------- stack

extern "C" {
    static _stack_start: u32;
    static _stack_end: u32;
}

const PAINT: u32 = 0xcccc_cccc;

/// (peak stack used, stack available), bytes: the lowest word of the stack
/// area that no longer holds the start-up code's paint.
fn stack_use() -> (usize, usize) {
    let top = core::ptr::addr_of!(_stack_start) as usize;
    let bottom = core::ptr::addr_of!(_stack_end) as usize;
    let mut p = bottom;
    while p < top && unsafe { core::ptr::read_volatile(p as *const u32) } == PAINT {
        p += 4;
    }
    (top - p, top - bottom)
}

/// Paints the free stack again (below the present stack pointer, less a
/// margin for this function's own frame), so that [`stack_use`] then gives
/// the peak of what runs next.
#[inline(never)]
fn repaint() {
    let bottom = core::ptr::addr_of!(_stack_end) as usize;
    let sp = cortex_m::register::msp::read() as usize - 256;
    let mut p = bottom;
    while p < sp {
        unsafe { core::ptr::write_volatile(p as *mut u32, PAINT) };
        p += 4;
    }
}

// ---------------------------------------------------------------- main

/// What failed, without formatting a float (which would link the float
/// formatting code, 16 KB of flash, into a firmware that prints numbers as
/// bits): the error's kind and the parameter or value it names, as bits.
fn build_error(e: &BuildError) -> (&'static str, u64) {
    match e {
        BuildError::Parameter(p) => (p.name, p.value.to_bits()),
        BuildError::NoEquilibrium(speed) => ("no static equilibrium at speed (bits)", speed.to_bits()),
        BuildError::SingularMass => ("singular mass matrix", 0),
        BuildError::Layout => ("layout does not fit the model's sizes", 0),
        BuildError::NotFinite(speed) => ("start not finite at speed (bits)", speed.to_bits()),
        BuildError::Element(e) => (e.field, e.value.to_bits()),
    }
}

fn step_error(e: &StepError) -> (&'static str, u64) {
    match e {
        StepError::InvalidInterval(h) => ("invalid interval (bits)", h.to_bits()),
        StepError::InvalidSpeed(w) => ("invalid speed (bits)", w.to_bits()),
        StepError::IntervalTooLong(h) => ("interval too long (bits)", h.to_bits()),
        StepError::Solver { time, cause } => (
            match cause {
                NewmarkError::SingularOperator => "singular step operator at time (bits)",
                NewmarkError::NewtonDiverged => "Newton diverged at time (bits)",
                NewmarkError::MultiplierDiverged => "multiplier diverged at time (bits)",
                NewmarkError::NotFinite => "not finite at time (bits)",
            },
            time.to_bits(),
        ),
        StepError::Monitor(_) => ("monitor not this rotor's", 0),
    }
}

fn params(run: &Run) -> Parameters {
    Parameters { initial_speed: run.initial_rpm * RPM, ..rotor::parameters() }
}

/// The simulator of `run`, rebuilt in place (no simulator moves through
/// the stack), at its start.
fn build(sim: &mut Sim, run: &Run) {
    if let Err(e) = rotor::rebuild(sim, params(run)) {
        let (what, bits) = build_error(&e);
        fail(format_args!("{} Simulator::rebuild: {what} {bits:#018x}", run.name));
    }
    #[cfg(not(rotorbed_image))]
    if let Some(bytes) = run.start {
        set_start(sim, run.name, bytes);
    }
}

/// Continues `sim` from the state of `bytes`: out of line, so that the
/// state's temporaries are not on the stack while a simulator is built.
#[cfg(not(rotorbed_image))]
#[inline(never)]
fn set_start(sim: &mut Sim, name: &str, bytes: &[u8; STATE_BYTES]) {
    match State::from_bytes(bytes) {
        Ok(state) => sim.set_state(state),
        Err(e) => fail(format_args!("{name} start state: {e:?}")),
    }
}

/// Whether `sim`'s state is `bytes` (out of line, as [`set_start`]).
#[inline(never)]
fn state_is(sim: &Sim, bytes: &[u8; STATE_BYTES]) -> bool {
    &state_bytes(&sim.state()) == bytes
}

fn hex_line(line: &mut Line, tag: &str, name: &str, bytes: &[u8]) {
    line.word(tag).word(name).word("");
    for &b in bytes {
        line.hex(b as u64, 2);
    }
    line.send();
}

fn step(sim: &mut Sim, run: &Run, k: u32, h: f64) {
    if let Err(e) = sim.step(h, run.speed(k)) {
        let (what, bits) = step_error(&e);
        fail(format_args!("{} step {}: {what} {bits:#018x}", run.name, k));
    }
}

/// Steps `run`, printing the outputs after every step; the final state.
#[inline(never)]
fn printed_pass(sim: &mut Sim, run: &Run, h: f64, line: &mut Line) -> [u8; STATE_BYTES] {
    build(sim, run);
    line.word("run").word(run.name).bits(run.initial_rpm * RPM).num(run.steps as u64).send();
    if let Some(bytes) = run.start {
        hex_line(line, "start", run.name, bytes);
    }
    outputs_line(line, run.name, 0, run.initial_rpm * RPM, sim);
    for k in 1..=run.steps {
        step(sim, run, k, h);
        outputs_line(line, run.name, k, run.speed(k), sim);
    }
    let state = state_bytes(&sim.state());
    hex_line(line, "state", run.name, &state);
    state
}

/// Steps `run` again, printing nothing, and times `Simulator::rebuild`, the
/// first step and the other steps.
#[inline(never)]
fn timed_pass(sim: &mut Sim, run: &Run, h: f64, printed: &[u8; STATE_BYTES], line: &mut Line) {
    let t0 = ticks();
    build(sim, run);
    let t1 = ticks();
    step(sim, run, 1, h);
    let t2 = ticks();
    for k in 2..=run.steps {
        step(sim, run, k, h);
    }
    let t3 = ticks();
    if !state_is(sim, printed) {
        fail(format_args!("{}: the timed pass ended in another state than the printed one", run.name));
    }
    line.word("ticks").word(run.name).num(t1 - t0).num(t2 - t1).num(t3 - t2).send();
}

/// Steps `run` again and measures the peak stack of each phase (from the
/// top of the stack: this function's frame, which holds the simulator,
/// included).
#[inline(never)]
fn stack_pass(sim: &mut Sim, run: &Run, h: f64, line: &mut Line) {
    repaint();
    build(sim, run);
    let s_new = stack_use().0;
    repaint();
    step(sim, run, 1, h);
    let s_first = stack_use().0;
    repaint();
    for k in 2..=run.steps {
        step(sim, run, k, h);
    }
    let s_rest = stack_use().0;
    line.word("stackphase").word(run.name).num(s_new as u64).num(s_first as u64).num(s_rest as u64).send();
}

// ---------------------------------------------------------------- monitor

fn step_monitored(sim: &mut Sim, run: &Run, k: u32, h: f64, monitor: &mut Mon) {
    if let Err(e) = sim.step_monitored(h, run.speed(k), monitor) {
        let (what, bits) = step_error(&e);
        fail(format_args!("{} step {}: {what} {bits:#018x}", run.name, k));
    }
}

/// The simulator of `run` and `monitor` started at its state, in place.
fn build_monitored(sim: &mut Sim, run: &Run, monitor: &mut Mon) {
    build(sim, run);
    if let Err(e) = sim.start_monitor(monitor) {
        fail(format_args!("{} Simulator::start_monitor: {e}", run.name));
    }
}

/// The telemetry of a revolution, spread over the ticks after it: the
/// `m` line's values in the first, then one probe's `mp` values a tick
/// (what is printed only: `Monitor::window_indicators`, `Monitor::probe`).
struct Telemetry {
    /// The step in which the revolution completed, the revolution.
    k: u32,
    rev: u32,
    /// The next piece: 0 the `m` line, 1 + i probe i's `mp` line.
    next: usize,
}

/// One piece's values, computed in the tick (timed), printed after it.
enum Piece {
    Window(Indicators<0>),
    /// Probe i: its alert and danger relays, x's and y's 1X amplitude and
    /// phase, ½X amplitude, direct, gap, then Smax (SI units).
    Probe(usize, [bool; 2], [f64; 11]),
}

impl Telemetry {
    /// The next piece's values; none when all are done.
    fn compute(&mut self, monitor: &Mon) -> Option<Piece> {
        let piece = match self.next {
            0 => Piece::Window(monitor.window_indicators()),
            n => {
                let i = n - 1;
                let p = monitor.probe(i)?;
                let a = &monitor.alarms().probes[i];
                let mut v = [0.0; 11];
                for axis in 0..2 {
                    let once = p.vector(axis, 1);
                    let w = &mut v[5 * axis..5 * axis + 5];
                    w.copy_from_slice(&[once.amplitude, once.phase, p.amplitude(axis, 0), p.direct(axis), p.gap(axis)]);
                }
                v[10] = p.smax();
                Piece::Probe(i, [a.alert(), a.danger()], v)
            }
        };
        self.next += 1;
        Some(piece)
    }

    /// Prints `piece` (module docs): lengths in µm, angles in degrees,
    /// speed in rpm, fractions of the window's time, as f64 bits.
    #[inline(never)]
    fn print(&self, piece: &Piece, name: &str, line: &mut Line) {
        const UM: f64 = 1e6;
        const DEG: f64 = 180.0 / core::f64::consts::PI;
        match piece {
            Piece::Window(ind) => {
                line.word("m").word(name).num(self.k as u64).num(self.rev as u64);
                line.num(ind.revolutions as u64).bits(ind.speed / RPM);
                for j in &ind.journals {
                    line.bits(j.eccentricity).bits(j.attitude * DEG);
                }
                for &c in &ind.contact {
                    line.bits(c);
                }
                for &n in &ind.impacts {
                    line.num(n as u64);
                }
                for &l in &ind.lift {
                    line.bits(l);
                }
            }
            Piece::Probe(i, [alert, danger], v) => {
                line.word("mp").word(name).num(self.rev as u64).num(*i as u64);
                line.num(*alert as u64).num(*danger as u64);
                for axis in 0..2 {
                    let w = &v[5 * axis..5 * axis + 5];
                    line.bits(w[0] * UM).bits(w[1] * DEG).bits(w[2] * UM).bits(w[3] * UM).bits(w[4] * UM);
                }
                line.bits(v[10] * UM);
            }
        }
        line.send();
    }
}

/// Steps monitored `run`, printing the indicators of each revolution in
/// the ticks after it (one piece a tick: [`Telemetry`]) and timing each
/// tick's step and telemetry on its own (the `worst` line); the final
/// state.
#[inline(never)]
fn monitored_printed_pass(sim: &mut Sim, run: &Run, h: f64, monitor: &mut Mon, line: &mut Line) -> [u8; STATE_BYTES] {
    build_monitored(sim, run, monitor);
    line.word("mrun").word(run.name).bits(run.initial_rpm).bits(run.final_rpm).num(run.steps as u64).send();
    if let Some(bytes) = run.start {
        hex_line(line, "start", run.name, bytes);
    }
    let mut revolutions = monitor.revolutions();
    let mut telemetry: Option<Telemetry> = None;
    // (ticks of the worst tick and its k, of the worst without a revolution, of the worst telemetry piece)
    let (mut worst, mut worst_k, mut worst_plain, mut worst_piece) = (0, 0, 0, 0);
    for k in 1..=run.steps {
        let t0 = ticks();
        step_monitored(sim, run, k, h, monitor);
        let t1 = ticks();
        let piece = telemetry.as_mut().and_then(|t| t.compute(monitor));
        let t2 = ticks();
        let completed = monitor.revolutions() != revolutions;
        // (the first step builds the step operator: not counted)
        if k > 1 && t2 - t0 > worst {
            (worst, worst_k) = (t2 - t0, k);
        }
        if k > 1 && !completed {
            worst_plain = worst_plain.max(t2 - t0);
        }
        if piece.is_some() {
            worst_piece = worst_piece.max(t2 - t1);
        }
        match (&piece, &telemetry) {
            (Some(p), Some(t)) => t.print(p, run.name, line),
            (None, Some(_)) => telemetry = None,
            _ => {}
        }
        if completed {
            if telemetry.is_some() {
                fail(format_args!(
                    "{} step {k}: a revolution completed before the last one's telemetry was out",
                    run.name
                ));
            }
            revolutions = monitor.revolutions();
            telemetry = Some(Telemetry { k, rev: revolutions, next: 0 });
        }
    }
    // (a revolution completed in the last steps: the rest of its telemetry)
    if let Some(t) = telemetry.as_mut() {
        while let Some(p) = t.compute(monitor) {
            t.print(&p, run.name, line);
        }
    }
    let state = state_bytes(&sim.state());
    hex_line(line, "state", run.name, &state);
    line.word("worst").word(run.name).num(worst).num(worst_k as u64).num(worst_plain).num(worst_piece).send();
    state
}

/// Steps monitored `run` again, printing nothing, and times it as
/// [`timed_pass`] does.
#[inline(never)]
fn monitored_timed_pass(
    sim: &mut Sim,
    run: &Run,
    h: f64,
    printed: &[u8; STATE_BYTES],
    monitor: &mut Mon,
    line: &mut Line,
) {
    let t0 = ticks();
    build_monitored(sim, run, monitor);
    let t1 = ticks();
    step_monitored(sim, run, 1, h, monitor);
    let t2 = ticks();
    for k in 2..=run.steps {
        step_monitored(sim, run, k, h, monitor);
    }
    let t3 = ticks();
    if !state_is(sim, printed) {
        fail(format_args!("{}: the timed pass ended in another state than the printed one", run.name));
    }
    line.word("ticks").word(run.name).num(t1 - t0).num(t2 - t1).num(t3 - t2).send();
}

/// The monitor of the program, built in place into `slot` once (started
/// again in place for every monitored run).
#[inline(never)]
fn new_monitor<'m>(sim: &Sim, slot: &'m mut Option<Mon>) -> &'m mut Mon {
    match sim.monitor_in(slot, WINDOW, AlarmSettings::iso(&sim.channels())) {
        Ok(m) => m,
        Err(e) => fail(format_args!("Simulator::monitor_in: {e}")),
    }
}

#[entry]
fn main() -> ! {
    let cp = cortex_m::Peripherals::take().unwrap_or_else(|| fail(format_args!("peripherals taken")));
    let cpuid = cp.CPUID.base.read();
    start_systick(cp.SYST);

    let h = rotor::parameters().solver.time_step;
    let mut line = Line::new();
    line.word("rotorbed-embedded 1").send();
    // (Only an image's: the paper rotor's firmware prints what it always has.)
    #[cfg(rotorbed_image)]
    line.word("rotor").word(rotor::NAME).num(rotor::H as u64).num(rotor::N as u64).num(rotor::NL as u64).send();
    line.word("cpuid").word("");
    line.hex(cpuid as u64, 8);
    line.send();
    line.word("h").bits(h).send();
    let top = core::ptr::addr_of!(_stack_start) as usize;
    line.word("main sp").num((top - cortex_m::register::msp::read() as usize) as u64).send();

    // The one simulator of the program, built in place and rebuilt in place
    // for every run.
    let mut slot = None;
    let sim = match rotor::new_in(&mut slot, params(&RUNS[0])) {
        Ok(sim) => sim,
        Err(e) => {
            let (what, bits) = build_error(&e);
            fail(format_args!("building the simulator in place: {what} {bits:#018x}"))
        }
    };
    for run in RUNS.iter() {
        let printed = printed_pass(sim, run, h, &mut line);
        timed_pass(sim, run, h, &printed, &mut line);
    }
    let mut monitor_slot = None;
    let monitor = new_monitor(sim, &mut monitor_slot);
    for run in MONITORED.iter() {
        let printed = monitored_printed_pass(sim, run, h, monitor, &mut line);
        monitored_timed_pass(sim, run, h, &printed, monitor, &mut line);
    }
    // The start-up paint is intact up to here: the peak of the whole program.
    let (used, available) = stack_use();
    line.word("stack").num(used as u64).num(available as u64).send();
    line.word("size simulator").num(core::mem::size_of::<Sim>() as u64).send();
    line.word("size monitor").num(core::mem::size_of::<Mon>() as u64).send();
    if used >= available {
        fail(format_args!("stack overflow: the paint is gone down to the end of .bss ({available} bytes of stack)"));
    }
    for run in RUNS.iter() {
        stack_pass(sim, run, h, &mut line);
    }

    let n = 5_000_000;
    let calib = calibrate(n);
    line.word("calibrate").num(2 * n as u64).num(calib).send();
    line.word("end ok").send();
    debug::exit(EXIT_SUCCESS);
    #[allow(clippy::empty_loop)]
    loop {}
}

#[exception]
unsafe fn HardFault(frame: &ExceptionFrame) -> ! {
    fail(format_args!("hard fault at pc {:#010x}", frame.pc()))
}

#[exception]
unsafe fn DefaultHandler(irqn: i16) {
    fail(format_args!("unexpected exception {irqn}"))
}

#[panic_handler]
fn panic(info: &PanicInfo) -> ! {
    let mut line = Line::new();
    let _ = write!(line, "panic {info}");
    line.send();
    debug::exit(EXIT_FAILURE);
    #[allow(clippy::empty_loop)]
    loop {}
}
