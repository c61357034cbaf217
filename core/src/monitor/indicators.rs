//! The indicators of a window of `n` whole revolutions, and their
//! conventions.
//!
//! * **Vectors** (½X, 1X, 2X, 3X of each probe's x and y): the signal is
//!   `v(θ) = a_0 + Σ_k A_k cos(kθ − φ_k)` in the rotor angle `θ`, whose
//!   zero is the keyphasor. `A_k` is the amplitude, m, **zero to peak**;
//!   `φ_k ∈ [0, 2π)` the **phase lag**, rad: the angle the rotor turns
//!   from the keyphasor to the order's positive peak (for ½X the
//!   keyphasor of the even revolutions, counted from the monitor's
//!   start). This is the lag a monitor displays (Bently's convention),
//!   measured per probe direction, x and y. Over whole revolutions the
//!   sums are exact for a steady signal (module `sums`). While the speed
//!   changes the vector changes with it, `X(θ)`; a window of `n`
//!   revolutions reads `(1/πn) ∫ x e^{−iθ} dθ`, which differs from the
//!   vector at the window's middle by
//!   `(2πn)² X''/24 + i (X̄(end) − X̄(start))/(4πn) + …`: the window's mean
//!   against its middle, and the image of the signal's conjugate
//!   component (a vector that changes by 10 % across an 8-revolution
//!   window is read within 0.1 % of it: docs/monitoring.md).
//! * **Direct**: the peak-to-peak of x and of y over the window, m (the
//!   `S_(p-p)` of ISO 20816-1 / ISO 7919-1), largest sample less smallest.
//! * **Smax**: the largest distance of the probe's position from its mean
//!   position over the window, m (ISO 7919-1's `S_max` from two orthogonal
//!   probes, zero to peak). Each revolution's distances are measured from
//!   the window's mean as that revolution began.
//! * **Gap**: the mean position, x and y, m (`a_0`: the mean in angle).
//! * **Forward and backward 1X**: the radii of the 1X orbit's forward
//!   (with the spin, `x` towards `y`) and backward circles: with the
//!   complex vectors `X = A cos φ − i A sin φ` of x and `Y` of y,
//!   `r_f = |X + iY|/2`, `r_b = |X̄ + iȲ|/2` (the full spectrum's 1X and
//!   −1X lines). `r_b > r_f` is a reverse whirl.
//! * **Journals**: each film journal's mean position relative to its
//!   housing `ē`, as the eccentricity ratio `ε = |ē|/c` and the attitude
//!   angle `ψ`, rad: the angle from the load line (gravity, −y) to `ē`,
//!   positive in the direction of rotation (−y towards +x),
//!   `ψ = atan2(ē_x, −ē_y)`.
//! * **Faults**: each rub's fraction of the window's time in contact and
//!   the contacts that began in it; each pedestal's fraction of the time
//!   lifted from its seat.
//! * **Speed**: the window's mean, `2π n / T`, rad/s.

use heapless::Vec;

use super::sums::Terms;
use super::{Monitor, ProbeSums, Record, TAU};
use crate::layout::{MAX_BEARINGS, MAX_PEDESTALS, MAX_RUBS};

/// An order's vector: amplitude (m, zero to peak) and phase lag (rad,
/// `[0, 2π)`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vector {
    /// m, zero to peak.
    pub amplitude: f64,
    /// rad, the lag from the keyphasor to the positive peak, `[0, 2π)`.
    pub phase: f64,
}

/// One probe direction's indicators.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Axis {
    /// Mean position, m.
    pub gap: f64,
    /// Peak-to-peak, m.
    pub direct: f64,
    /// ½X, 1X, 2X, 3X ([`super::ORDERS`]).
    pub orders: [Vector; 4],
}

impl Axis {
    /// The 1X vector.
    pub fn once(&self) -> Vector {
        self.orders[1]
    }
}

/// One probe's indicators.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProbeIndicators {
    /// x and y.
    pub axes: [Axis; 2],
    /// m, zero to peak.
    pub smax: f64,
    /// 1X forward whirl radius, m.
    pub forward: f64,
    /// 1X backward whirl radius, m.
    pub backward: f64,
}

/// A film journal's position in its bearing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Journal {
    /// Mean position relative to the housing, m.
    pub position: [f64; 2],
    /// `ε = |ē|/c`.
    pub eccentricity: f64,
    /// `ψ`, rad, in `(−π, π]`.
    pub attitude: f64,
}

/// The indicators of the window (module docs).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Indicators<const C: usize> {
    /// Whole revolutions summed.
    pub revolutions: usize,
    /// Mean speed, rad/s.
    pub speed: f64,
    /// Each probe's.
    pub probes: Vec<ProbeIndicators, C>,
    /// Each film journal's.
    pub journals: Vec<Journal, MAX_BEARINGS>,
    /// Each rub's fraction of the time in contact.
    pub contact: Vec<f64, MAX_RUBS>,
    /// Each rub's contacts begun.
    pub impacts: Vec<u16, MAX_RUBS>,
    /// Each pedestal's fraction of the time lifted from its seat.
    pub lift: Vec<f64, MAX_PEDESTALS>,
}

/// Order `k`'s (index into [`super::ORDERS`]) `(A cos φ, A sin φ)` from
/// one signal's sums `t` over `n` revolutions.
fn components(t: &Terms<f64>, k: usize, n: f64) -> (f64, f64) {
    (t[1 + 2 * k] / (core::f64::consts::PI * n), t[2 + 2 * k] / (core::f64::consts::PI * n))
}

/// The window's mean speed, rad/s, over `n` revolutions of `duration` s.
pub(super) fn mean_speed(duration: f64, n: f64) -> f64 {
    if duration > 0.0 {
        TAU * n / duration
    } else {
        0.0
    }
}

/// What the alarms compare of a probe (module `alarm`): the larger of its
/// x and y direct, and of their 1X amplitudes, as [`Indicators`] has them,
/// from its window's extremes `max`, `min` and 1X sums `once` (`[S_c,
/// S_s]` of x and of y; none: 1X not asked for, 0) over `n` revolutions.
pub(super) fn alarm_values(max: [f64; 2], min: [f64; 2], once: Option<[[f64; 2]; 2]>, n: f64) -> (f64, f64) {
    let pi_n = core::f64::consts::PI * n;
    let amplitude = |s: [f64; 2]| libm::hypot(s[0] / pi_n, s[1] / pi_n);
    let once = once.map_or(0.0, |[x, y]| amplitude(x).max(amplitude(y)));
    ((max[0] - min[0]).max(max[1] - min[1]), once)
}

/// Order `k`'s vector of one signal's sums `t` over `n` revolutions.
fn vector(t: &Terms<f64>, k: usize, n: f64) -> Vector {
    let (c, s) = components(t, k, n);
    // (atan2 is in [−π, π]: one turn added wraps it, as `wrap` would)
    let phase = libm::atan2(s, c);
    let phase = if phase < 0.0 { phase + TAU } else { phase };
    Vector { amplitude: libm::hypot(c, s), phase: if phase >= TAU { 0.0 } else { phase } }
}

/// One probe's window, summed ([`Monitor::probe`]): each of its
/// indicators computed on its own, so that a telemetry computes only what
/// it sends (the same numbers as [`Monitor::indicators`]' to the bit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeWindow {
    sums: ProbeSums<f64>,
    /// Revolutions summed (> 0).
    n: f64,
}

impl ProbeWindow {
    pub(super) fn new(sums: ProbeSums<f64>, n: usize) -> Self {
        Self { sums, n: n as f64 }
    }

    /// Axis `axis`'s (0: x, 1: y) vector of order `k` (index into
    /// [`super::ORDERS`]: 0 ½X, 1 1X, 2 2X, 3 3X).
    pub fn vector(&self, axis: usize, k: usize) -> Vector {
        vector(&self.sums.terms[axis], k, self.n)
    }

    /// [`ProbeWindow::vector`]'s amplitude alone (its phase not computed).
    pub fn amplitude(&self, axis: usize, k: usize) -> f64 {
        let (c, s) = components(&self.sums.terms[axis], k, self.n);
        libm::hypot(c, s)
    }

    /// Axis `axis`'s peak-to-peak, m.
    pub fn direct(&self, axis: usize) -> f64 {
        self.sums.max[axis] - self.sums.min[axis]
    }

    /// Axis `axis`'s mean position, m.
    pub fn gap(&self, axis: usize) -> f64 {
        self.sums.terms[axis][0] / (TAU * self.n)
    }

    /// Smax, m.
    pub fn smax(&self) -> f64 {
        self.sums.smax
    }

    /// All of the probe's indicators.
    pub fn indicators(&self) -> ProbeIndicators {
        let axis = |a: usize| Axis {
            gap: self.gap(a),
            direct: self.direct(a),
            orders: core::array::from_fn(|k| self.vector(a, k)),
        };
        let (p, n) = (&self.sums, self.n);
        let axes = [axis(0), axis(1)];
        // 1X: a = A cos φ, b = A sin φ of x and y.
        let ((ax, bx), (ay, by)) = (components(&p.terms[0], 1, n), components(&p.terms[1], 1, n));
        ProbeIndicators {
            axes,
            smax: p.smax,
            forward: 0.5 * libm::hypot(ax + by, ay - bx),
            backward: 0.5 * libm::hypot(ax - by, ay + bx),
        }
    }
}

/// The indicators of the `n` revolutions the monitor keeps, of their sums
/// `t` (the probes' only if `probes`, into room for `K ≥ C`: else the
/// list is left empty).
pub(super) fn from_sums<const C: usize, const R: usize, const K: usize>(
    m: &Monitor<C, R>,
    t: &Record<f64, C>,
    n: usize,
    probes: bool,
) -> Indicators<K> {
    let mut out = Indicators::<K> { revolutions: n, ..Default::default() };
    if n == 0 {
        // Nothing summed yet: every indicator 0.
        if probes {
            out.probes.extend((0..m.channels.probes).map(|_| ProbeIndicators::default()));
        }
        out.journals.extend(m.channels.clearances.iter().map(|_| Journal::default()));
        out.contact.extend((0..m.channels.rubs).map(|_| 0.0));
        out.impacts.extend((0..m.channels.rubs).map(|_| 0));
        out.lift.extend((0..m.channels.pedestals).map(|_| 0.0));
        return out;
    }
    let nf = n as f64;
    out.speed = mean_speed(t.duration, nf);
    if probes {
        out.probes.extend(t.probes[..m.channels.probes].iter().map(|p| ProbeWindow::new(*p, n).indicators()));
    }
    for (j, c) in m.channels.clearances.iter().enumerate() {
        let e = [t.journals[j][0] / (TAU * nf), t.journals[j][1] / (TAU * nf)];
        let size = libm::hypot(e[0], e[1]);
        let attitude = if size > 0.0 { libm::atan2(e[0], -e[1]) } else { 0.0 };
        let _ = out.journals.push(Journal { position: e, eccentricity: size / c, attitude });
    }
    let fraction = |time: f64| if t.duration > 0.0 { time / t.duration } else { 0.0 };
    out.contact.extend(t.contact[..m.channels.rubs].iter().map(|&x| fraction(x)));
    out.impacts.extend(t.impacts[..m.channels.rubs].iter().copied());
    out.lift.extend(t.lift[..m.channels.pedestals].iter().map(|&x| fraction(x)));
    out
}
