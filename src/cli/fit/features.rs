//! The model's value of each scalar feature: from its linearised modes
//! (natural frequencies, critical speeds, the onset of instability) or
//! from steady runs (an order's amplitude, the motion's period, `fn1`, the
//! speed where a component appears or vanishes). The steady runs an
//! evaluation needs are made once each and shared by its features.

use std::f64::consts::PI;

use rayon::prelude::*;

use super::super::campbell::{critical_speeds, least_damped_forward};
use super::super::simulate::DEFAULT_SAMPLE_RATE_HZ;
use super::super::CliError;
use super::observations::{Component, Feature, FeatureKind, Steady, WhirlChoice};
use super::subject::{Drive, Model, Trace};
use crate::bands::{self, DEFAULT_THRESHOLD};
use crate::linear::{Whirl, WhirlingMode};
use crate::signal::{
    amplitude_spectrum, classify, orbit_size, order_vector_in_angle_window, poincare, unwrap_angle, Motion, MAX_PERIOD,
    RETURN_TOLERANCE,
};

/// The period given to a motion with none up to [`MAX_PERIOD`].
pub const NON_PERIODIC: f64 = (MAX_PERIOD + 1) as f64;

/// Samples a revolution, at the least, of a steady run.
const SAMPLES_PER_REVOLUTION: f64 = 64.0;

/// The steady runs the features need, each once.
pub fn steady_runs(features: &[Feature]) -> Vec<Steady> {
    let mut out: Vec<Steady> = Vec::new();
    let mut add = |s: Steady| {
        if !out.contains(&s) {
            out.push(s);
        }
    };
    for f in features {
        match &f.kind {
            FeatureKind::Amplitude { run, .. }
            | FeatureKind::Period { run, .. }
            | FeatureKind::NaturalPeak { run, .. } => add(*run),
            FeatureKind::ComponentSpeed { grid, run, .. } => {
                grid.iter().for_each(|&rpm| add(Steady { speed_rpm: rpm, ..*run }))
            }
            _ => {}
        }
    }
    out
}

/// A steady run of `model`: from the static equilibrium at the speed,
/// settled, then recorded at 3.2 kHz or 64 samples a revolution, whichever
/// is more.
pub fn steady_trace(model: &Model, s: &Steady) -> Result<Trace, CliError> {
    let rate = DEFAULT_SAMPLE_RATE_HZ.max(SAMPLES_PER_REVOLUTION * s.speed_rpm / 60.0);
    let n = (s.record_s * rate).round() as usize + 1;
    let times: Vec<f64> = (0..n).map(|k| s.settle_s + k as f64 / rate).collect();
    let speeds = vec![s.speed_rpm; n];
    model
        .run(&Drive { settle_s: s.settle_s, times: &times, speeds: &speeds, faults: s.faults })
        .map_err(|e| format!("steady run at {} rpm: {e}", s.speed_rpm))
}

/// The onset of instability (rpm) and the frequency there (Hz), if any.
type Onset = Option<(f64, f64)>;

/// What the features of one evaluation share, each made once: the steady
/// runs (in parallel) and the onsets of instability (a `stability_onset`
/// and an `onset_frequency` on one grid are one search).
pub struct Shared {
    runs: Vec<Steady>,
    traces: Vec<Result<Trace, CliError>>,
    onsets: Vec<((f64, f64), Result<Onset, CliError>)>,
}

impl Shared {
    /// What `features` of `model` share.
    pub fn of(model: &Model, features: &[Feature]) -> Self {
        let runs = steady_runs(features);
        let traces = runs.par_iter().map(|s| steady_trace(model, s)).collect();
        let mut grids: Vec<(f64, f64)> = Vec::new();
        for f in features {
            if let FeatureKind::StabilityOnset { max_rpm, step_rpm }
            | FeatureKind::OnsetFrequency { max_rpm, step_rpm } = f.kind
            {
                if !grids.contains(&(max_rpm, step_rpm)) {
                    grids.push((max_rpm, step_rpm));
                }
            }
        }
        let onsets = grids.into_iter().map(|g| (g, onset(model, g.0, g.1))).collect();
        Self { runs, traces, onsets }
    }

    fn trace(&self, s: &Steady) -> Result<&Trace, CliError> {
        let i = self.runs.iter().position(|r| r == s).expect("steady_runs lists every run");
        self.traces[i].as_ref().map_err(Clone::clone)
    }

    fn onset(&self, max_rpm: f64, step_rpm: f64) -> Result<Onset, CliError> {
        let (_, o) = self.onsets.iter().find(|(g, _)| *g == (max_rpm, step_rpm)).expect("Shared::of lists every grid");
        o.clone()
    }
}

/// The model's value of feature `f`, with what the evaluation's features
/// share.
pub fn value(model: &Model, f: &Feature, shared: &Shared) -> Result<f64, CliError> {
    let trace = |s: &Steady| shared.trace(s);
    match &f.kind {
        FeatureKind::NaturalFrequency { speed_rpm, mode, whirl } => {
            let modes = model.modes(*speed_rpm)?;
            let chosen: Vec<&WhirlingMode> = modes
                .iter()
                .filter(|m| match whirl {
                    WhirlChoice::Forward => m.whirl == Whirl::Forward,
                    WhirlChoice::Backward => m.whirl == Whirl::Backward,
                    WhirlChoice::Any => true,
                })
                .collect();
            chosen
                .get(*mode)
                .map(|m| m.frequency_hz)
                .ok_or_else(|| format!("the model has {} such modes at {speed_rpm} rpm, not mode {mode}", chosen.len()))
        }
        FeatureKind::CriticalSpeed { mode, max_rpm, step_rpm } => {
            let diagram = diagram(model, *max_rpm, *step_rpm)?;
            let found = critical_speeds(&diagram).into_iter().find(|c| c.mode == *mode);
            // None up to the top: the top itself, so that the objective still
            // points the search towards it.
            Ok(found.map_or(*max_rpm, |c| c.rpm))
        }
        FeatureKind::StabilityOnset { max_rpm, step_rpm } => {
            Ok(shared.onset(*max_rpm, *step_rpm)?.map_or(*max_rpm, |o| o.0))
        }
        FeatureKind::OnsetFrequency { max_rpm, step_rpm } => shared
            .onset(*max_rpm, *step_rpm)?
            .map(|o| o.1)
            .ok_or_else(|| format!("the linearised rotor is stable up to {max_rpm} rpm: no onset, no frequency")),
        FeatureKind::Amplitude { run, channel, order } => {
            let t = trace(run)?;
            order_amplitude(&t.angle, t.channel(channel)?, *order)
                .ok_or_else(|| format!("the steady run at {} rpm is shorter than two revolutions", run.speed_rpm))
        }
        FeatureKind::Period { run, place } => {
            let t = trace(run)?;
            let (x, y) = (t.channel(&format!("{place}_x_m"))?, t.channel(&format!("{place}_y_m"))?);
            let points = poincare(&t.angle, x, y);
            Ok(match classify(&points, orbit_size(x, y), RETURN_TOLERANCE, MAX_PERIOD) {
                Motion::Periodic(n) => n as f64,
                Motion::NonPeriodic => NON_PERIODIC,
            })
        }
        FeatureKind::NaturalPeak { run, channel } => {
            let t = trace(run)?;
            detection(t, channel, run.speed_rpm)?
                .natural_hz
                .ok_or_else(|| format!("no fn1 in {channel}'s spectrum at {} rpm", run.speed_rpm))
        }
        FeatureKind::ComponentSpeed { component, appears, channel, grid, run } => {
            let mut present = Vec::with_capacity(grid.len());
            for &rpm in grid {
                let t = trace(&Steady { speed_rpm: rpm, ..*run })?;
                let d = detection(t, channel, rpm)?;
                present.push(match component {
                    Component::HalfX => d.set().contains(&bands::Component::Order { k: 1, n: 2 }),
                    Component::Natural => d.set().contains(&bands::Component::Natural),
                });
            }
            Ok(band_edge(grid, &present, *appears))
        }
    }
}

/// Where a component's band begins (`appears`: midway between the last
/// grid speed without it before the first with it) or ends (midway between
/// the last with it and the next without). A component never present puts
/// its edge at the grid's top; one present from the first speed, at the
/// first (for `appears`), or one still present at the top, at the top.
pub fn band_edge(grid: &[f64], present: &[bool], appears: bool) -> f64 {
    let (first, last) = (grid[0], grid[grid.len() - 1]);
    if appears {
        match present.iter().position(|&p| p) {
            None => last,
            Some(0) => first,
            Some(i) => 0.5 * (grid[i - 1] + grid[i]),
        }
    } else {
        match present.iter().rposition(|&p| p) {
            None => last,
            Some(i) if i + 1 == grid.len() => last,
            Some(i) => 0.5 * (grid[i] + grid[i + 1]),
        }
    }
}

/// An order's amplitude (zero to peak) over the longest even number of
/// whole revolutions of a record, read in angle (Hann window).
pub fn order_amplitude(angle: &[f64], signal: &[f64], order: f64) -> Option<f64> {
    let u = unwrap_angle(angle);
    let (first, last) = (*u.first()?, *u.last()?);
    // A hair inside the record at both ends, against the rounding of
    // `centre ± half`.
    let margin = 1e-9 * (last - first).abs();
    let revolutions = ((last - first - 2.0 * margin) / (2.0 * PI)).floor() as u32 / 2 * 2;
    if revolutions < 2 {
        return None;
    }
    let half = PI * revolutions as f64;
    order_vector_in_angle_window(&u, signal, order, first + margin + half, half).map(|(a, _)| a)
}

/// The components of a channel's spectrum in a steady run.
fn detection(t: &Trace, channel: &str, rpm: f64) -> Result<bands::Detection, CliError> {
    let rate = (t.time.len() - 1) as f64 / (t.time[t.time.len() - 1] - t.time[0]);
    let mut s = amplitude_spectrum(t.channel(channel)?, rate);
    s.amplitudes[0] = 0.0;
    Ok(bands::detect(&s, rpm, DEFAULT_THRESHOLD))
}

/// The modes over the grid `step_rpm, 2 step_rpm, …, max_rpm`.
fn diagram(model: &Model, max_rpm: f64, step_rpm: f64) -> Result<Vec<(f64, Vec<WhirlingMode>)>, CliError> {
    let count = (max_rpm / step_rpm).round().max(1.0) as usize;
    (1..=count)
        .into_par_iter()
        .map(|i| {
            let rpm = i as f64 * step_rpm;
            model.modes(rpm).map(|m| (rpm, m))
        })
        .collect()
}

/// Bisections of the onset's bracket.
const ONSET_BISECTIONS: usize = 12;

/// The onset of instability (rpm) and the frequency (Hz) of the mode that
/// goes unstable: the first grid bracket where the least-damped forward
/// mode's damping ratio turns from positive to not, narrowed by bisection,
/// then the damping ratio's zero interpolated linearly within the final
/// bracket (so that the onset moves continuously with the parameters).
fn onset(model: &Model, max_rpm: f64, step_rpm: f64) -> Result<Onset, CliError> {
    let zeta = |rpm: f64| -> Result<Option<WhirlingMode>, CliError> { Ok(least_damped_forward(&model.modes(rpm)?)) };
    let grid: Vec<(f64, Option<WhirlingMode>)> =
        diagram(model, max_rpm, step_rpm)?.into_iter().map(|(r, m)| (r, least_damped_forward(&m))).collect();
    let Some(pair) = grid
        .windows(2)
        .find(|w| w[0].1.is_some_and(|m| m.damping_ratio > 0.0) && w[1].1.is_some_and(|m| m.damping_ratio <= 0.0))
    else {
        return Ok(None);
    };
    let (mut lo, mut hi) = ((pair[0].0, pair[0].1.expect("stable")), (pair[1].0, pair[1].1.expect("unstable")));
    for _ in 0..ONSET_BISECTIONS {
        let mid = 0.5 * (lo.0 + hi.0);
        match zeta(mid)? {
            Some(m) if m.damping_ratio <= 0.0 => hi = (mid, m),
            Some(m) => lo = (mid, m),
            None => return Err(format!("no forward mode at {mid} rpm")),
        }
    }
    let (z0, z1) = (lo.1.damping_ratio, hi.1.damping_ratio);
    let rpm = lo.0 + (hi.0 - lo.0) * z0 / (z0 - z1);
    Ok(Some((rpm, hi.1.frequency_hz)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_band_edge_lies_midway_between_the_grid_speeds_around_it() {
        let grid = [1000.0, 1100.0, 1200.0, 1300.0];
        assert_eq!(band_edge(&grid, &[false, false, true, true], true), 1150.0);
        assert_eq!(band_edge(&grid, &[false, true, true, false], false), 1250.0);
        assert_eq!(band_edge(&grid, &[true, true, false, false], true), 1000.0);
        assert_eq!(band_edge(&grid, &[false; 4], true), 1300.0);
        assert_eq!(band_edge(&grid, &[false, true, true, true], false), 1300.0);
    }

    #[test]
    fn an_orders_amplitude_is_read_in_whole_revolutions() {
        // 7.3 revolutions of 3 µm at 1X and 1 µm at ½X, 100 samples a revolution.
        let angle: Vec<f64> = (0..730).map(|k| k as f64 * 2.0 * PI / 100.0).collect();
        let x: Vec<f64> = angle.iter().map(|a| 3e-6 * (a - 0.4).cos() + 1e-6 * (0.5 * a).sin() + 2e-6).collect();
        let wrapped: Vec<f64> = angle.iter().map(|a| (a + PI).rem_euclid(2.0 * PI) - PI).collect();
        assert!((order_amplitude(&wrapped, &x, 1.0).unwrap() - 3e-6).abs() < 3e-9);
        assert!((order_amplitude(&wrapped, &x, 0.5).unwrap() - 1e-6).abs() < 3e-9);
        assert_eq!(order_amplitude(&wrapped[..150], &x[..150], 1.0), None);
    }
}
