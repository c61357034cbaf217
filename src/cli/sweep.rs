//! `rotorbed sweep`: steady states over a speed grid — spectrum
//! waterfalls, the ½X, 1X and 2X peaks and the motion against speed, the
//! frequency bands (the form of the paper's Table 2) and the bifurcation
//! diagram.
//!
//! Each speed is simulated independently: from rest in its own static
//! equilibrium at that speed, at constant speed for the settling time, then
//! recorded. The speeds run in parallel on all cores (rayon).

use std::io::Write;
use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use super::monitor_plots::{self, View};
use super::monitoring::{self, Log, Names, Row};
use super::report::{
    check_band_threshold, column, order_chart, paper_places, print_bands, signals_of, write_bands, BandSignal,
};
use super::rotor_file::{self, Schedule};
use super::simulate::{
    check_sample_rate, check_settle, check_speed, faults_label, record_monitored, run_parameters, summarise_xy,
    Summary, Trace, LOCATIONS,
};
use super::CliError;
use crate::bands::{self, Detection, DEFAULT_THRESHOLD};
use crate::plot::{line_chart, waterfall, Chart, Series, Style};
use crate::signal::{amplitude_spectrum, Spectrum};

/// Default settling time at each speed, s.
pub const DEFAULT_SETTLE_S: f64 = 1.5;
/// Default recording time at each speed, s.
pub const DEFAULT_RECORD_S: f64 = 1.0;

/// Options of `rotorbed sweep`.
///
/// Every speed of the grid starts from rest in its own static equilibrium
/// at that speed, runs at constant speed for `--settle` seconds (not
/// recorded, so the start-up transient dies out) and is then recorded for
/// about `--record` seconds (rounded to a whole number of pairs of
/// revolutions, so that the ½X, 1X and 2X lines fall on spectrum bins).
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// First speed of the grid, rpm.
    #[arg(long, allow_negative_numbers = true)]
    pub from_rpm: f64,
    /// Last speed of the grid, rpm (included when the step reaches it).
    #[arg(long, allow_negative_numbers = true)]
    pub to_rpm: f64,
    /// Speed step of the grid, rpm (> 0; the grid runs down when
    /// --to-rpm < --from-rpm).
    #[arg(long, default_value_t = 250.0, allow_negative_numbers = true)]
    pub step_rpm: f64,
    /// Faults, model and parameter file.
    #[command(flatten)]
    pub run: super::RunOptions,
    /// Settling time at each speed before recording, s (>= 0).
    #[arg(long, default_value_t = DEFAULT_SETTLE_S, allow_negative_numbers = true)]
    pub settle: f64,
    /// Recording time at each speed, s (> 0): sets the spectrum resolution
    /// (1 s gives 1 Hz bins).
    #[arg(long, default_value_t = DEFAULT_RECORD_S, allow_negative_numbers = true)]
    pub record: f64,
    /// Sample rate of the recordings, Hz.
    #[arg(long, default_value_t = super::simulate::DEFAULT_SAMPLE_RATE_HZ, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// A frequency component counts as present when its spectral peak is at
    /// least this fraction of the 1X amplitude (0.02: −34 dB).
    #[arg(long, default_value_t = DEFAULT_THRESHOLD, allow_negative_numbers = true)]
    pub band_threshold: f64,
    /// The signal whose frequency bands are printed (`bands.csv` has all
    /// four): the right journal's vertical displacement (`journal-right-y`)
    /// by default, the paper's measuring point (node 25, y). Not with
    /// `--rotor`, which prints the bands of every probe's y.
    #[arg(long, value_enum)]
    pub bands_at: Option<BandSignal>,
    /// Output folder (created): `peaks.csv`, `bands.csv`, `components.csv`,
    /// `bifurcation.csv`, `bifurcation.png`, `disc2_peaks.png`,
    /// `journal_right_peaks.png`, and the waterfalls `disc2_x_waterfall.png`,
    /// `disc2_y_waterfall.png`, `journal_right_x_waterfall.png`,
    /// `journal_right_y_waterfall.png`; the monitor's `monitor.csv`,
    /// `bode.png`, `polar.png` and `centreline.png`. With `--rotor`: the same for every
    /// probe (`{probe}_peaks.png`, `{probe}_x_waterfall.png`, …), each
    /// probe's `{probe}_bifurcation.png`, and every probe in the CSV files.
    #[arg(long)]
    pub out: PathBuf,
    /// Rotor file (TOML, docs/rotor-file.md): sweep that rotor's reduced
    /// model, every probe measured. `--faults` switches its rubs and
    /// looseness; `--params` may set `gravity` and `solver.*` only.
    #[arg(long, value_name = "FILE.toml")]
    pub rotor: Option<PathBuf>,
    /// Revolutions in the monitor's window (even, 2 to 64): the monitor
    /// (docs/monitoring.md) is fed through each speed's record and its
    /// indicators over the record's last full window written, one row a
    /// speed, to `monitor.csv` and drawn in `bode.png`, `polar.png` and
    /// `centreline.png`. Each record (but at 0 rpm) must hold this many
    /// whole revolutions after its first, partial one.
    #[arg(long, default_value_t = monitoring::DEFAULT_REVOLUTIONS)]
    pub monitor_revolutions: usize,
}

/// The speeds of the grid, rpm.
pub fn grid(from: f64, to: f64, step: f64) -> Result<Vec<f64>, CliError> {
    check_speed(from, "--from-rpm")?;
    check_speed(to, "--to-rpm")?;
    if !(step.is_finite() && step > 0.0) {
        return Err(format!("--step-rpm must be a positive number of rpm, got {step}"));
    }
    let count = ((to - from).abs() / step + 1e-9).floor() as usize + 1;
    if count > 10_000 {
        return Err(format!("the grid {from} to {to} rpm by {step} rpm has {count} speeds; at most 10000"));
    }
    let sign = if to >= from { 1.0 } else { -1.0 };
    Ok((0..count).map(|i| from + sign * step * i as f64).collect())
}

/// Samples of a record of about `record_s` at `speed_rpm`: a whole number
/// of pairs of revolutions (at least one), so ½X falls on a bin.
pub fn record_samples(record_s: f64, speed_rpm: f64, sample_rate_hz: f64) -> usize {
    let f1 = speed_rpm.abs() / 60.0;
    let seconds = if f1 > 0.0 {
        let pairs = (record_s * f1 / 2.0).round().max(1.0);
        pairs * 2.0 / f1
    } else {
        record_s
    };
    ((seconds * sample_rate_hz).round() as usize).max(4)
}

/// One speed of the sweep.
#[derive(Clone, Debug)]
pub struct Point {
    /// Speed, rpm.
    pub speed_rpm: f64,
    /// Per place: the order peaks and period count.
    pub summaries: Vec<Summary>,
    /// Per place: amplitude spectra of x and y, on the common frequency
    /// grid of the waterfall, m.
    pub spectra: Vec<[Vec<f64>; 2]>,
    /// The frequency components of each signal: each place's x then y.
    pub detections: Vec<Detection>,
    /// Per place: its once-per-revolution samples `(x, y)`, m.
    pub poincare: Vec<Vec<(f64, f64)>>,
    /// Per rub: the fraction of the samples in contact and the largest
    /// normal force, N.
    pub rubs: Vec<(f64, f64)>,
    /// The monitor's indicators over the record's last full window (none
    /// at 0 rpm).
    pub monitor: Option<Monitored>,
}

/// The monitor's reading of one speed's record.
#[derive(Clone, Debug)]
pub struct Monitored {
    /// The indicators of the record's last full window.
    pub row: Row,
    /// The monitor's channels' names.
    pub names: Names,
    /// Each film journal's radial clearance, m.
    pub clearances: Vec<f64>,
}

/// The record's last full window of `log` (of the monitor whose channels
/// are `names`); none when the record completed none (a speed whose
/// window does not fit its record: [`window_at`]).
fn last_window(log: Log, names: Names) -> Option<Monitored> {
    let row = log.full().last()?.clone();
    Some(Monitored { row, names, clearances: log.clearances.clone() })
}

/// The monitor window at `rpm` for a record of about `record_s` s: the
/// asked `window`, or at a speed whose record holds fewer revolutions
/// after its first, partial one the largest even window that fits (said on
/// stderr); none at 0 rpm or when not even 2 revolutions fit.
pub fn window_at(rpm: f64, record_s: f64, rate: f64, window: usize) -> Option<usize> {
    if rpm == 0.0 {
        return None;
    }
    let revolutions = record_samples(record_s, rpm, rate) as f64 / rate * rpm.abs() / 60.0;
    let fits = ((revolutions - 1.0 - 1e-6).floor().max(0.0) as usize) / 2 * 2;
    let w = window.min(fits);
    if w < window {
        if w >= 2 {
            eprintln!(
                "at {rpm} rpm the record holds {revolutions:.1} revolutions: a monitor window of {w}, not {window}"
            );
        } else {
            eprintln!(
                "at {rpm} rpm the record holds {revolutions:.1} revolutions: no monitor window (lengthen --record)"
            );
        }
    }
    (w >= 2).then_some(w)
}

/// Resamples a spectrum (bins `df` apart) onto `grid` by taking, for each
/// grid cell, the largest bin inside it (peaks are not lost).
fn regrid(freqs: &[f64], amps: &[f64], grid: &[f64]) -> Vec<f64> {
    let half = if grid.len() > 1 { 0.5 * (grid[1] - grid[0]) } else { 0.5 };
    grid.iter()
        .map(|&g| {
            let mut best: f64 = 0.0;
            let mut any = false;
            for (f, a) in freqs.iter().zip(amps) {
                if (*f - g).abs() <= half {
                    best = best.max(*a);
                    any = true;
                }
            }
            if any {
                best
            } else {
                // Nearest bin.
                freqs
                    .iter()
                    .zip(amps)
                    .min_by(|x, y| (x.0 - g).abs().total_cmp(&(y.0 - g).abs()))
                    .map(|p| *p.1)
                    .unwrap_or(0.0)
            }
        })
        .collect()
}

/// One speed's recording as the sweep reads it.
pub struct Measured {
    /// Simulation time of each sample, s.
    pub time: Vec<f64>,
    /// Rotor angle at each sample, rad.
    pub angle: Vec<f64>,
    /// Each place's x and y at each sample, m.
    pub xy: Vec<[Vec<f64>; 2]>,
    /// Each rub's fraction of the samples in contact and largest normal
    /// force, N.
    pub rubs: Vec<(f64, f64)>,
    /// The monitor's reading of the record.
    pub monitor: Option<Monitored>,
}

/// What a sweep writes and prints besides what every sweep does.
struct Report {
    /// The places measured (file stem, name for people).
    places: Vec<(String, String)>,
    /// The rubs' names, for their columns of `peaks.csv`.
    rubs: Vec<String>,
    /// The places of `bifurcation.csv`, each with the file of its diagram.
    bifurcation: Vec<(usize, String)>,
    /// The signals whose band tables are printed.
    printed: Vec<usize>,
    /// The run, for titles.
    label: String,
}

/// Runs `rotorbed sweep`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let speeds = grid(args.from_rpm, args.to_rpm, args.step_rpm)?;
    check_settle(args.settle)?;
    if !(args.record.is_finite() && args.record > 0.0) {
        return Err(format!("--record must be a positive number of seconds, got {}", args.record));
    }
    check_sample_rate(args.sample_rate)?;
    check_band_threshold(args.band_threshold)?;
    let (settle, rec_s, rate, window) = (args.settle, args.record, args.sample_rate, args.monitor_revolutions);
    if let Some(path) = &args.rotor {
        if args.bands_at.is_some() {
            return Err("--bands-at names a signal of the built-in paper rotor; with --rotor the bands of every probe's y are printed".into());
        }
        monitoring::check_revolutions(window)?;
        // The file read and reduced once, before any work.
        let run = rotor_file::load(&args.run, path)?;
        std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
        let places = run.places();
        let report = Report {
            bifurcation: places
                .iter()
                .enumerate()
                .map(|(i, (stem, _))| (i, format!("{stem}_bifurcation.png")))
                .collect(),
            printed: (0..places.len()).map(|l| 2 * l + 1).collect(),
            label: format!("rotor {}", run.name),
            rubs: run.rubs.clone(),
            places,
        };
        let measure = |rpm: f64| -> Result<Measured, CliError> {
            let mut sim = run.simulator(rpm)?;
            let dt = 1.0 / rate;
            let settle = (settle * rate).round() as usize;
            let samples = record_samples(rec_s, rpm, rate);
            let at = |e: CliError| format!("at {rpm} rpm: {e}");
            // The monitor starts after the settling: its samples are the record's.
            let settling = Schedule { dt, settle, settle_rpm: rpm, samples: 0, t0: 0.0, speed_rpm: |_| rpm };
            rotor_file::record(&mut sim, &settling).map_err(at)?;
            let this = window_at(rpm, rec_s, rate, window);
            let mut monitor = Box::new(sim.monitor(this.unwrap_or(2))?);
            let mut log = Log::new(&monitor);
            let names = run.monitor_names().for_monitor(&monitor);
            let schedule =
                Schedule { dt, settle: 0, settle_rpm: rpm, samples, t0: settle as f64 * dt, speed_rpm: |_| rpm };
            let rec = rotor_file::record_monitored(&mut sim, &schedule, Some((&mut monitor, &mut log))).map_err(at)?;
            let rubs = rec
                .rub_contact
                .iter()
                .zip(&rec.rub_force)
                .map(|(c, f)| {
                    let touching = c.iter().filter(|&&t| t).count() as f64 / c.len().max(1) as f64;
                    (touching, f.iter().fold(0.0_f64, |a, &b| a.max(b)))
                })
                .collect();
            let monitor = this.and_then(|_| last_window(log, names));
            Ok(Measured { time: rec.time, angle: rec.angle, xy: rec.probes, rubs, monitor })
        };
        return sweep(args, &speeds, &report, measure);
    }
    // Parameters checked once up front, so a bad file fails before any work.
    let base = run_parameters(args.run.params.as_deref(), args.run.faults, speeds[0])?;
    monitoring::check_revolutions(window)?;
    std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let signal = args.bands_at.unwrap_or(BandSignal::JournalRightY);
    let report = Report {
        places: paper_places(),
        // The paper rotor's rub is in `simulate`'s and `runup`'s CSV.
        rubs: Vec::new(),
        // Disc 2's.
        bifurcation: vec![(0, "bifurcation.png".into())],
        printed: vec![signal.position()],
        label: format!("{}, {} model", faults_label(&base), args.run.model.name()),
    };
    let kind = args.run.model;
    let measure = |rpm: f64| -> Result<Measured, CliError> {
        let mut p = base;
        p.initial_speed = rpm * rotorbed_core::params::RPM;
        let samples = record_samples(rec_s, rpm, rate);
        let this = window_at(rpm, rec_s, rate, window);
        let (rec, monitored) = record_monitored(kind, p, rpm, settle, samples, rate, this)?;
        let monitor = monitored.and_then(|(log, names)| last_window(log, names));
        let xy = LOCATIONS.iter().map(|l| [rec.column(l.x), rec.column(l.y)]).collect();
        Ok(Measured { angle: rec.column(|o| o.rotor_angle), time: rec.time, xy, rubs: Vec::new(), monitor })
    };
    sweep(args, &speeds, &report, measure)
}

/// The sweep of `speeds`, each measured by `measure`, and its report.
fn sweep(
    args: &Args,
    speeds: &[f64],
    report: &Report,
    measure: impl Fn(f64) -> Result<Measured, CliError> + Sync,
) -> Result<(), CliError> {
    let places = &report.places;
    let signals = signals_of(places);
    // The waterfall's common frequency grid: 1 Hz (or the record's
    // resolution) up to 2.5× the top running frequency, below Nyquist.
    let top_hz = speeds.iter().fold(0.0f64, |m, s| m.max(s.abs() / 60.0));
    let df = (1.0 / args.record).max(0.25);
    let f_top = (2.5 * top_hz).max(10.0).min(0.5 * args.sample_rate);
    let f_grid: Vec<f64> = (0..=(f_top / df).floor() as usize).map(|k| k as f64 * df).collect();

    let bar = ProgressBar::new(speeds.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} sweep [{bar:40}] {pos}/{len} speeds, {elapsed_precise} elapsed, ETA {eta}",
        )
        .map_err(|e| e.to_string())?
        .progress_chars("=> "),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .stack_size(256 << 20)
        .build()
        .map_err(|e| format!("cannot start the worker threads: {e}"))?;
    let started = std::time::Instant::now();
    let (rate, threshold) = (args.sample_rate, args.band_threshold);
    let results: Result<Vec<Point>, CliError> = pool.install(|| {
        speeds
            .par_iter()
            .map(|&rpm| {
                let m = measure(rpm)?;
                let trace = Trace { time: &m.time, angle: &m.angle, speed_rpm: rpm, sample_rate_hz: rate };
                let mut point = Point {
                    speed_rpm: rpm,
                    summaries: Vec::new(),
                    spectra: Vec::new(),
                    detections: Vec::new(),
                    poincare: Vec::new(),
                    rubs: m.rubs.clone(),
                    monitor: m.monitor.clone(),
                };
                for [x, y] in &m.xy {
                    let (summary, pts) = summarise_xy(&trace, x, y);
                    point.summaries.push(summary);
                    point.poincare.push(pts);
                    // Bin 0 holds the mean (the static position): not a vibration.
                    let spectrum = |v: &[f64]| -> Spectrum {
                        let mut s = amplitude_spectrum(v, rate);
                        s.amplitudes[0] = 0.0;
                        s
                    };
                    let (sx, sy) = (spectrum(x), spectrum(y));
                    point.detections.push(bands::detect(&sx, rpm, threshold));
                    point.detections.push(bands::detect(&sy, rpm, threshold));
                    point.spectra.push([
                        regrid(&sx.freqs_hz, &sx.amplitudes, &f_grid),
                        regrid(&sy.freqs_hz, &sy.amplitudes, &f_grid),
                    ]);
                }
                bar.inc(1);
                Ok(point)
            })
            .collect()
    });
    bar.finish_and_clear();
    let points = results?;
    let wall = started.elapsed().as_secs_f64();

    // CSV of the peaks.
    let csv = args.out.join("peaks.csv");
    let io = |e: std::io::Error| format!("cannot write {}: {e}", csv.display());
    let mut out = std::io::BufWriter::new(std::fs::File::create(&csv).map_err(io)?);
    let mut header = vec!["speed_rpm".to_string()];
    for (stem, _) in places {
        for axis in ["x", "y"] {
            for order in ["half_x", "1x", "2x"] {
                header.push(format!("{stem}_{axis}_{order}_m"));
            }
        }
        header.push(format!("{stem}_period_count"));
        header.push(format!("{stem}_revolutions"));
        header.push(format!("{stem}_period"));
    }
    for rub in &report.rubs {
        header.extend([format!("{rub}_contact_fraction"), format!("{rub}_peak_normal_force_N")]);
    }
    writeln!(out, "{}", header.join(",")).map_err(io)?;
    for p in &points {
        let mut row = vec![format!("{}", p.speed_rpm)];
        for s in &p.summaries {
            for v in s.peaks_x.iter().chain(&s.peaks_y) {
                row.push(format!("{v:e}"));
            }
            row.push(s.period.to_string());
            row.push(s.revolutions.to_string());
            row.push(s.motion.period().to_string());
        }
        for (touching, peak) in &p.rubs {
            row.extend([format!("{touching}"), format!("{peak:e}")]);
        }
        writeln!(out, "{}", row.join(",")).map_err(io)?;
    }
    out.flush().map_err(io)?;
    let names: Vec<String> = signals.iter().map(|s| s.0.clone()).collect();
    let detections: Vec<Vec<Detection>> = points.iter().map(|p| p.detections.clone()).collect();
    write_bands(&args.out, &names, &detections)?;
    write_bifurcation(&args.out, places, &report.bifurcation, &points)?;

    let label = &report.label;
    for (li, (stem, name)) in places.iter().enumerate() {
        for (ai, axis) in ["x", "y"].iter().enumerate() {
            let amps: Vec<Vec<f64>> = points.iter().map(|p| p.spectra[li][ai].clone()).collect();
            let direction = if ai == 0 { "horizontal x" } else { "vertical y" };
            waterfall(
                &args.out.join(format!("{stem}_{axis}_waterfall.png")),
                &format!("Spectrum waterfall, {name} {direction}, {label}"),
                speeds,
                &f_grid,
                &amps,
            )?;
        }
        let rows: Vec<(f64, [f64; 3], [f64; 3])> =
            points.iter().map(|p| (p.speed_rpm, p.summaries[li].peaks_x, p.summaries[li].peaks_y)).collect();
        order_chart(
            &args.out.join(format!("{stem}_peaks.png")),
            &format!("½X, 1X and 2X peak amplitudes, {name}, {label}"),
            &rows,
        )?;
    }
    for (place, file) in &report.bifurcation {
        bifurcation_chart(&args.out.join(file), &places[*place].1, label, &points, *place)?;
    }
    let monitored = monitor_view(&args.out, args.monitor_revolutions, label, &points)?;
    say!(
        "swept {} speeds ({} to {} rpm) in {wall:.1} s of wall time on {} threads: settle {} s, record ~{} s each at {} Hz",
        speeds.len(),
        speeds[0],
        speeds[speeds.len() - 1],
        pool.current_num_threads(),
        args.settle,
        args.record,
        args.sample_rate
    );
    say!("{:>8} {:>12} {:>12} {:>12} {:>9}  motion", "rpm", "1/2X y um", "1X y um", "2X y um", "points");
    for p in &points {
        let s = &p.summaries[0];
        say!(
            "{:>8} {:>12.3} {:>12.3} {:>12.3} {:>9}  {}",
            p.speed_rpm,
            s.peaks_y[0] * 1e6,
            s.peaks_y[1] * 1e6,
            s.peaks_y[2] * 1e6,
            format!("{}/{}", s.period, s.revolutions),
            s.motion.label()
        );
    }
    say!("({}; points = distinct Poincaré points / revolutions recorded; motion: docs/cli.md)", places[0].1);
    for &s in &report.printed {
        let grid = format!("{} rpm grid", args.step_rpm);
        print_bands(&signals[s].1, args.band_threshold, &grid, &column(&detections, s));
    }
    say!(
        "monitor: {monitored} speeds' last full window of {} revolutions to monitor.csv; bode.png, polar.png, centreline.png",
        args.monitor_revolutions
    );
    say!(
        "\nwrote {}, bands.csv, components.csv, bifurcation.csv, monitor.csv and the pictures to {}",
        csv.display(),
        args.out.display()
    );
    Ok(())
}

/// `monitor.csv` (one row a speed, in the grid's order), and `bode.png`,
/// `polar.png` and `centreline.png` from those rows in rising speed; the
/// number of rows.
fn monitor_view(dir: &std::path::Path, window: usize, label: &str, points: &[Point]) -> Result<usize, CliError> {
    let read: Vec<&Monitored> = points.iter().filter_map(|p| p.monitor.as_ref()).collect();
    let Some(first) = read.first() else {
        return Err("no speed of the grid but 0 rpm: the monitor has nothing to show".into());
    };
    let rows: Vec<Row> = read.iter().map(|m| m.row.clone()).collect();
    monitoring::write_csv(dir, &first.names, &rows)?;
    let mut by_speed: Vec<&Row> = rows.iter().collect();
    by_speed.sort_by(|a, b| a.indicators.speed.total_cmp(&b.indicators.speed));
    let view = View { label, names: &first.names, window, clearances: &first.clearances };
    monitor_plots::draw_monitor(dir, &view, &by_speed)?;
    Ok(rows.len())
}

/// The bifurcation diagram of place `place` (`name` for people): its
/// once-per-revolution vertical displacement against speed (one dot a
/// revolution: one dot a speed is a period-1 motion, n dots period n, a
/// smear no period).
fn bifurcation_chart(
    path: &std::path::Path,
    name: &str,
    label: &str,
    points: &[Point],
    place: usize,
) -> Result<(), CliError> {
    let dots: Vec<(f64, f64)> =
        points.iter().flat_map(|p| p.poincare[place].iter().map(move |&(_, y)| (p.speed_rpm, y * 1e6))).collect();
    line_chart(
        path,
        &Chart {
            title: &format!("Bifurcation diagram, {name}, {label}"),
            x_label: "rotor speed (rpm)",
            y_label: &format!("{name} y once per revolution (µm)"),
            series: vec![Series::new("", dots, Style::Dots)],
            x_range: None,
            y_range: None,
            equal_aspect: false,
        },
    )
}

/// `bifurcation.csv`: every once-per-revolution sample of the places of
/// `charts`, one row a revolution (the samples fall at the same rotor
/// angle, so every place has one a revolution).
fn write_bifurcation(
    dir: &std::path::Path,
    places: &[(String, String)],
    charts: &[(usize, String)],
    points: &[Point],
) -> Result<(), CliError> {
    let path = dir.join("bifurcation.csv");
    let io = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
    let mut out = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io)?);
    let mut header = vec!["speed_rpm".to_string()];
    for (place, _) in charts {
        let stem = &places[*place].0;
        header.extend([format!("{stem}_x_m"), format!("{stem}_y_m")]);
    }
    writeln!(out, "{}", header.join(",")).map_err(io)?;
    for p in points {
        let revolutions = charts.iter().map(|(place, _)| p.poincare[*place].len()).min().unwrap_or(0);
        for k in 0..revolutions {
            let mut row = format!("{}", p.speed_rpm);
            for (place, _) in charts {
                let (x, y) = p.poincare[*place][k];
                row.push_str(&format!(",{x:e},{y:e}"));
            }
            writeln!(out, "{row}").map_err(io)?;
        }
    }
    out.flush().map_err(io)
}
