//! A measured record against the model: the file read (time, speed, the
//! compared channels, the angle if it has one), the model run through the
//! same speeds at the same sample times, and both read as order tracks —
//! each order's vector in windows of whole revolutions, half a window
//! apart — whose differences are the record's residuals.

use std::f64::consts::PI;

use nalgebra::Complex;

use super::super::CliError;
use super::observations::{Quantity, Record};
use super::subject::{Drive, Model, Trace};
use crate::signal::{amplitude_spectrum, order_vector_in_angle_window, unwrap_angle};

/// A measured record, read.
#[derive(Clone, Debug)]
pub struct Measured {
    /// What the observations file says of it.
    pub record: Record,
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Speeds, rpm.
    pub speed_rpm: Vec<f64>,
    /// The unwrapped rotor angle, rad: the file's, or the speed integrated
    /// by the trapezoid from 0 at the first sample.
    pub angle: Vec<f64>,
    /// Each compared channel's samples, in the order of `record.channels`.
    pub signals: Vec<Vec<f64>>,
    /// Each channel's tracks (one per order), from the measured signals.
    pub tracks: Vec<Vec<Track>>,
    /// Each channel's amplitude spectrum, bins 1 to the top (a spectrum
    /// comparison), m.
    pub spectra: Vec<Vec<f64>>,
}

/// One order's track of one channel: the vector at each window centre.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// The order.
    pub order: f64,
    /// The speed at each window's centre, rpm.
    pub speed_rpm: Vec<f64>,
    /// The vector at each window: amplitude (zero to peak) and phase lag.
    pub vectors: Vec<Complex<f64>>,
}

/// Reads the CSV of `record`: a header row of column names, then rows of
/// numbers.
pub fn read(record: &Record) -> Result<Measured, CliError> {
    let file = record.file.display().to_string();
    let text = std::fs::read_to_string(&record.file).map_err(|e| format!("record {file}: cannot be read: {e}"))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> =
        lines.next().ok_or_else(|| format!("record {file}: empty"))?.split(',').map(str::trim).collect();
    let column = |name: &str, what: &str| -> Result<usize, CliError> {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("record {file}: no column `{name}` ({what}); the header has {}", header.join(", ")))
    };
    let t_col = column(&record.time_column, "time_column")?;
    let s_col = column(&record.speed_column, "speed_column")?;
    let a_col = record.angle_column.as_deref().map(|a| column(a, "angle_column")).transpose()?;
    let cols: Vec<usize> = record.columns.iter().map(|c| column(c, "columns")).collect::<Result<_, _>>()?;
    let mut time = Vec::new();
    let mut speed_rpm = Vec::new();
    let mut angle = Vec::new();
    let mut signals = vec![Vec::new(); cols.len()];
    for (row, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let cell = |c: usize| -> Result<f64, CliError> {
            let text =
                cells.get(c).ok_or_else(|| format!("record {file}: row {} has no column {}", row + 2, header[c]))?;
            text.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                format!("record {file}: row {}, column {}: `{text}` is not a finite number", row + 2, header[c])
            })
        };
        let t = cell(t_col)?;
        if time.last().is_some_and(|&last| t <= last) {
            return Err(format!("record {file}: row {}: the time {t} does not increase", row + 2));
        }
        time.push(t);
        speed_rpm.push(cell(s_col)?);
        if let Some(a) = a_col {
            angle.push(cell(a)?);
        }
        for (s, &c) in signals.iter_mut().zip(&cols) {
            s.push(cell(c)?);
        }
    }
    if time.len() < 3 {
        return Err(format!("record {file}: {} rows; a record needs at least three", time.len()));
    }
    let angle = if a_col.is_some() { unwrap_angle(&angle) } else { integrated_angle(&time, &speed_rpm) };
    let mut m =
        Measured { record: record.clone(), time, speed_rpm, angle, signals, tracks: Vec::new(), spectra: Vec::new() };
    if record.quantity == Quantity::Spectrum {
        m.spectra = m.signals.iter().map(|s| spectrum_of(&m, s)).collect();
        if m.spectra.iter().all(Vec::is_empty) {
            return Err(format!("record {file}: after start_s = {} s it holds no spectrum", record.start_s));
        }
        return Ok(m);
    }
    m.tracks = m.signals.iter().map(|s| tracks_of(&m, s)).collect();
    if m.tracks.iter().flatten().all(|t| t.vectors.is_empty()) {
        return Err(format!(
            "record {file}: after start_s = {} s it holds no window of {} revolutions",
            record.start_s, record.window_revolutions
        ));
    }
    Ok(m)
}

/// The angle turned from the first sample, rad: the speed (rpm)
/// integrated by the trapezoid.
pub fn integrated_angle(time: &[f64], speed_rpm: &[f64]) -> Vec<f64> {
    let mut angle = Vec::with_capacity(time.len());
    let mut a = 0.0;
    for k in 0..time.len() {
        if k > 0 {
            a += 0.5 * (speed_rpm[k] + speed_rpm[k - 1]) * PI / 30.0 * (time[k] - time[k - 1]);
        }
        angle.push(a);
    }
    angle
}

/// The tracks of `signal` over the measured record's angle: windows of
/// the record's revolutions, centres half a window apart, from the first
/// window wholly after `start_s`.
fn tracks_of(m: &Measured, signal: &[f64]) -> Vec<Track> {
    let r = &m.record;
    debug_assert_eq!(signal.len(), m.time.len());
    let start = m.time.partition_point(|&t| t < r.start_s);
    let u = &m.angle[start..];
    let s = &signal[start..];
    let half = PI * r.window_revolutions as f64;
    let mut centres = Vec::new();
    if let (Some(&first), Some(&last)) = (u.first(), u.last()) {
        // A hair inside the record, against the rounding of `c ± half`.
        let margin = 1e-9 * (last - first).abs();
        let mut c = first.min(last) + half + margin;
        while c + half + margin <= first.max(last) {
            centres.push(c);
            c += half;
        }
    }
    r.orders
        .iter()
        .map(|&order| {
            let mut track = Track { order, speed_rpm: Vec::new(), vectors: Vec::new() };
            for &c in &centres {
                if let Some((a, phase)) = order_vector_in_angle_window(u, s, order, c, half) {
                    let k = u.partition_point(|&x| x < c).min(u.len() - 1);
                    track.speed_rpm.push(m.speed_rpm[start + k]);
                    track.vectors.push(Complex::from_polar(a, -phase));
                }
            }
            track
        })
        .collect()
}

/// The amplitude spectrum of `signal` from `start_s` on, bins 1 (the mean
/// left out) to the record's `max_hz`: 3.5 × its top running frequency by
/// default.
fn spectrum_of(m: &Measured, signal: &[f64]) -> Vec<f64> {
    let start = m.time.partition_point(|&t| t < m.record.start_s);
    let n = m.time.len() - start;
    if n < 4 {
        return Vec::new();
    }
    let rate = (n - 1) as f64 / (m.time[m.time.len() - 1] - m.time[start]);
    let top = m.record.max_hz.unwrap_or_else(|| 3.5 * m.speed_rpm.iter().fold(0.0f64, |a, s| a.max(s.abs())) / 60.0);
    let s = amplitude_spectrum(&signal[start..], rate);
    s.freqs_hz.iter().zip(&s.amplitudes).skip(1).take_while(|(f, _)| **f <= top).map(|(_, a)| *a).collect()
}

/// The model's run through the record's speeds at its sample times.
pub fn simulate(model: &Model, m: &Measured) -> Result<Trace, CliError> {
    let r = &m.record;
    model
        .run(&Drive { settle_s: r.settle_s, times: &m.time, speeds: &m.speed_rpm, faults: r.faults })
        .map_err(|e| format!("record {}: {e}", r.label))
}

/// A compared point's standard uncertainty: the record's tolerance, or 1 %
/// of the largest of the measured `amplitudes` (never 0).
fn uncertainty(r: &Record, amplitudes: impl Iterator<Item = f64>) -> f64 {
    let sigma = r.tolerance.unwrap_or_else(|| 0.01 * amplitudes.fold(0.0, f64::max));
    if sigma > 0.0 {
        sigma
    } else {
        f64::MIN_POSITIVE
    }
}

/// The residuals of the model's run `trace` against the measured record:
/// for each channel, order and window, `(Z_model − Z_measured) / σ`
/// (both parts of the complex difference for a vector; the difference of
/// the amplitudes otherwise), with `σ` the record's tolerance (default 1 %
/// of the track's largest measured amplitude), all scaled by `√weight`:
/// each track point is one observation of standard uncertainty `σ`. The model's tracks are read in the measured
/// angle, so both are referred to the same keyphasor.
pub fn residuals(m: &Measured, trace: &Trace) -> Result<Vec<f64>, CliError> {
    let r = &m.record;
    let mut out = Vec::new();
    if r.quantity == Quantity::Spectrum {
        for (channel, measured) in r.channels.iter().zip(&m.spectra) {
            let modelled = spectrum_of(m, trace.channel(channel)?);
            let sigma = uncertainty(r, measured.iter().copied());
            out.extend(measured.iter().zip(&modelled).map(|(a, b)| (b - a) / sigma));
        }
    }
    for (channel, measured) in r.channels.iter().zip(&m.tracks) {
        let modelled = tracks_of(m, trace.channel(channel)?);
        for (meas, sim) in measured.iter().zip(&modelled) {
            let sigma = uncertainty(r, meas.vectors.iter().map(|z| z.norm()));
            for (zm, zs) in meas.vectors.iter().zip(&sim.vectors) {
                match r.quantity {
                    Quantity::Vector => {
                        let d = (zs - zm) / sigma;
                        out.extend([d.re, d.im]);
                    }
                    Quantity::Amplitude => out.push((zs.norm() - zm.norm()) / sigma),
                    Quantity::Spectrum => unreachable!("a spectrum has no tracks"),
                }
            }
        }
    }
    let scale = r.weight.sqrt();
    Ok(out.into_iter().map(|x| x * scale).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_angle_of_a_linear_ramp_is_its_exact_integral() {
        // 0 → 600 rpm in 1 s: θ(t) = 10π t² (the trapezoid is exact for a ramp).
        let time: Vec<f64> = (0..=100).map(|k| k as f64 / 100.0).collect();
        let speed: Vec<f64> = time.iter().map(|t| 600.0 * t).collect();
        let a = integrated_angle(&time, &speed);
        for (t, a) in time.iter().zip(&a) {
            assert!((a - 10.0 * PI * t * t).abs() < 1e-12, "{t}: {a}");
        }
    }
}
