//! What a machinery monitor reports for a rotor's probes, computed where
//! the rotor runs: once a revolution, over a window of the last `n`
//! revolutions, from the rotor's own angle (in a model the keyphasor is
//! exact), in bounded memory whatever the run's length.
//!
//! The monitor takes one [`Sample`] at every internal step of the
//! simulator (`Simulator::step_monitored`): the probes' positions, each
//! film journal's position in its bearing, each rub's contact and each
//! pedestal's lift, with the step's angle and time. It integrates the
//! signals against the orders ½X, 1X, 2X, 3X over each revolution
//! (module `sums`: a synchronous sum in angle, exact for a steady
//! periodic signal) and keeps each revolution's sums, extremes and fault
//! times in a ring of `R` revolutions. When a revolution completes it
//! sums the last `n` and runs the alarms ([`alarm`]); [`Monitor::indicators`]
//! turns the sums into the indicators ([`indicators`] has each one's
//! definition and convention).
//!
//! A revolution counts only if the rotor turned forward through all of
//! it from a keyphasor: the first, partial one of a start at another
//! angle, and one in which the angle stood still or went back, are
//! dropped.

use crate::layout::{MAX_BEARINGS, MAX_PEDESTALS, MAX_RUBS};

pub mod alarm;
mod bytes;
pub mod indicators;
mod ring;
mod sums;

pub use alarm::{AlarmSettings, Alarms, DirectLevels, Levels};
pub use indicators::{Axis, Indicators, Journal, ProbeIndicators, ProbeWindow, Vector};
pub use sums::ORDERS;

use ring::Ring;
use sums::{add_segment, basis, basis_at_keyphasor, Basis, Terms, TERMS};

const TAU: f64 = core::f64::consts::TAU;

/// `x` wrapped to `[0, period)` (`period` positive and finite; NaN for an
/// `x` that is not finite).
pub(crate) fn wrap(x: f64, period: f64) -> f64 {
    let r = remainder(x, period);
    let r = if r < 0.0 { r + period } else { r };
    // (a tiny negative `r` rounds up to the period itself)
    if r >= period {
        0.0
    } else {
        r
    }
}

/// `fmod(x, period)` (`period` positive and finite): the exact remainder
/// of `x` towards zero, by subtracting `period·2^k` from `|x|` for `k` down
/// to 0 wherever it fits, each subtraction exact (Sterbenz: `p ≤ r < 2p`),
/// so the same number as libm's `fmod`, in a few instructions for an angle
/// within a few turns (and without the 3 KB of `fmod`'s code).
fn remainder(x: f64, period: f64) -> f64 {
    if !x.is_finite() {
        return f64::NAN;
    }
    let mut r = libm::fabs(x);
    if r >= period {
        let mut p = period;
        while p <= 0.5 * r {
            p *= 2.0;
        }
        while p >= period {
            if r >= p {
                r -= p;
            }
            p *= 0.5;
        }
    }
    if x.is_sign_negative() {
        -r
    } else {
        r
    }
}

/// What the monitor watches: how many probes, the radial clearance of
/// each film journal it reads (m), how many rubs and pedestals.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Channels {
    /// Probes (at most the monitor's `C`).
    pub probes: usize,
    /// Each film journal's radial clearance `c`, m (> 0).
    pub clearances: heapless::Vec<f64, MAX_BEARINGS>,
    /// Rubs.
    pub rubs: usize,
    /// Pedestals.
    pub pedestals: usize,
}

/// One sample: what the rotor reads at the end of one internal step.
#[derive(Clone, Copy, Debug)]
pub struct Sample<'a> {
    /// Time since the previous sample, s.
    pub time_step: f64,
    /// Rotor angle turned since the previous sample, rad.
    pub angle_step: f64,
    /// Each probe's `[x, y]`, m.
    pub probes: &'a [[f64; 2]],
    /// Each film journal's position relative to its housing `[x, y]`, m.
    pub journals: &'a [[f64; 2]],
    /// Whether each rub's disc touches its casing.
    pub contacts: &'a [bool],
    /// Whether each pedestal has lifted from its seat (`y > 0`).
    pub lifted: &'a [bool],
}

/// A monitor that cannot be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MonitorError {
    /// The window is not an even number of revolutions from 2 to the
    /// capacity (even, so that ½X spans whole periods).
    Window {
        /// Revolutions asked for.
        revolutions: usize,
        /// The monitor's capacity `R`.
        capacity: usize,
    },
    /// More probes, journals, rubs or pedestals than the monitor has room for.
    Channels(&'static str),
    /// A film journal's clearance is not a positive number.
    Clearance,
    /// The alarm settings are not valid ([`AlarmSettings::validate`]).
    Alarm(&'static str),
    /// A sample's lists are not the lengths of the channels, or its steps
    /// are not finite.
    Sample,
    /// A byte form refused: what is wrong with it.
    State(&'static str),
}

impl core::fmt::Display for MonitorError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Window { revolutions, capacity } => write!(
                f,
                "a window of {revolutions} revolutions: it must be even (½X has a period of two) and from 2 to {capacity}"
            ),
            Self::Channels(what) => write!(f, "more {what} than the monitor has room for"),
            Self::Clearance => write!(f, "a film journal's clearance is not a positive number"),
            Self::Alarm(why) => write!(f, "alarm settings: {why}"),
            Self::Sample => write!(f, "a sample does not match the monitor's channels or its steps are not finite"),
            Self::State(what) => write!(f, "a saved monitor refused: {what}"),
        }
    }
}

/// One probe's sums over a revolution (or a window).
#[derive(Clone, Copy, Debug, PartialEq)]
struct ProbeSums<T> {
    /// x's and y's integrals against the basis (module `sums`).
    terms: [Terms<T>; 2],
    /// Largest and smallest x and y.
    max: [T; 2],
    min: [T; 2],
    /// Largest distance from the reference mean (the Smax of the window).
    smax: T,
}

impl ProbeSums<f64> {
    /// Adds a kept revolution's to these (a window's).
    fn add(&mut self, p: &ProbeSums<f32>) {
        for axis in 0..2 {
            for (a, b) in self.terms[axis].iter_mut().zip(&p.terms[axis]) {
                *a += *b as f64;
            }
            self.max[axis] = self.max[axis].max(p.max[axis] as f64);
            self.min[axis] = self.min[axis].min(p.min[axis] as f64);
        }
        self.smax = self.smax.max(p.smax as f64);
    }
}

/// Everything kept of one revolution: its sums in `T`, its fault times.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Record<T, const C: usize> {
    /// s (in double precision: the mean speed is read off it).
    duration: f64,
    probes: [ProbeSums<T>; C],
    /// Each film journal's `∫ e dθ` (x, y).
    journals: [[T; 2]; MAX_BEARINGS],
    /// Each rub's time in contact, s.
    contact: [T; MAX_RUBS],
    /// Each rub's contacts begun.
    impacts: [u16; MAX_RUBS],
    /// Each pedestal's time lifted from its seat, s.
    lift: [T; MAX_PEDESTALS],
}

/// The precisions a record is kept in: its zero and its infinity (the
/// extremes of a revolution with no sample yet).
trait Precision: Copy {
    const ZERO: Self;
    const INFINITY: Self;
    const NEG_INFINITY: Self;
}

impl Precision for f32 {
    const ZERO: Self = 0.0;
    const INFINITY: Self = f32::INFINITY;
    const NEG_INFINITY: Self = f32::NEG_INFINITY;
}

impl Precision for f64 {
    const ZERO: Self = 0.0;
    const INFINITY: Self = f64::INFINITY;
    const NEG_INFINITY: Self = f64::NEG_INFINITY;
}

impl<T: Precision, const C: usize> Record<T, C> {
    /// An empty revolution's.
    const EMPTY: Self = Self {
        duration: 0.0,
        probes: [ProbeSums {
            terms: [[T::ZERO; TERMS]; 2],
            max: [T::NEG_INFINITY; 2],
            min: [T::INFINITY; 2],
            smax: T::ZERO,
        }; C],
        journals: [[T::ZERO; 2]; MAX_BEARINGS],
        contact: [T::ZERO; MAX_RUBS],
        impacts: [0; MAX_RUBS],
        lift: [T::ZERO; MAX_PEDESTALS],
    };
}

impl<const C: usize> Record<f64, C> {
    /// Kept in single precision (relative rounding `6e-8`: a ring of `R`
    /// revolutions of every probe fits a microcontroller's RAM), written
    /// into `out` field by field, each field of these left empty as it goes
    /// (one pass, no record-sized temporary).
    fn take_into(&mut self, out: &mut Record<f32, C>) {
        let narrow = |x: &mut f64, empty: f64| core::mem::replace(x, empty) as f32;
        out.duration = core::mem::take(&mut self.duration);
        for (o, p) in out.probes.iter_mut().zip(&mut self.probes) {
            for axis in 0..2 {
                for (o, x) in o.terms[axis].iter_mut().zip(&mut p.terms[axis]) {
                    *o = narrow(x, 0.0);
                }
                o.max[axis] = narrow(&mut p.max[axis], f64::NEG_INFINITY);
                o.min[axis] = narrow(&mut p.min[axis], f64::INFINITY);
            }
            o.smax = narrow(&mut p.smax, 0.0);
        }
        for (o, j) in out.journals.iter_mut().zip(&mut self.journals) {
            *o = [narrow(&mut j[0], 0.0), narrow(&mut j[1], 0.0)];
        }
        for (o, x) in out.contact.iter_mut().zip(&mut self.contact) {
            *o = narrow(x, 0.0);
        }
        out.impacts = core::mem::take(&mut self.impacts);
        for (o, x) in out.lift.iter_mut().zip(&mut self.lift) {
            *o = narrow(x, 0.0);
        }
    }

    /// Adds a kept revolution to these (a window's) sums, of its first
    /// `probes` probes (the others' stay empty).
    fn add(&mut self, r: &Record<f32, C>, probes: usize) {
        self.duration += r.duration;
        for (w, p) in self.probes[..probes].iter_mut().zip(&r.probes) {
            w.add(p);
        }
        for (a, b) in self.journals.iter_mut().zip(&r.journals) {
            *a = [a[0] + b[0] as f64, a[1] + b[1] as f64];
        }
        for k in 0..MAX_RUBS {
            self.contact[k] += r.contact[k] as f64;
            self.impacts[k] = self.impacts[k].saturating_add(r.impacts[k]);
        }
        for (a, b) in self.lift.iter_mut().zip(&r.lift) {
            *a += *b as f64;
        }
    }
}

/// The last sample, as the next segment starts from it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Point<const C: usize> {
    probes: [[f64; 2]; C],
    journals: [[f64; 2]; MAX_BEARINGS],
    /// 0 or 1 (between, at a keyphasor interpolated between two samples).
    contacts: [f64; MAX_RUBS],
    lifted: [f64; MAX_PEDESTALS],
    basis: Basis,
}

impl<const C: usize> Point<C> {
    const EMPTY: Self = Self {
        probes: [[0.0; 2]; C],
        journals: [[0.0; 2]; MAX_BEARINGS],
        contacts: [0.0; MAX_RUBS],
        lifted: [0.0; MAX_PEDESTALS],
        basis: [0.0; TERMS],
    };

    /// The point a fraction `t` of the way from `self` to `b`, at the
    /// basis `basis`.
    fn towards(&self, b: &Self, t: f64, basis: Basis) -> Self {
        let lerp = |a: f64, b: f64| a + t * (b - a);
        let pair = |a: [f64; 2], b: [f64; 2]| [lerp(a[0], b[0]), lerp(a[1], b[1])];
        Self {
            probes: core::array::from_fn(|i| pair(self.probes[i], b.probes[i])),
            journals: core::array::from_fn(|i| pair(self.journals[i], b.journals[i])),
            contacts: core::array::from_fn(|i| lerp(self.contacts[i], b.contacts[i])),
            lifted: core::array::from_fn(|i| lerp(self.lifted[i], b.lifted[i])),
            basis,
        }
    }
}

/// The monitor of up to `C` probes over a window of up to `R` revolutions
/// (module docs).
#[derive(Clone, Debug)]
pub struct Monitor<const C: usize, const R: usize> {
    channels: Channels,
    window: usize,
    settings: AlarmSettings,
    /// The rotor angle in the two-revolution cycle of ½X, `[0, 4π)`.
    angle: f64,
    /// The last sample (none before the first).
    last: Option<Point<C>>,
    /// The present revolution's sums, and whether it began at a keyphasor
    /// and has turned forward throughout.
    present: Record<f64, C>,
    whole: bool,
    /// The kept revolutions, oldest first (at most `window`). The
    /// window's sums are not kept: they are summed from these, oldest
    /// first, when asked for, and only those asked for (the close of a
    /// revolution sums the few that the reference and the alarms read).
    ring: Ring<Record<f32, C>, R>,
    /// The mean each probe's Smax is measured from: the window's as the
    /// present revolution began (the first sample's position before).
    reference: [[f64; 2]; C],
    /// Revolutions completed (kept) since the start.
    completed: u32,
    alarms: Alarms<C>,
}

impl<const C: usize, const R: usize> Monitor<C, R> {
    /// A monitor of `channels` over windows of `window` revolutions, with
    /// the alarms `settings`; the rotor angle is `angle` (rad) when the
    /// first sample is taken.
    pub fn new(channels: Channels, window: usize, settings: AlarmSettings, angle: f64) -> Result<Self, MonitorError> {
        let mut slot = None;
        Self::new_in(&mut slot, channels, window, settings, angle)?;
        Ok(slot.expect("new_in fills its slot"))
    }

    /// [`Monitor::new`] in place, into `slot` (left as it was on error):
    /// nothing the size of a monitor passes through the stack.
    pub fn new_in(
        slot: &mut Option<Self>,
        channels: Channels,
        window: usize,
        settings: AlarmSettings,
        angle: f64,
    ) -> Result<&mut Self, MonitorError> {
        if window < 2 || !window.is_multiple_of(2) || window > R {
            return Err(MonitorError::Window { revolutions: window, capacity: R });
        }
        if channels.probes > C {
            return Err(MonitorError::Channels("probes"));
        }
        if channels.rubs > MAX_RUBS {
            return Err(MonitorError::Channels("rubs"));
        }
        if channels.pedestals > MAX_PEDESTALS {
            return Err(MonitorError::Channels("pedestals"));
        }
        if channels.clearances.iter().any(|c| !(c.is_finite() && *c > 0.0)) {
            return Err(MonitorError::Clearance);
        }
        settings.validate().map_err(MonitorError::Alarm)?;
        let monitor = Self::shell_in(slot, channels, window, settings);
        monitor.restart(angle);
        Ok(monitor)
    }

    /// An empty monitor put into `slot`, in a frame of its own (any
    /// temporary it takes is gone when the monitor starts).
    #[inline(never)]
    fn shell_in(slot: &mut Option<Self>, channels: Channels, window: usize, settings: AlarmSettings) -> &mut Self {
        slot.insert(Self {
            channels,
            window,
            settings,
            angle: 0.0,
            last: None,
            present: Record::<f64, C>::EMPTY,
            whole: false,
            ring: Ring::new(Record::<f32, C>::EMPTY),
            reference: [[0.0; 2]; C],
            completed: 0,
            alarms: Alarms::default(),
        })
    }

    /// What the monitor watches.
    pub fn channels(&self) -> &Channels {
        &self.channels
    }

    /// The window, revolutions.
    pub fn window(&self) -> usize {
        self.window
    }

    /// The alarm settings.
    pub fn settings(&self) -> &AlarmSettings {
        &self.settings
    }

    /// Revolutions completed since the start (the count a telemetry line
    /// is sent on).
    pub fn revolutions(&self) -> u32 {
        self.completed
    }

    /// Starts again: the window empties, the alarms clear, and the next
    /// sample is the first, at rotor angle `angle` (rad). In place (no
    /// monitor-sized value is built: a microcontroller's stack holds one).
    pub fn restart(&mut self, angle: f64) {
        let angle = wrap(angle, TAU);
        self.angle = angle;
        self.last = None;
        self.present = Record::<f64, C>::EMPTY;
        // (a start at the keyphasor begins a whole revolution)
        self.whole = angle == 0.0;
        self.ring.clear();
        self.reference = [[0.0; 2]; C];
        self.completed = 0;
        self.alarms = Alarms::default();
    }

    /// Takes one sample (module docs).
    pub fn sample(&mut self, s: &Sample) -> Result<(), MonitorError> {
        let ch = &self.channels;
        let fits = s.probes.len() == ch.probes
            && s.journals.len() == ch.clearances.len()
            && s.contacts.len() == ch.rubs
            && s.lifted.len() == ch.pedestals;
        if !(fits && s.time_step.is_finite() && s.angle_step.is_finite() && s.time_step >= 0.0) {
            return Err(MonitorError::Sample);
        }
        let mut point = Point::EMPTY;
        point.probes[..s.probes.len()].copy_from_slice(s.probes);
        point.journals[..s.journals.len()].copy_from_slice(s.journals);
        for (a, &b) in point.contacts.iter_mut().zip(s.contacts) {
            *a = if b { 1.0 } else { 0.0 };
        }
        for (a, &b) in point.lifted.iter_mut().zip(s.lifted) {
            *a = if b { 1.0 } else { 0.0 };
        }
        let Some(mut from) = self.last else {
            point.basis = basis(self.angle);
            self.reference = point.probes;
            self.extremes(&point);
            self.last = Some(point);
            return Ok(());
        };
        // Contacts begun at this sample.
        for k in 0..self.channels.rubs {
            if point.contacts[k] > from.contacts[k] {
                self.present.impacts[k] = self.present.impacts[k].saturating_add(1);
            }
        }
        let (step, start) = (s.angle_step, self.angle);
        let end = start + step;
        if step <= 0.0 {
            // Not forward: this revolution does not count.
            self.whole = false;
        }
        // Every keyphasor the segment passes, at 2π m (m odd: the middle
        // of ½X's two-revolution cycle; m even: its end, angle 0 again).
        let (mut at, mut done) = (start, 0.0);
        if step > 0.0 {
            let mut m = libm::floor(start / TAU) as u64 + 1;
            while TAU * m as f64 <= end {
                let keyphasor = TAU * m as f64;
                let t = (keyphasor - start) / step;
                let mark = from.towards(&point, t, basis_at_keyphasor(m % 2 == 1));
                self.segment(&from, &mark, keyphasor - at, (t - done) * s.time_step);
                self.complete();
                self.extremes(&mark);
                (from, at, done) = (mark, keyphasor, t);
                m += 1;
            }
        }
        let angle = wrap(end, 2.0 * TAU);
        point.basis = basis(angle);
        self.segment(&from, &point, end - at, (1.0 - done) * s.time_step);
        self.extremes(&point);
        self.angle = angle;
        self.last = Some(point);
        Ok(())
    }

    /// Adds the segment from `a` to `b` (`step` rad, `time` s) to the
    /// present revolution.
    fn segment(&mut self, a: &Point<C>, b: &Point<C>, step: f64, time: f64) {
        let p = &mut self.present;
        p.duration += time;
        for i in 0..self.channels.probes {
            for axis in 0..2 {
                let terms = &mut p.probes[i].terms[axis];
                add_segment(terms, step, (a.probes[i][axis], &a.basis), (b.probes[i][axis], &b.basis));
            }
        }
        for j in 0..self.channels.clearances.len() {
            for axis in 0..2 {
                p.journals[j][axis] += 0.5 * step * (a.journals[j][axis] + b.journals[j][axis]);
            }
        }
        for k in 0..self.channels.rubs {
            p.contact[k] += 0.5 * time * (a.contacts[k] + b.contacts[k]);
        }
        for k in 0..self.channels.pedestals {
            p.lift[k] += 0.5 * time * (a.lifted[k] + b.lifted[k]);
        }
    }

    /// Counts the point in the present revolution's extremes.
    fn extremes(&mut self, point: &Point<C>) {
        for i in 0..self.channels.probes {
            let (v, p, m) = (point.probes[i], &mut self.present.probes[i], self.reference[i]);
            for axis in 0..2 {
                p.max[axis] = p.max[axis].max(v[axis]);
                p.min[axis] = p.min[axis].min(v[axis]);
            }
            p.smax = p.smax.max(libm::hypot(v[0] - m[0], v[1] - m[1]));
        }
    }

    /// A keyphasor: the present revolution ends; kept if whole, the window
    /// summed and the alarms run.
    fn complete(&mut self) {
        if self.whole {
            self.present.take_into(self.ring.push_slot(self.window));
            self.completed = self.completed.saturating_add(1);
            self.close();
        } else {
            self.present = Record::<f64, C>::EMPTY;
        }
        self.whole = true;
    }

    /// A revolution kept: the next one's Smax reference and the alarms,
    /// from the only window sums they read (each probe's mean, and for
    /// the alarms its extremes, and its 1X only if a 1X level is set: a
    /// relay of level 0 reads no value), in one pass over the ring, summed
    /// as [`Monitor::indicators`] sums them (oldest first, in double
    /// precision; the extremes compared in single precision, which the
    /// exact conversion to double keeps), so to the same bits.
    fn close(&mut self) {
        let (n, full) = (self.ring.len() as f64, self.ring.len() == self.window);
        let probes = self.channels.probes;
        let once_on = full && (self.settings.once.alert > 0.0 || self.settings.once.danger > 0.0);
        let mut duration = 0.0;
        let mut mean = [[0.0; 2]; C];
        let mut once = [[[0.0; 2]; 2]; C];
        let (mut max, mut min) = ([[f32::NEG_INFINITY; 2]; C], [[f32::INFINITY; 2]; C]);
        for r in self.ring.iter() {
            duration += r.duration;
            for (i, p) in r.probes[..probes].iter().enumerate() {
                for a in 0..2 {
                    mean[i][a] += p.terms[a][0] as f64;
                }
                if full {
                    for a in 0..2 {
                        max[i][a] = max[i][a].max(p.max[a]);
                        min[i][a] = min[i][a].min(p.min[a]);
                    }
                }
                if once_on {
                    for a in 0..2 {
                        once[i][a][0] += p.terms[a][3] as f64;
                        once[i][a][1] += p.terms[a][4] as f64;
                    }
                }
            }
        }
        for (reference, m) in self.reference.iter_mut().zip(&mean).take(probes) {
            *reference = [m[0] / (TAU * n), m[1] / (TAU * n)];
        }
        if full {
            let speed = indicators::mean_speed(duration, n);
            let value = |i: usize| {
                let (max, min) = (max[i].map(f64::from), min[i].map(f64::from));
                indicators::alarm_values(max, min, once_on.then_some(once[i]), n)
            };
            self.alarms.update(&self.settings, speed, (0..probes).map(value));
        }
    }

    /// The window's sums, of the kept revolutions (the probes' only if
    /// `probes`).
    fn sums(&self, probes: bool) -> Record<f64, C> {
        let mut t = Record::<f64, C>::EMPTY;
        for r in self.ring.iter() {
            t.add(r, if probes { self.channels.probes } else { 0 });
        }
        t
    }

    /// Whether the window is full (the indicators are of `window` whole
    /// revolutions).
    pub fn ready(&self) -> bool {
        self.ring.len() == self.window
    }

    /// The alarms as they stand.
    pub fn alarms(&self) -> &Alarms<C> {
        &self.alarms
    }

    /// The indicators over the revolutions kept (all zero before the
    /// first whole revolution; [`Monitor::ready`] says whether the
    /// window is full).
    pub fn indicators(&self) -> Indicators<C> {
        indicators::from_sums(self, &self.sums(true), self.ring.len(), true)
    }

    /// [`Monitor::indicators`] but the probes' (no room for them: a value
    /// of a few hundred bytes): the speed, the journals, the faults. With [`Monitor::probe`] a
    /// telemetry spreads the indicators over several calls, each a
    /// fraction of the cost of all of them.
    pub fn window_indicators(&self) -> Indicators<0> {
        indicators::from_sums(self, &self.sums(false), self.ring.len(), false)
    }

    /// Probe `i`'s window summed, whose indicators are computed one by one
    /// as asked for ([`ProbeWindow`]), to the bits of
    /// [`Monitor::indicators`]' ; none for no such probe or before the
    /// first whole revolution.
    pub fn probe(&self, i: usize) -> Option<ProbeWindow> {
        if i >= self.channels.probes || self.ring.is_empty() {
            return None;
        }
        let mut sums = Record::<f64, C>::EMPTY.probes[0];
        for r in self.ring.iter() {
            sums.add(&r.probes[i]);
        }
        Some(ProbeWindow::new(sums, self.ring.len()))
    }
}

#[cfg(test)]
mod tests {
    use super::remainder;

    /// The remainder is libm's `fmod`, bit for bit.
    #[test]
    fn the_remainder_is_fmod() {
        let tau = core::f64::consts::TAU;
        let mut x = 1.0e-300;
        let mut values = heapless::Vec::<f64, 2048>::new();
        while x < 1.0e300 {
            for v in [x, -x, x * 1.37, tau * x, 2.0 * tau - x] {
                let _ = values.push(v);
            }
            x *= 1.5;
        }
        for v in
            [0.0, -0.0, tau, 2.0 * tau, 4.0 * tau, -tau, tau - 1e-16, 12.566370614359172, f64::MAX, f64::MIN_POSITIVE]
        {
            let _ = values.push(v);
        }
        for &v in &values {
            for p in [tau, 2.0 * tau, 1.0, 0.3] {
                assert_eq!(remainder(v, p).to_bits(), libm::fmod(v, p).to_bits(), "fmod({v:e}, {p})");
            }
        }
        assert!(remainder(f64::INFINITY, tau).is_nan() && remainder(f64::NAN, tau).is_nan());
    }
}
