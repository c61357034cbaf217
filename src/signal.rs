//! Signal processing for the pictures and tables rotor engineers read:
//! the amplitude spectrum, peaks at the orders of the running speed,
//! once-per-revolution (Poincaré) sampling and the period count.

use std::f64::consts::{PI, TAU};

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

/// A one-sided amplitude spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies, Hz: `k · fs / N`, `k = 0 ..= N/2`.
    pub freqs_hz: Vec<f64>,
    /// Amplitude of each bin, in the signal's unit: a sinusoid of
    /// amplitude `A` at a bin frequency reads `A` there. Bin 0 holds the
    /// absolute mean (the mean is removed before the window, so the static
    /// offset does not leak into the low bins).
    pub amplitudes: Vec<f64>,
}

impl Spectrum {
    /// The bin spacing, Hz (0 for an empty spectrum).
    pub fn resolution(&self) -> f64 {
        if self.freqs_hz.len() > 1 {
            self.freqs_hz[1] - self.freqs_hz[0]
        } else {
            0.0
        }
    }
}

/// The amplitude spectrum of `samples` taken at `sample_rate_hz`: mean
/// removed, periodic Hann window, one-sided, scaled by the window's
/// coherent gain so that a sinusoid `A sin(2π f t)` with `f` on a bin
/// peaks at exactly `A` (off a bin the Hann window reads low by at most
/// 15 %, its scalloping loss at half a bin).
pub fn amplitude_spectrum(samples: &[f64], sample_rate_hz: f64) -> Spectrum {
    let n = samples.len();
    if n == 0 {
        return Spectrum { freqs_hz: Vec::new(), amplitudes: Vec::new() };
    }
    let mean = samples.iter().sum::<f64>() / n as f64;
    let window: Vec<f64> = (0..n).map(|k| 0.5 - 0.5 * (TAU * k as f64 / n as f64).cos()).collect();
    let gain: f64 = window.iter().sum();
    let mut buffer: Vec<Complex<f64>> =
        samples.iter().zip(&window).map(|(&s, &w)| Complex::new((s - mean) * w, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buffer);
    let half = n / 2;
    let freqs_hz = (0..=half).map(|k| k as f64 * sample_rate_hz / n as f64).collect();
    let amplitudes = (0..=half)
        .map(|k| {
            if k == 0 {
                mean.abs()
            } else if 2 * k == n {
                buffer[k].norm() / gain
            } else {
                2.0 * buffer[k].norm() / gain
            }
        })
        .collect();
    Spectrum { freqs_hz, amplitudes }
}

/// How many bins either side of an order's frequency [`order_amplitude`]
/// searches by default: the nearest bin is within half a bin, and one bin
/// keeps the ½X and 1X searches apart down to a few revolutions a record.
pub const ORDER_HALF_WIDTH_BINS: usize = 1;

/// The peak amplitude at frequency `freq_hz` (an order of the running
/// speed: ½X, 1X, 2X): the largest bin within `half_width_bins` bins of
/// it. 0 if the frequency is outside the spectrum.
pub fn order_amplitude(spectrum: &Spectrum, freq_hz: f64, half_width_bins: usize) -> f64 {
    let df = spectrum.resolution();
    let n = spectrum.amplitudes.len();
    if n < 2 || df.is_nan() || df <= 0.0 || !freq_hz.is_finite() {
        return 0.0;
    }
    let centre = (freq_hz.abs() / df).round();
    if centre > (n - 1 + half_width_bins) as f64 {
        return 0.0;
    }
    let centre = centre as usize;
    let lo = centre.saturating_sub(half_width_bins).max(1);
    let hi = (centre + half_width_bins).min(n - 1);
    (lo..=hi).map(|k| spectrum.amplitudes[k]).fold(0.0, f64::max)
}

/// The amplitude at exactly `freq_hz` of `samples` taken at
/// `sample_rate_hz`: the windowed Fourier sum `A = 2 |Σ wₖ xₖ
/// e^{−2πi f k/fₛ}| / Σ wₖ`, the mean removed, with the periodic Hann window
/// of [`amplitude_spectrum`]. It reads a sinusoid at `freq_hz` exactly
/// whatever the record's length, where the spectrum's nearest bin can read
/// up to 15 % low. 0 if `freq_hz` is not between 0 and the Nyquist
/// frequency or there are fewer than two samples.
pub fn fourier_amplitude(samples: &[f64], sample_rate_hz: f64, freq_hz: f64) -> f64 {
    let n = samples.len();
    let f = freq_hz.abs();
    if n < 2 || !(f > 0.0 && f < 0.5 * sample_rate_hz) {
        return 0.0;
    }
    let mean = samples.iter().sum::<f64>() / n as f64;
    let omega = TAU * f / sample_rate_hz;
    let (mut sum, mut gain) = (Complex::new(0.0, 0.0), 0.0);
    for (k, &x) in samples.iter().enumerate() {
        let w = 0.5 - 0.5 * (TAU * k as f64 / n as f64).cos();
        sum += Complex::from_polar(w * (x - mean), -omega * k as f64);
        gain += w;
    }
    2.0 * sum.norm() / gain
}

/// The ½X, 1X and 2X amplitudes of `samples` (taken at `sample_rate_hz`,
/// constant speed `speed_rpm`). Each is the larger of
/// * the Fourier sum at the order's frequency itself
///   ([`fourier_amplitude`]), exact for a component there (a record of 2 s
///   at 8000 rpm holds 266⅔ revolutions: 1X lies a third of a bin off, and
///   its bin reads 7 % low); and
/// * the largest bin of the spectrum within [`ORDER_HALF_WIDTH_BINS`] of it
///   ([`order_amplitude`]), which catches a component close to the order
///   but not on it (an oil whirl just below ½X).
///
/// In a record of whole pairs of revolutions (as `sweep` takes) every
/// order lies on a bin, and both readings are free of the window's side
/// lobes of the other orders; a search between the bins would not be, and
/// would read a 1X four bins away as 1 % of itself at ½X. Off the bins a
/// component leaks in below 3e-4 of its amplitude ten bins away.
pub fn order_peaks(samples: &[f64], sample_rate_hz: f64, speed_rpm: f64) -> [f64; 3] {
    let f1 = speed_rpm.abs() / 60.0;
    let spectrum = amplitude_spectrum(samples, sample_rate_hz);
    [0.5, 1.0, 2.0].map(|k| {
        let bins = order_amplitude(&spectrum, k * f1, ORDER_HALF_WIDTH_BINS);
        fourier_amplitude(samples, sample_rate_hz, k * f1).max(bins)
    })
}

/// Where the wrapped rotor angle passes through 0 (mod 2π): for each
/// crossing between samples `i` and `i + 1`, `(i, s)` with `s ∈ [0, 1)`
/// the fraction of the way at which it crosses (linear in the angle, exact
/// at constant speed). Works for either direction of rotation; a step of
/// more than π between samples is taken as the wrap.
pub fn revolution_crossings(angle: &[f64]) -> Vec<(usize, f64)> {
    let mut out = Vec::new();
    for i in 0..angle.len().saturating_sub(1) {
        let (a0, a1) = (angle[i], angle[i + 1]);
        let d = a1 - a0;
        if d < -PI {
            // Forward: a0 + s (d + 2π) = 2π.
            let s = (TAU - a0) / (d + TAU);
            out.push((i, s.clamp(0.0, 1.0 - f64::EPSILON)));
        } else if d > PI {
            // Reverse: a0 + s (d − 2π) = 0.
            let s = a0 / (TAU - d);
            out.push((i, s.clamp(0.0, 1.0 - f64::EPSILON)));
        }
    }
    out
}

/// `signal` at `i + s`: cubic Lagrange through four neighbouring samples
/// (`i−1 … i+2`, shifted inwards at the ends; error ~ (ωΔt)⁴ of the
/// amplitude), linear with fewer than four samples.
pub fn interpolate(signal: &[f64], i: usize, s: f64) -> f64 {
    let n = signal.len();
    if n >= 4 {
        let j0 = i.saturating_sub(1).min(n - 4);
        let t = (i - j0) as f64 + s; // position relative to node j0
        let mut v = 0.0;
        for a in 0..4 {
            let mut l = 1.0;
            for b in 0..4 {
                if a != b {
                    l *= (t - b as f64) / (a as f64 - b as f64);
                }
            }
            v += l * signal[j0 + a];
        }
        v
    } else if i + 1 < n {
        signal[i] + s * (signal[i + 1] - signal[i])
    } else {
        signal[n - 1]
    }
}

/// Once-per-revolution samples of the orbit `(x, y)`: the position each
/// time the rotor angle passes 0, interpolated at the crossing.
pub fn poincare(angle: &[f64], x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    revolution_crossings(angle)
        .into_iter()
        .filter(|&(i, _)| i + 1 < x.len() && i + 1 < y.len())
        .map(|(i, s)| (interpolate(x, i, s), interpolate(y, i, s)))
        .collect()
}

/// The size of an orbit: the larger of its peak-to-peak extents in x and y.
pub fn orbit_size(x: &[f64], y: &[f64]) -> f64 {
    let ptp = |v: &[f64]| {
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &a| (l.min(a), h.max(a)));
        if hi >= lo {
            hi - lo
        } else {
            0.0
        }
    };
    ptp(x).max(ptp(y))
}

/// Default tolerance of [`period_count`], relative to the orbit size.
pub const PERIOD_TOLERANCE: f64 = 0.02;

/// The number of distinct points among `points` (greedy clustering: a
/// point within `tolerance` of a cluster's first point joins it).
pub fn distinct_points(points: &[(f64, f64)], tolerance: f64) -> usize {
    let mut centres: Vec<(f64, f64)> = Vec::new();
    for &(x, y) in points {
        if !centres.iter().any(|&(cx, cy)| (x - cx).hypot(y - cy) <= tolerance) {
            centres.push((x, y));
        }
    }
    centres.len()
}

/// The period count of a Poincaré map: the number of distinct points, two
/// points being the same when closer than `rel_tolerance × orbit_size`.
/// 1 is a synchronous (period-1) motion, 2 a period-doubled one (½X), …;
/// a count near the number of points means no repetition within the record
/// (quasi-periodic or chaotic). 0 for no points.
pub fn period_count(points: &[(f64, f64)], orbit_size: f64, rel_tolerance: f64) -> usize {
    distinct_points(points, rel_tolerance * orbit_size)
}

/// Longest period [`classify`] looks for, revolutions.
pub const MAX_PERIOD: usize = 12;

/// Default return tolerance of [`classify`], relative to the orbit size:
/// 0.5 %. A settled periodic motion of this rotor returns to within 0.03 %
/// (the interpolation of the once-per-revolution samples and what is left
/// of the transient), the grazing rub's chaotic motion at 4500 rpm misses by
/// 2–6 % (docs/validation.md): the tolerance lies between, with margin on
/// both sides.
pub const RETURN_TOLERANCE: f64 = 0.005;

/// The kind of a steady motion, from its once-per-revolution samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Period-n: the motion repeats every n revolutions (n = 1 synchronous,
    /// 2 with ½X, …).
    Periodic(usize),
    /// No period up to [`MAX_PERIOD`] revolutions: quasi-periodic or chaotic.
    NonPeriodic,
}

impl Motion {
    /// `"period 3"` or `"non-periodic"`.
    pub fn label(self) -> String {
        match self {
            Motion::Periodic(n) => format!("period {n}"),
            Motion::NonPeriodic => "non-periodic".into(),
        }
    }

    /// The period, 0 for a non-periodic motion (the CSV's number).
    pub fn period(self) -> usize {
        match self {
            Motion::Periodic(n) => n,
            Motion::NonPeriodic => 0,
        }
    }
}

/// Classifies a steady motion by its once-per-revolution samples `P_k`.
///
/// **Period n** is the smallest `n ≤ max_period` for which every sample
/// comes back to within `rel_tolerance × orbit_size` of itself n
/// revolutions later, `|P_{k+n} − P_k| ≤ tol` for every k of the record,
/// with at least `3n` samples (so the pattern is seen to repeat twice).
/// **Non-periodic** when no such n exists: the motion does not repeat within
/// `max_period` revolutions, to the tolerance, over the record
/// (quasi-periodic or chaotic). Unlike the distinct-point count
/// ([`period_count`]) the verdict does not grow with the record, and a
/// motion that only drifts slowly through a few clusters is not periodic.
/// A record with no samples is non-periodic.
pub fn classify(points: &[(f64, f64)], orbit_size: f64, rel_tolerance: f64, max_period: usize) -> Motion {
    let tol = rel_tolerance * orbit_size;
    for n in 1..=max_period {
        if points.len() < 3 * n {
            break;
        }
        let returns = points.iter().zip(&points[n..]).all(|(a, b)| (b.0 - a.0).hypot(b.1 - a.1) <= tol);
        if returns {
            return Motion::Periodic(n);
        }
    }
    Motion::NonPeriodic
}

/// Unwraps a wrapped rotor angle (steps taken in (−π, π]): the continuous
/// angle, for order tracking. Needs less than half a revolution a sample.
pub fn unwrap_angle(angle: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(angle.len());
    let mut offset = 0.0;
    for (i, &a) in angle.iter().enumerate() {
        if i > 0 {
            let d = a - angle[i - 1];
            if d < -PI {
                offset += TAU;
            } else if d > PI {
                offset -= TAU;
            }
        }
        out.push(a + offset);
    }
    out
}

/// Amplitude of order `order` of `signal` over a window of
/// `2·half_width` rad of rotor angle centred on `centre` (unwrapped angle
/// `angle`, one value a sample): the angle-domain Fourier coefficient
///
/// ```text
///   A = 2 |Σ w_i (x_i − x̄) e^{−i·order·φ_i} Δφ_i| / Σ w_i Δφ_i,
///   w = ½ (1 + cos(π (φ − φ_c) / half_width)),
/// ```
///
/// a Hann window in angle, each sample weighted by the angle it covers
/// (`Δφ_i`, half the angle to each neighbour), `x̄` the window's weighted
/// mean. In the angle domain every order is a fixed number of cycles over
/// the window whatever the speed does, so a run-up's orders are read
/// without the smearing of a time window (computed order tracking). Orders
/// that are multiples of `π / half_width` apart do not leak into each
/// other (a window of 16 revolutions separates ½X, 1X and 2X exactly).
/// `None` when the window is not wholly inside the record.
pub fn order_in_angle_window(angle: &[f64], signal: &[f64], order: f64, centre: f64, half_width: f64) -> Option<f64> {
    order_vector_in_angle_window(angle, signal, order, centre, half_width).map(|(amplitude, _)| amplitude)
}

/// [`order_in_angle_window`]'s amplitude with the order's phase lag, rad
/// in `[0, 2π)`: the signal read as `A cos(kθ − φ)` in the (unwrapped)
/// angle `θ`, the lag from `θ = 0` (mod 2π) to the order's positive peak.
pub fn order_vector_in_angle_window(
    angle: &[f64],
    signal: &[f64],
    order: f64,
    centre: f64,
    half_width: f64,
) -> Option<(f64, f64)> {
    let n = angle.len().min(signal.len());
    if n < 3 || half_width.is_nan() || half_width <= 0.0 {
        return None;
    }
    let (lo, hi) = (centre - half_width, centre + half_width);
    let (first, last) = (angle[0].min(angle[n - 1]), angle[0].max(angle[n - 1]));
    if lo < first || hi > last {
        return None;
    }
    let mut weights = Vec::new();
    let mut values = Vec::new();
    let mut phases = Vec::new();
    for i in 0..n {
        let d = angle[i] - centre;
        if d.abs() > half_width {
            continue;
        }
        let prev = if i > 0 { angle[i - 1] } else { angle[i] };
        let next = if i + 1 < n { angle[i + 1] } else { angle[i] };
        let span = 0.5 * (next - prev).abs();
        weights.push(0.5 * (1.0 + (PI * d / half_width).cos()) * span);
        values.push(signal[i]);
        phases.push(angle[i]);
    }
    let total: f64 = weights.iter().sum();
    if total <= 0.0 {
        return None;
    }
    let mean = weights.iter().zip(&values).map(|(w, x)| w * x).sum::<f64>() / total;
    let (mut re, mut im) = (0.0, 0.0);
    for ((w, x), p) in weights.iter().zip(&values).zip(&phases) {
        let a = order * p;
        re += w * (x - mean) * a.cos();
        im -= w * (x - mean) * a.sin();
    }
    Some((2.0 * re.hypot(im) / total, (-im).atan2(re).rem_euclid(TAU)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(n: usize, fs: f64, parts: &[(f64, f64, f64)]) -> Vec<f64> {
        (0..n)
            .map(|k| {
                let t = k as f64 / fs;
                parts.iter().map(|&(a, f, ph)| a * (TAU * f * t + ph).sin()).sum()
            })
            .collect()
    }

    #[test]
    fn a_sinusoid_on_a_bin_peaks_at_its_amplitude() {
        let fs = 3200.0;
        let n = 3200;
        let x: Vec<f64> = sine(n, fs, &[(2.5e-5, 75.0, 0.3), (4e-6, 150.0, 1.0)]).iter().map(|v| v + 1e-3).collect();
        let s = amplitude_spectrum(&x, fs);
        assert_eq!(s.freqs_hz.len(), n / 2 + 1);
        assert!((s.resolution() - 1.0).abs() < 1e-12);
        assert!((s.amplitudes[75] - 2.5e-5).abs() < 1e-12, "{}", s.amplitudes[75]);
        assert!((s.amplitudes[150] - 4e-6).abs() < 1e-12);
        assert!((s.amplitudes[0] - 1e-3).abs() < 1e-12);
        // The mean does not leak.
        assert!(s.amplitudes[1] < 1e-12);
        // Hann: half the amplitude in each neighbour, nothing two bins off.
        assert!((s.amplitudes[74] - 1.25e-5).abs() < 1e-11);
        assert!(s.amplitudes[73] < 1e-11);
        // Odd length works too.
        let y = sine(3199, fs, &[(1.0, 3200.0 / 3199.0 * 40.0, 0.0)]);
        let s = amplitude_spectrum(&y, fs);
        assert!((s.amplitudes[40] - 1.0).abs() < 1e-9);
    }

    #[test]
    fn off_bin_amplitude_is_within_the_hann_scalloping_loss() {
        let fs = 3200.0;
        let x = sine(3200, fs, &[(1.0, 75.5, 0.0)]);
        let s = amplitude_spectrum(&x, fs);
        let peak = order_amplitude(&s, 75.5, 1);
        assert!(peak < 1.0 && peak > 0.84, "{peak}");
    }

    #[test]
    fn order_peaks_pick_half_one_and_two_x() {
        let fs = 3200.0;
        // 4500 rpm = 75 Hz; a record of 2 s puts ½X on a bin.
        let x = sine(6400, fs, &[(3e-6, 37.5, 0.0), (2e-5, 75.0, 0.5), (5e-6, 150.0, 1.0)]);
        let [h, one, two] = order_peaks(&x, fs, 4500.0);
        assert!((h - 3e-6).abs() < 1e-12 && (one - 2e-5).abs() < 1e-12 && (two - 5e-6).abs() < 1e-12);
        // Negative speed: the same orders.
        assert_eq!(order_peaks(&x, fs, -4500.0), [h, one, two]);
        // Beyond the Nyquist frequency, or no frequency: nothing.
        assert_eq!(fourier_amplitude(&x, fs, 5000.0), 0.0);
        assert_eq!(fourier_amplitude(&x, fs, f64::NAN), 0.0);
        assert_eq!(fourier_amplitude(&x[..1], fs, 75.0), 0.0);
        assert_eq!(order_peaks(&x, fs, 200_000.0)[1], 0.0);
    }

    #[test]
    fn order_peaks_off_the_bins_read_the_amplitudes_exactly() {
        // 8000 rpm over 2 s: 266⅔ revolutions, 1X a third of a bin off, ½X
        // and 2X two thirds; the spectrum's nearest bins read low.
        let (fs, f1) = (3200.0, 8000.0 / 60.0);
        let parts = [(4e-6, 0.5 * f1, 0.2), (1.1e-4, f1, 1.3), (9e-6, 2.0 * f1, -0.4)];
        let x: Vec<f64> = sine(6400, fs, &parts).iter().map(|v| v + 2e-5).collect();
        let peaks = order_peaks(&x, fs, 8000.0);
        for (p, &(a, _, _)) in peaks.iter().zip(&parts) {
            assert!((p - a).abs() < 1e-4 * a, "{p} against {a}");
        }
        let bins = order_amplitude(&amplitude_spectrum(&x, fs), f1, 1);
        assert!(bins < 0.95 * 1.1e-4, "the nearest bin reads {bins}: the case is off the bins");
    }

    #[test]
    fn a_tone_near_an_order_reads_at_least_its_bin_and_a_far_one_nothing() {
        let (fs, n, f1) = (3200.0, 6400, 8000.0 / 60.0);
        let bin = fs / n as f64;
        // A whirl 0.6 bin above ½X: at least what its nearest bin reads
        // (Hann's scalloping: 85 % or more), never more than it is.
        let x = sine(n, fs, &[(3e-6, 0.5 * f1 + 0.6 * bin, 0.7), (1e-4, f1, 0.0)]);
        let [half, one, _] = order_peaks(&x, fs, 8000.0);
        assert!(half > 0.85 * 3e-6 && half < 3e-6 * (1.0 + 1e-9), "{half}");
        assert!((one - 1e-4).abs() < 1e-8, "{one}");
        // A short record of whole pairs of revolutions, as `sweep` takes
        // (500 rpm, 8 revolutions in 0.96 s: ½X and 1X four bins apart, both
        // on bins): 1X does not leak into ½X.
        let (n, f1) = (3072, 500.0 / 60.0);
        let x = sine(n, fs, &[(1.3e-5, f1, 0.4)]);
        let [half, one, two] = order_peaks(&x, fs, 500.0);
        assert!(half < 1e-12 * 1.3e-5 && two < 1e-12 * 1.3e-5, "½X {half}, 2X {two}");
        assert!((one - 1.3e-5).abs() < 1e-12 * 1.3e-5, "{one}");
    }

    /// The angle of a rotor turning at `f` Hz from `phi0`, wrapped.
    fn angle(n: usize, fs: f64, f: f64, phi0: f64) -> Vec<f64> {
        (0..n).map(|k| (phi0 + TAU * f * k as f64 / fs).rem_euclid(TAU)).collect()
    }

    #[test]
    fn poincare_samples_at_the_angle_zero_crossings() {
        let (fs, f) = (3200.0, 75.0);
        let n = 3200;
        let phi = angle(n, fs, f, 0.2);
        // Orbit x = cos φ, y = sin φ: every crossing samples (1, 0).
        let x: Vec<f64> = phi.iter().map(|p| 1e-5 * p.cos()).collect();
        let y: Vec<f64> = phi.iter().map(|p| 1e-5 * p.sin()).collect();
        let pts = poincare(&phi, &x, &y);
        assert!((pts.len() as i64 - 75).abs() <= 1, "{}", pts.len());
        for &(px, py) in &pts {
            assert!((px - 1e-5).abs() < 1e-9 && py.abs() < 1e-8, "{px} {py}");
        }
        assert_eq!(period_count(&pts, orbit_size(&x, &y), PERIOD_TOLERANCE), 1);
        // Reversed rotation crosses downwards.
        let back: Vec<f64> = angle(n, fs, -f, 0.2);
        assert!((poincare(&back, &x, &y).len() as i64 - 75).abs() <= 1);
    }

    #[test]
    fn a_subharmonic_gives_period_two_and_a_fifth_gives_five() {
        let (fs, f) = (3200.0, 8000.0 / 60.0);
        let n = 6400;
        let phi = angle(n, fs, f, 0.0);
        let t = |k: usize| k as f64 / fs;
        for (sub, expect) in [(1.0, 1usize), (2.0, 2), (5.0, 5)] {
            let x: Vec<f64> =
                (0..n).map(|k| 1e-5 * (TAU * f * t(k)).cos() + 4e-6 * (TAU * f / sub * t(k) + 0.7).cos()).collect();
            let y: Vec<f64> =
                (0..n).map(|k| 1e-5 * (TAU * f * t(k)).sin() + 4e-6 * (TAU * f / sub * t(k) + 0.7).sin()).collect();
            let pts = poincare(&phi, &x, &y);
            assert_eq!(period_count(&pts, orbit_size(&x, &y), PERIOD_TOLERANCE), expect, "1/{sub}");
        }
        // Incommensurate: no repetition.
        let x: Vec<f64> = (0..n).map(|k| (TAU * f * t(k)).cos() + 0.4 * (TAU * f * 0.3819 * t(k)).cos()).collect();
        let y: Vec<f64> = (0..n).map(|k| (TAU * f * t(k)).sin() + 0.4 * (TAU * f * 0.3819 * t(k)).sin()).collect();
        let pts = poincare(&phi, &x, &y);
        assert!(period_count(&pts, orbit_size(&x, &y), PERIOD_TOLERANCE) > 20);
    }

    /// The orbit of a rotor at `f` Hz with a whirl of amplitude `b` at
    /// `ratio × f`, sampled at `fs` for `n` samples: angle, x, y.
    fn whirling(fs: f64, f: f64, n: usize, b: f64, ratio: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let t = |k: usize| k as f64 / fs;
        let phi = angle(n, fs, f, 0.0);
        let x = (0..n).map(|k| 1e-4 * (TAU * f * t(k)).cos() + b * (TAU * f * ratio * t(k) + 0.4).cos()).collect();
        let y = (0..n).map(|k| 1e-4 * (TAU * f * t(k)).sin() + b * (TAU * f * ratio * t(k) + 0.4).sin()).collect();
        (phi, x, y)
    }

    fn class_of(fs: f64, f: f64, b: f64, ratio: f64) -> Motion {
        let (phi, x, y) = whirling(fs, f, (2.0 * fs) as usize, b, ratio);
        classify(&poincare(&phi, &x, &y), orbit_size(&x, &y), RETURN_TOLERANCE, MAX_PERIOD)
    }

    #[test]
    fn periodic_motions_classify_by_their_period() {
        // 4500 rpm: a whirl locked at 1/2, 2/5 and 3/10 of the speed, and none.
        let f = 75.0;
        assert_eq!(class_of(3200.0, f, 0.0, 0.0), Motion::Periodic(1));
        assert_eq!(class_of(3200.0, f, 4e-5, 0.5), Motion::Periodic(2));
        assert_eq!(class_of(3200.0, f, 4e-5, 0.4), Motion::Periodic(5));
        assert_eq!(class_of(3200.0, f, 4e-5, 0.3), Motion::Periodic(10));
        assert_eq!(Motion::Periodic(5).label(), "period 5");
        assert_eq!(Motion::NonPeriodic.period(), 0);
    }

    #[test]
    fn quasi_periodic_motions_are_non_periodic() {
        let f = 75.0;
        // Incommensurate whirl.
        assert_eq!(class_of(3200.0, f, 4e-5, 0.381966), Motion::NonPeriodic);
        // A whirl 0.5 Hz off the 2/5 lock (29.5 Hz at 75 Hz): its points
        // drift round a closed curve once over the 2 s record, 12° per
        // five revolutions, 2.6 % of the orbit size.
        assert_eq!(class_of(3200.0, f, 4e-5, 29.5 / 75.0), Motion::NonPeriodic);
    }

    #[test]
    fn chaotic_and_noisy_sequences_are_non_periodic_unless_the_scatter_is_within_tolerance() {
        // The logistic map in its chaotic regime.
        let mut v = 0.3;
        let chaos: Vec<(f64, f64)> = (0..200)
            .map(|_| {
                v = 3.9 * v * (1.0 - v);
                (v, 0.0)
            })
            .collect();
        assert_eq!(classify(&chaos, 1.0, RETURN_TOLERANCE, MAX_PERIOD), Motion::NonPeriodic);
        // Period 5 with a pseudo-random scatter: 1.5 % of the orbit size is
        // not periodic (the grazing rub's "noisy period 5"), 0.1 % is.
        let corners: Vec<(f64, f64)> =
            (0..5).map(|k| ((TAU * k as f64 / 5.0).cos(), (TAU * k as f64 / 5.0).sin())).collect();
        let mut seed = 12345u64;
        let mut noise = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for (scatter, expect) in [(0.015 * 2.0, Motion::NonPeriodic), (0.001 * 2.0, Motion::Periodic(5))] {
            let pts: Vec<(f64, f64)> = (0..150)
                .map(|k| (corners[k % 5].0 + scatter * noise(), corners[k % 5].1 + scatter * noise()))
                .collect();
            assert_eq!(classify(&pts, 2.0, RETURN_TOLERANCE, MAX_PERIOD), expect, "scatter {scatter}");
        }
    }

    #[test]
    fn a_period_needs_three_repeats_and_no_samples_are_non_periodic() {
        assert_eq!(classify(&[], 1.0, RETURN_TOLERANCE, MAX_PERIOD), Motion::NonPeriodic);
        assert_eq!(classify(&[(0.0, 0.0); 2], 1.0, RETURN_TOLERANCE, MAX_PERIOD), Motion::NonPeriodic);
        assert_eq!(classify(&[(0.0, 0.0); 3], 1.0, RETURN_TOLERANCE, MAX_PERIOD), Motion::Periodic(1));
        let two: Vec<(f64, f64)> = (0..5).map(|k| ((k % 2) as f64, 0.0)).collect();
        assert_eq!(classify(&two, 1.0, RETURN_TOLERANCE, MAX_PERIOD), Motion::NonPeriodic);
        let two: Vec<(f64, f64)> = (0..6).map(|k| ((k % 2) as f64, 0.0)).collect();
        assert_eq!(classify(&two, 1.0, RETURN_TOLERANCE, MAX_PERIOD), Motion::Periodic(2));
    }

    #[test]
    fn the_angle_unwraps_across_turns_in_both_directions() {
        let fs = 3200.0;
        for f in [75.0, -75.0] {
            let wrapped = angle(3200, fs, f, 0.2);
            let u = unwrap_angle(&wrapped);
            for (k, v) in u.iter().enumerate() {
                assert!((v - (0.2 + TAU * f * k as f64 / fs)).abs() < 1e-9, "{k}: {v}");
            }
        }
    }

    /// A run-up from 1000 to 10000 rpm in 10 s: the amplitudes of ½X, 1X
    /// and 2X, each changing with speed, are read in 16-revolution angle
    /// windows to 0.2 % though the frequency sweeps through each window.
    #[test]
    fn order_tracking_reads_the_orders_of_a_run_up() {
        let fs = 3200.0;
        let n = (10.0 * fs) as usize;
        let (f0, rate) = (1000.0 / 60.0, 900.0 / 60.0); // Hz, Hz/s
        let phase = |t: f64| TAU * (f0 * t + 0.5 * rate * t * t);
        let amp = |order: f64, t: f64| (1.0 + order) * 1e-5 * (1.0 + 0.05 * t);
        let mut angle = Vec::with_capacity(n);
        let mut x = Vec::with_capacity(n);
        for k in 0..n {
            let t = k as f64 / fs;
            let p = phase(t);
            angle.push(p.rem_euclid(TAU));
            x.push(
                3e-4 + amp(0.5, t) * (0.5 * p + 0.3).cos()
                    + amp(1.0, t) * (p + 1.1).sin()
                    + amp(2.0, t) * (2.0 * p).cos(),
            );
        }
        let u = unwrap_angle(&angle);
        let half = 8.0 * TAU;
        for centre_t in [1.0, 4.0, 9.0] {
            // The angle at that time, and the time back from the angle.
            let c = phase(centre_t);
            for order in [0.5, 1.0, 2.0] {
                let a = order_in_angle_window(&u, &x, order, c, half).unwrap();
                let want = amp(order, centre_t);
                assert!((a - want).abs() < 2e-3 * want, "{order}X at {centre_t} s: {a} vs {want}");
            }
        }
        // No order between: ¾X reads nothing.
        let a = order_in_angle_window(&u, &x, 0.75, phase(4.0), half).unwrap();
        assert!(a < 1e-3 * amp(1.0, 4.0), "{a}");
        // Outside the record: none.
        assert_eq!(order_in_angle_window(&u, &x, 1.0, u[10], half), None);
    }

    #[test]
    fn cubic_interpolation_is_exact_for_cubics() {
        let v: Vec<f64> = (0..6).map(|k| (k as f64).powi(3) - 2.0 * k as f64).collect();
        let at = |t: f64| t.powi(3) - 2.0 * t;
        assert!((interpolate(&v, 2, 0.3) - at(2.3)).abs() < 1e-12);
        assert!((interpolate(&v, 4, 0.5) - at(4.5)).abs() < 1e-12);
        assert!((interpolate(&v, 0, 0.5) - at(0.5)).abs() < 1e-12);
    }
}
