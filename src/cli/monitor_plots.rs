//! The pictures a diagnostician reads a run-up by, from the monitor's log
//! ([`super::monitoring`]) and the recorded samples: the Bode plot, the
//! polar plot of 1X, the journals' centreline, the full-spectrum cascade
//! and orbits at chosen speeds (docs/monitoring.md reads each). A sweep
//! draws the first three from its rows, one a speed ([`draw_monitor`]).

use std::f64::consts::TAU;
use std::path::Path;

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

use super::monitoring::{rpm, Log, Names, Row};
use super::CliError;
use crate::plot::{full_waterfalls, panels, Chart, Note, Panel, Series, Style, WaterfallPanel};
use crate::signal::unwrap_angle;

/// The recorded samples of a run.
pub struct Samples<'a> {
    /// Time of each sample, s.
    pub time: &'a [f64],
    /// Speed at each sample, rpm.
    pub speed_rpm: &'a [f64],
    /// Rotor angle at each sample, rad (wrapped).
    pub angle: &'a [f64],
    /// Each probe's x and y at each sample, m.
    pub probes: &'a [[Vec<f64>; 2]],
    /// Sample rate, Hz.
    pub rate: f64,
}

/// What the pictures are drawn from.
pub struct Run<'a> {
    /// The run, for titles.
    pub label: &'a str,
    /// The monitor's channels' names.
    pub names: &'a Names,
    /// The monitor's log.
    pub log: &'a Log,
    /// The samples.
    pub samples: Samples<'a>,
}

/// What the monitor's pictures (Bode, polar, centreline) are drawn from
/// besides the rows: a run-up's log or a sweep's rows, one a speed.
pub struct View<'a> {
    /// The run, for titles.
    pub label: &'a str,
    /// The monitor's channels' names.
    pub names: &'a Names,
    /// The monitor's window, revolutions.
    pub window: usize,
    /// Each film journal's radial clearance, m.
    pub clearances: &'a [f64],
}

/// The axes' names for people, x then y.
const AXES: [&str; 2] = ["x (horizontal)", "y (vertical)"];

/// µm a metre.
const UM: f64 = 1e6;

/// A chart of the defaults but its title, labels and series.
fn chart<'a>(title: &'a str, x_label: &'a str, y_label: &'a str, series: Vec<Series>) -> Chart<'a> {
    Chart { title, x_label, y_label, series, x_range: None, y_range: None, equal_aspect: false }
}

/// Speed labels along a locus `points` (one a speed of `speeds`, rpm,
/// rising): at about `count` round speeds, each labelled with its round
/// value, those nearer than `gap` (the chart's units) to an earlier label
/// left out.
fn speed_notes(points: &[(f64, f64)], speeds: &[f64], count: usize, gap: f64, unit: &str) -> Vec<Note> {
    let (lo, hi) = speeds.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &s| (a.min(s), b.max(s)));
    let mut notes: Vec<Note> = Vec::new();
    if speeds.is_empty() || hi <= lo {
        return notes;
    }
    let step = nice((hi - lo) / count as f64);
    // (a speed a hair below a round one, a window's mean, counts as it)
    let slack = 1e-6 * step;
    let mut next = ((lo - slack) / step).ceil() * step;
    for (&p, &s) in points.iter().zip(speeds) {
        if s + slack >= next {
            let round = ((s + slack) / step).floor() * step;
            if notes.iter().all(|n| (n.at.0 - p.0).hypot(n.at.1 - p.1) >= gap) {
                notes.push(Note { at: p, text: format!("{round:.0}{unit}") });
            }
            next = round + step;
        }
    }
    notes
}

/// A round number (1, 2 or 5 times a power of ten) near `x` > 0.
fn nice(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

/// A circle of `radius` about `centre`.
fn circle(centre: (f64, f64), radius: f64) -> Vec<(f64, f64)> {
    (0..=120)
        .map(|k| k as f64 * TAU / 120.0)
        .map(|a| (centre.0 + radius * a.cos(), centre.1 + radius * a.sin()))
        .collect()
}

/// Draws every picture into `dir`.
pub fn draw(dir: &Path, run: &Run, orbit_rpm: &[f64], spectrum_len: usize) -> Result<(), CliError> {
    let rows: Vec<&Row> = run.log.full().collect();
    if rows.is_empty() {
        return Err(format!(
            "the run completed no full monitor window of {} revolutions: run longer or choose a smaller --monitor-revolutions",
            run.log.window
        ));
    }
    let view = View { label: run.label, names: run.names, window: run.log.window, clearances: &run.log.clearances };
    draw_monitor(dir, &view, &rows)?;
    full_spectrum(dir, run, spectrum_len)?;
    orbits(dir, run, &rows, orbit_rpm)
}

/// Draws `bode.png`, `polar.png` and `centreline.png` into `dir` from
/// `rows` (in speed order).
pub fn draw_monitor(dir: &Path, view: &View, rows: &[&Row]) -> Result<(), CliError> {
    bode(dir, view, rows)?;
    polar(dir, view, rows)?;
    centreline(dir, view, rows)
}

/// `bode.png`: each probe's ½X, 1X and 2X amplitude and 1X phase lag
/// against speed, x and y.
fn bode(dir: &Path, run: &View, rows: &[&Row]) -> Result<(), CliError> {
    let speed = |r: &Row| rpm(r.indicators.speed);
    let titles: Vec<[String; 2]> = run
        .names
        .probes
        .iter()
        .map(|(_, name)| [format!("{name}: amplitude"), format!("{name}: 1X phase lag")])
        .collect();
    let mut list = Vec::new();
    for (p, t) in titles.iter().enumerate() {
        let mut amplitude = Vec::new();
        for (k, order) in [(1, "1X"), (0, "½X"), (2, "2X")] {
            for (axis, axis_name) in AXES.iter().enumerate() {
                let points = rows
                    .iter()
                    .map(|r| (speed(r), r.indicators.probes[p].axes[axis].orders[k].amplitude * UM))
                    .collect();
                let style = if axis == 0 { Style::Dashed } else { Style::Line };
                amplitude.push(Series::new(format!("{order} {axis_name}"), points, style));
            }
        }
        let phase = AXES
            .iter()
            .enumerate()
            .map(|(axis, axis_name)| {
                let points = rows
                    .iter()
                    .map(|r| (speed(r), r.indicators.probes[p].axes[axis].orders[1].phase.to_degrees()))
                    .collect();
                Series::new(format!("1X {axis_name}"), points, Style::Dots)
            })
            .collect();
        list.push(Panel {
            chart: chart(&t[0], "rotor speed (rpm)", "amplitude (µm, zero to peak)", amplitude),
            notes: vec![],
        });
        list.push(Panel {
            chart: Chart {
                y_range: Some((0.0, 360.0)),
                ..chart(&t[1], "rotor speed (rpm)", "phase lag (degrees)", phase)
            },
            notes: vec![],
        });
    }
    let title = format!("Bode plot (monitor, {} revolutions a window), {}", run.window, run.label);
    panels(&dir.join("bode.png"), &title, 2, (900, 450), &list)
}

/// `polar.png`: each probe's 1X vector of x and y as a locus, phase lag
/// clockwise from the right, amplitude the radius, speeds marked.
fn polar(dir: &Path, run: &View, rows: &[&Row]) -> Result<(), CliError> {
    let speeds: Vec<f64> = rows.iter().map(|r| rpm(r.indicators.speed)).collect();
    let titles: Vec<String> = run.names.probes.iter().map(|(_, n)| format!("{n}: 1X")).collect();
    let mut list = Vec::new();
    for (p, title) in titles.iter().enumerate() {
        let locus = |axis: usize| -> Vec<(f64, f64)> {
            rows.iter()
                .map(|r| {
                    let v = r.indicators.probes[p].axes[axis].orders[1];
                    (v.amplitude * UM * v.phase.cos(), -v.amplitude * UM * v.phase.sin())
                })
                .collect()
        };
        let loci = [locus(0), locus(1)];
        let largest = loci.iter().flatten().fold(0.0f64, |m, (a, b)| m.max(a.hypot(*b)));
        let ring = nice(largest.max(1e-9) / 3.0);
        let rings = (largest / ring).ceil().max(1.0) as usize;
        let outer = ring * rings as f64;
        let mut series: Vec<Series> =
            (1..=rings).map(|k| Series::new("", circle((0.0, 0.0), ring * k as f64), Style::Grid)).collect();
        let mut notes: Vec<Note> = (1..=rings)
            .map(|k| Note {
                at: (ring * k as f64 * 0.71, ring * k as f64 * 0.71),
                text: format!("{} µm", ring * k as f64),
            })
            .collect();
        for (deg, at) in [(0, (1.02, 0.0)), (90, (0.0, -1.06)), (180, (-1.16, 0.0)), (270, (0.0, 1.02))] {
            let end = (outer * at.0, outer * at.1);
            series.push(Series::new("", vec![(0.0, 0.0), (end.0 / 1.02, end.1 / 1.02)], Style::Grid));
            notes.push(Note { at: end, text: format!("{deg}°") });
        }
        for (axis, l) in loci.iter().enumerate() {
            series.push(Series::new(format!("1X {}", AXES[axis]), l.clone(), Style::Line));
            notes.extend(speed_notes(l, &speeds, 10, 0.12 * outer, ""));
        }
        list.push(Panel {
            chart: Chart { equal_aspect: true, ..chart(title, "µm (phase lag 0°)", "µm (phase lag 270°)", series) },
            notes,
        });
    }
    let title = format!("Polar plot of 1X (lag clockwise, speeds in rpm), {}", run.label);
    panels(&dir.join("polar.png"), &title, 3, (620, 660), &list)
}

/// `centreline.png`: each film journal's mean position in its clearance
/// circle against speed.
fn centreline(dir: &Path, run: &View, rows: &[&Row]) -> Result<(), CliError> {
    let speeds: Vec<f64> = rows.iter().map(|r| rpm(r.indicators.speed)).collect();
    let titles: Vec<String> = run.names.journals.iter().map(|(_, n)| format!("{n}: journal centreline")).collect();
    let mut list = Vec::new();
    for (j, title) in titles.iter().enumerate() {
        let c = run.clearances[j] * UM;
        let path: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| {
                let e = r.indicators.journals[j].position;
                (e[0] * UM, e[1] * UM)
            })
            .collect();
        let notes = speed_notes(&path, &speeds, 10, 0.08 * c, " rpm");
        let series = vec![
            Series::new(format!("clearance circle, c = {c:.0} µm"), circle((0.0, 0.0), c), Style::Line),
            Series::new("mean journal position", path, Style::Points),
        ];
        list.push(Panel {
            chart: Chart { equal_aspect: true, ..chart(title, "x, horizontal (µm)", "y, vertical (µm)", series) },
            notes,
        });
    }
    if list.is_empty() {
        return crate::plot::message_picture(
            &dir.join("centreline.png"),
            "Journal centreline",
            "the rotor has no film bearing",
        );
    }
    let title = format!("Journal centrelines (the bearing's centre at 0), {}", run.label);
    panels(&dir.join("centreline.png"), &title, 2, (700, 740), &list)
}

/// The full spectrum of `x + i y` over windows of `len` samples, half
/// overlapping (Hann, each window's straight line removed): each window's
/// mean speed (rpm), the frequencies (Hz, ascending: negative backward)
/// and the circles' radii (m).
pub fn full_spectra(x: &[f64], y: &[f64], speed_rpm: &[f64], rate: f64, len: usize) -> FullSpectra {
    let n = x.len().min(y.len());
    let hop = (len / 2).max(1);
    let w: Vec<f64> = (0..len).map(|k| 0.5 - 0.5 * (TAU * k as f64 / len as f64).cos()).collect();
    let sum: f64 = w.iter().sum();
    let fft = FftPlanner::new().plan_fft_forward(len);
    let freqs: Vec<f64> = (0..len).map(|k| (k as f64 - (len / 2) as f64) * rate / len as f64).collect();
    let mut out = FullSpectra { speeds_rpm: vec![], freqs_hz: freqs, amplitudes_m: vec![] };
    let mut start = 0;
    while len >= 16 && start + len <= n {
        let (dx, dy) = (super::runup::detrend(&x[start..start + len]), super::runup::detrend(&y[start..start + len]));
        let mut buffer: Vec<Complex<f64>> = (0..len).map(|k| Complex::new(w[k] * dx[k], w[k] * dy[k])).collect();
        fft.process(&mut buffer);
        // Shifted so that frequency k − len/2 is at k.
        let mut row: Vec<f64> = (0..len).map(|k| buffer[(k + len - len / 2) % len].norm() / sum).collect();
        row[len / 2] = 0.0;
        out.amplitudes_m.push(row);
        out.speeds_rpm.push(speed_rpm[start..start + len].iter().sum::<f64>() / len as f64);
        start += hop;
    }
    out
}

/// Full spectra against speed ([`full_spectra`]).
pub struct FullSpectra {
    /// Each window's mean speed, rpm.
    pub speeds_rpm: Vec<f64>,
    /// Frequencies, Hz, ascending (negative: backward whirl).
    pub freqs_hz: Vec<f64>,
    /// Radius of each frequency's circle in each window, m.
    pub amplitudes_m: Vec<Vec<f64>>,
}

/// `full-spectrum.png`: each probe's full-spectrum cascade.
fn full_spectrum(dir: &Path, run: &Run, len: usize) -> Result<(), CliError> {
    let s = &run.samples;
    let spectra: Vec<FullSpectra> =
        s.probes.iter().map(|[x, y]| full_spectra(x, y, s.speed_rpm, s.rate, len)).collect();
    let path = dir.join("full-spectrum.png");
    if spectra.first().is_none_or(|f| f.speeds_rpm.is_empty()) {
        return crate::plot::message_picture(&path, "Full spectrum", "the run is shorter than one spectrum's window");
    }
    let list: Vec<WaterfallPanel> = spectra
        .iter()
        .zip(&run.names.probes)
        .map(|(f, (_, name))| WaterfallPanel {
            title: format!("{name}: full spectrum of x + iy (forward > 0 Hz, backward < 0 Hz)"),
            speeds_rpm: &f.speeds_rpm,
            freqs_hz: &f.freqs_hz,
            amplitudes_m: &f.amplitudes_m,
        })
        .collect();
    let title = format!("Full-spectrum cascade, {} s windows, {}", len as f64 / s.rate, run.label);
    full_waterfalls(&path, &title, &list)
}

/// The default orbit speeds: 30 %, 60 % and 90 % of the way from `from` to
/// `to` rpm, rounded to 10 rpm.
pub fn default_orbit_speeds(from: f64, to: f64) -> Vec<f64> {
    [0.3, 0.6, 0.9].iter().map(|f| ((from + f * (to - from)) / 10.0).round() * 10.0).collect()
}

/// Refuses orbit speeds outside the run's.
pub fn check_orbit_speeds(list: &[f64], from: f64, to: f64) -> Result<(), CliError> {
    let (lo, hi) = (from.min(to), from.max(to));
    if list.len() > 6 {
        return Err(format!("--orbit-rpm takes at most 6 speeds, got {}", list.len()));
    }
    for &s in list {
        if !(s.is_finite() && s >= lo && s <= hi) {
            return Err(format!("--orbit-rpm {s}: each speed must be within the run's, {lo} to {hi} rpm"));
        }
    }
    Ok(())
}

/// `orbits.png`: each probe's orbit (a row each) at each speed of
/// `orbit_rpm` (a column each): the samples of the monitor's window
/// nearest that speed, and the orbit filtered to 1X from its vectors,
/// each with its keyphasor marks.
fn orbits(dir: &Path, run: &Run, rows: &[&Row], orbit_rpm: &[f64]) -> Result<(), CliError> {
    let s = &run.samples;
    let u = unwrap_angle(s.angle);
    let window = run.log.window as f64;
    let mut titles = Vec::new();
    let mut charts = Vec::new();
    for (p, (_, name)) in run.names.probes.iter().enumerate() {
        for &want in orbit_rpm {
            let row = rows
                .iter()
                .min_by(|a, b| {
                    (rpm(a.indicators.speed) - want).abs().total_cmp(&(rpm(b.indicators.speed) - want).abs())
                })
                .expect("rows");
            // The window's samples: the last keyphasor at or before the row's
            // sample, back `window` revolutions.
            let k = s.time.partition_point(|&t| t < row.time_s - 1e-9).min(u.len() - 1);
            let end = TAU * (u[k] / TAU).floor();
            let start = end - TAU * window;
            let inside: Vec<usize> = (0..=k).filter(|&i| u[i] >= start && u[i] <= end).collect();
            let [x, y] = &s.probes[p];
            let raw: Vec<(f64, f64)> = inside.iter().map(|&i| (x[i] * UM, y[i] * UM)).collect();
            let marks: Vec<(f64, f64)> = inside
                .windows(2)
                .filter(|w| (u[w[0]] / TAU).floor() != (u[w[1]] / TAU).floor())
                .map(|w| {
                    let (a, b) = (w[0], w[1]);
                    let t = (TAU * (u[b] / TAU).floor() - u[a]) / (u[b] - u[a]);
                    ((x[a] + t * (x[b] - x[a])) * UM, (y[a] + t * (y[b] - y[a])) * UM)
                })
                .collect();
            let axes = &row.indicators.probes[p].axes;
            let at = |theta: f64| {
                let c = |a: usize| {
                    (axes[a].gap + axes[a].orders[1].amplitude * (theta - axes[a].orders[1].phase).cos()) * UM
                };
                (c(0), c(1))
            };
            let filtered: Vec<(f64, f64)> = (0..=120).map(|i| at(i as f64 * TAU / 120.0)).collect();
            titles.push(format!("{name}, {:.0} rpm", rpm(row.indicators.speed)));
            charts.push(vec![
                Series::new(format!("unfiltered, {window} rev"), raw, Style::Line),
                Series::new("filtered to 1X", filtered, Style::Dashed),
                Series::new("keyphasor (angle 0)", marks, Style::Points),
                Series::new("", vec![at(0.0)], Style::Points),
            ]);
        }
    }
    let list: Vec<Panel> = titles
        .iter()
        .zip(charts)
        .map(|(t, series)| Panel {
            chart: Chart { equal_aspect: true, ..chart(t, "x, horizontal (µm)", "y, vertical (µm)", series) },
            notes: vec![],
        })
        .collect();
    let title = format!("Orbits, unfiltered and 1X, keyphasor marked, {}", run.label);
    panels(&dir.join("orbits.png"), &title, orbit_rpm.len().max(1), (560, 600), &list)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_forward_circle_is_at_positive_frequency() {
        let (rate, f, r) = (1000.0, 50.0, 2e-6);
        let t: Vec<f64> = (0..1000).map(|k| k as f64 / rate).collect();
        let x: Vec<f64> = t.iter().map(|t| r * (TAU * f * t).cos()).collect();
        let y: Vec<f64> = t.iter().map(|t| r * (TAU * f * t).sin()).collect();
        let s = full_spectra(&x, &y, &vec![3000.0; 1000], rate, 200);
        let row = &s.amplitudes_m[0];
        let k = (0..row.len()).max_by(|&a, &b| row[a].total_cmp(&row[b])).unwrap();
        assert!((s.freqs_hz[k] - f).abs() < 1e-9, "{}", s.freqs_hz[k]);
        assert!((row[k] - r).abs() < 0.02 * r, "{} against {r}", row[k]);
    }

    #[test]
    fn orbit_speeds_outside_the_run_are_refused() {
        assert!(check_orbit_speeds(&[1000.0, 5000.0], 0.0, 10000.0).is_ok());
        let e = check_orbit_speeds(&[12000.0], 0.0, 10000.0).unwrap_err();
        assert!(e.contains("--orbit-rpm"), "{e}");
        assert!(check_orbit_speeds(&[f64::NAN], 0.0, 10000.0).is_err());
        assert_eq!(default_orbit_speeds(0.0, 10000.0), vec![3000.0, 6000.0, 9000.0]);
    }
}
