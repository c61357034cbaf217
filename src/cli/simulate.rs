//! `rotorbed simulate`: a time simulation at one speed, every output as
//! CSV, and the pictures rotor engineers read (time waveform, orbit,
//! amplitude spectrum, Poincaré map) at disc 2 and at the right journal.

use std::io::Write;
use std::path::{Path, PathBuf};

use rotorbed_core::params::{Parameters, RPM};
use rotorbed_core::Outputs;

use super::monitoring::{Log, Names};
use super::{load_parameters, with_big_stack, AnySimulator, CliError, Faults, ModelKind};
use crate::plot::{line_chart, message_picture, Chart, Series, Style};
use crate::signal::{
    amplitude_spectrum, classify, orbit_size, order_peaks, period_count, poincare, Motion, MAX_PERIOD,
    PERIOD_TOLERANCE, RETURN_TOLERANCE,
};

/// Default settling time before the recording, s.
pub const DEFAULT_SETTLE_S: f64 = 2.0;
/// Default sample rate, Hz (the paper's).
pub const DEFAULT_SAMPLE_RATE_HZ: f64 = 3200.0;

/// Options of `rotorbed simulate`.
///
/// The rotor starts at rest in its static equilibrium at the simulated
/// speed (`initial_speed` = that speed), runs at constant speed for the
/// settling time, then is recorded for the duration.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Rotor speed, rpm (constant through the run; negative turns the rotor
    /// the other way).
    #[arg(long, allow_negative_numbers = true)]
    pub speed_rpm: f64,
    /// Length of the recording after the settling time, s (> 0).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: f64,
    /// Faults, model and parameter file.
    #[command(flatten)]
    pub run: super::RunOptions,
    /// Sample rate of the CSV and the pictures, Hz.
    #[arg(long, default_value_t = DEFAULT_SAMPLE_RATE_HZ, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// Settling time simulated before the recording starts and not
    /// recorded, s (>= 0), so that the start-up transient has died out.
    #[arg(long, default_value_t = DEFAULT_SETTLE_S, allow_negative_numbers = true)]
    pub settle: f64,
    /// Output folder (created): `outputs.csv` and, for `disc2` and
    /// `journal_right` (with `--rotor`: for every probe of the file),
    /// `*_waveform.png`, `*_orbit.png`, `*_spectrum.png`, `*_poincare.png`.
    #[arg(long)]
    pub out: PathBuf,
    /// Rotor file (TOML, docs/rotor-file.md): run that rotor's reduced
    /// model, its outputs named from its probes and rubs. `--faults`
    /// switches its rubs and looseness; `--params` may set `gravity` and
    /// `solver.*` only.
    #[arg(long, value_name = "FILE.toml")]
    pub rotor: Option<PathBuf>,
}

/// A recording at constant speed.
#[derive(Clone, Debug, Default)]
pub struct Record {
    /// Speed, rpm.
    pub speed_rpm: f64,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Simulation time of each sample, s.
    pub time: Vec<f64>,
    /// The outputs at each sample.
    pub outputs: Vec<Outputs>,
}

impl Record {
    /// One output over the record.
    pub fn column(&self, f: impl Fn(&Outputs) -> f64) -> Vec<f64> {
        self.outputs.iter().map(f).collect()
    }
}

/// Checks a speed, rpm.
pub fn check_speed(rpm: f64, what: &str) -> Result<(), CliError> {
    if !rpm.is_finite() {
        return Err(format!("{what} must be a finite number of rpm, got {rpm}"));
    }
    if rpm.abs() > 100_000.0 {
        return Err(format!("{what} {rpm} rpm is beyond 100000 rpm"));
    }
    Ok(())
}

/// Checks a sample rate, Hz.
pub fn check_sample_rate(hz: f64) -> Result<(), CliError> {
    if !(hz.is_finite() && hz > 0.0 && hz <= 1e6) {
        return Err(format!("--sample-rate must be a positive number of Hz up to 1e6, got {hz}"));
    }
    Ok(())
}

/// Checks the settling time, s.
pub fn check_settle(s: f64) -> Result<(), CliError> {
    if !(s.is_finite() && s >= 0.0) {
        return Err(format!("--settle must be a non-negative number of seconds, got {s}"));
    }
    Ok(())
}

/// The parameters of a run: the file (or defaults), the faults if given,
/// and the start in the static equilibrium at `speed_rpm`.
pub fn run_parameters(path: Option<&Path>, faults: Option<Faults>, speed_rpm: f64) -> Result<Parameters, CliError> {
    // One line, whatever the TOML parser's message looks like.
    let mut p = load_parameters(path)
        .map_err(|e| e.lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join("; "))?;
    if let Some(f) = faults {
        f.apply(&mut p);
    }
    p.initial_speed = speed_rpm * RPM;
    p.validate().map_err(|e| e.to_string())?;
    Ok(p)
}

/// Builds the model at rest in its static equilibrium at `speed_rpm`,
/// runs it at that speed for `settle_s`, then records `samples` samples at
/// `sample_rate_hz`. The settling is stepped at the sample interval too, so
/// the internal step is the same throughout.
pub fn record(
    kind: ModelKind,
    params: Parameters,
    speed_rpm: f64,
    settle_s: f64,
    samples: usize,
    sample_rate_hz: f64,
) -> Result<Record, CliError> {
    record_monitored(kind, params, speed_rpm, settle_s, samples, sample_rate_hz, None).map(|(rec, _)| rec)
}

/// [`record`], with a monitor of `window` revolutions (when given) fed
/// through the recorded samples (not the settling): its log of the
/// indicators at each completed revolution and its channels' names.
pub fn record_monitored(
    kind: ModelKind,
    params: Parameters,
    speed_rpm: f64,
    settle_s: f64,
    samples: usize,
    sample_rate_hz: f64,
    window: Option<usize>,
) -> Result<(Record, Option<(Log, Names)>), CliError> {
    let speed = speed_rpm * RPM;
    let mut sim = AnySimulator::new(kind, params)?;
    let dt = 1.0 / sample_rate_hz;
    let settle_samples = (settle_s * sample_rate_hz).round() as usize;
    let at = |e: CliError| format!("at {speed_rpm} rpm: {e}");
    for _ in 0..settle_samples {
        sim.step(dt, speed).map_err(at)?;
    }
    let t0 = settle_samples as f64 * dt;
    let mut rec =
        Record { speed_rpm, sample_rate_hz, time: Vec::with_capacity(samples), outputs: Vec::with_capacity(samples) };
    let mut monitor = match window {
        Some(w) => Some(Box::new(sim.monitor(w)?)),
        None => None,
    };
    let mut log = monitor.as_deref().map(Log::new);
    for k in 1..=samples {
        let t = t0 + k as f64 * dt;
        match (monitor.as_deref_mut(), log.as_mut()) {
            (Some(m), Some(log)) => {
                sim.step_monitored(dt, speed, m).map_err(at)?;
                log.after_step(t, m);
            }
            _ => sim.step(dt, speed).map_err(at)?,
        }
        rec.time.push(t);
        rec.outputs.push(sim.outputs());
    }
    let monitored = monitor.zip(log).map(|(m, log)| (log, Names::paper().for_monitor(&m)));
    Ok((rec, monitored))
}

/// Writes the record as CSV.
pub fn write_csv(path: &Path, rec: &Record) -> Result<(), CliError> {
    let io = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
    writeln!(out, "{}", super::csv_header()).map_err(io)?;
    for (t, o) in rec.time.iter().zip(&rec.outputs) {
        writeln!(out, "{}", super::csv_row(*t, rec.speed_rpm, o)).map_err(io)?;
    }
    out.flush().map_err(io)
}

/// A measuring point: file stem, name for people, and its x and y.
pub struct Location {
    /// File name stem, e.g. `disc2`.
    pub stem: &'static str,
    /// Name in titles, e.g. `disc 2`.
    pub name: &'static str,
    /// Its horizontal displacement, m.
    pub x: fn(&Outputs) -> f64,
    /// Its vertical displacement, m.
    pub y: fn(&Outputs) -> f64,
}

/// Disc 2 and the right journal.
pub const LOCATIONS: [Location; 2] = [
    Location { stem: "disc2", name: "disc 2", x: |o| o.disc2_x, y: |o| o.disc2_y },
    Location { stem: "journal_right", name: "right journal", x: |o| o.journal_right_x, y: |o| o.journal_right_y },
];

/// What the pictures of one location found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// ½X, 1X, 2X peak amplitudes of x, m.
    pub peaks_x: [f64; 3],
    /// ½X, 1X, 2X peak amplitudes of y, m.
    pub peaks_y: [f64; 3],
    /// Number of once-per-revolution samples.
    pub revolutions: usize,
    /// Distinct Poincaré points.
    pub period: usize,
    /// The motion classified by its once-per-revolution samples.
    pub motion: Motion,
}

impl Summary {
    /// The ½X, 1X, 2X peaks of x then y, µm, as the columns of a table.
    pub fn peaks_um(&self) -> String {
        self.peaks_x.iter().chain(&self.peaks_y).map(|p| format!("{:>11.3}", p * UM)).collect::<Vec<_>>().join(" ")
    }
}

/// Analyses a location of a record: spectra, order peaks, Poincaré map.
pub fn summarise(rec: &Record, loc: &Location) -> (Summary, Vec<(f64, f64)>) {
    let trace = Trace {
        time: &rec.time,
        angle: &rec.column(|o| o.rotor_angle),
        speed_rpm: rec.speed_rpm,
        sample_rate_hz: rec.sample_rate_hz,
    };
    summarise_xy(&trace, &rec.column(loc.x), &rec.column(loc.y))
}

/// What every location of a record shares: sample times, rotor angle,
/// speed and sample rate.
pub struct Trace<'a> {
    /// Simulation time of each sample, s.
    pub time: &'a [f64],
    /// Rotor angle at each sample, rad.
    pub angle: &'a [f64],
    /// Speed, rpm.
    pub speed_rpm: f64,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
}

/// [`summarise`] of the displacements `x`, `y` of a location.
pub fn summarise_xy(trace: &Trace, x: &[f64], y: &[f64]) -> (Summary, Vec<(f64, f64)>) {
    let (rec, angle) = (trace, trace.angle);
    let pts = poincare(angle, x, y);
    let size = orbit_size(x, y);
    let period = period_count(&pts, size, PERIOD_TOLERANCE);
    let s = Summary {
        motion: classify(&pts, size, RETURN_TOLERANCE, MAX_PERIOD),
        peaks_x: order_peaks(x, rec.sample_rate_hz, rec.speed_rpm),
        peaks_y: order_peaks(y, rec.sample_rate_hz, rec.speed_rpm),
        revolutions: pts.len(),
        period,
    };
    (s, pts)
}

const UM: f64 = 1e6;

/// Draws the four pictures of one location into `dir`.
pub fn pictures(dir: &Path, rec: &Record, loc: &Location, label: &str) -> Result<Summary, CliError> {
    let angle = rec.column(|o| o.rotor_angle);
    let trace = Trace { time: &rec.time, angle: &angle, speed_rpm: rec.speed_rpm, sample_rate_hz: rec.sample_rate_hz };
    pictures_xy(dir, &trace, (loc.stem, loc.name), &rec.column(loc.x), &rec.column(loc.y), label)
}

/// [`pictures`] of the displacements `x`, `y` of the location named
/// `(file stem, name for people)`.
pub fn pictures_xy(
    dir: &Path,
    trace: &Trace,
    (stem, name): (&str, &str),
    x: &[f64],
    y: &[f64],
    label: &str,
) -> Result<Summary, CliError> {
    let rec = trace;
    let (summary, pts) = summarise_xy(trace, x, y);
    let f1 = rec.speed_rpm.abs() / 60.0;
    let file = |kind: &str| dir.join(format!("{stem}_{kind}.png"));

    // Time waveform: the last 20 revolutions (or the whole record).
    let n = rec.time.len();
    let shown = if f1 > 0.0 { ((20.0 / f1) * rec.sample_rate_hz).ceil() as usize } else { n };
    let from = n.saturating_sub(shown.max(2));
    let wave = |v: &[f64]| (from..n).map(|k| (rec.time[k], v[k] * UM)).collect::<Vec<_>>();
    let revs = if f1 > 0.0 {
        format!("last {:.0} revolutions", (n - from) as f64 / rec.sample_rate_hz * f1)
    } else {
        "record".into()
    };
    line_chart(
        &file("waveform"),
        &Chart {
            title: &format!("Time waveform, {name}, {label} ({revs})"),
            x_label: "time (s)",
            y_label: "displacement (µm)",
            series: vec![
                Series::new("x (horizontal)", wave(x), Style::Line),
                Series::new("y (vertical)", wave(y), Style::Line),
            ],
            x_range: None,
            y_range: None,
            equal_aspect: false,
        },
    )?;

    // Orbit with the once-per-revolution marks.
    let orbit: Vec<_> = x.iter().zip(y).map(|(a, b)| (a * UM, b * UM)).collect();
    let marks: Vec<_> = pts.iter().map(|(a, b)| (a * UM, b * UM)).collect();
    line_chart(
        &file("orbit"),
        &Chart {
            title: &format!("Orbit, {name}, {label}"),
            x_label: "x, horizontal (µm)",
            y_label: "y, vertical (µm)",
            series: vec![
                Series::new("orbit", orbit, Style::Line),
                Series::new("once per revolution (φ = 0)", marks.clone(), Style::Points),
            ],
            x_range: None,
            y_range: None,
            equal_aspect: true,
        },
    )?;

    // Amplitude spectrum up to 5X (or 200 Hz at rest), below Nyquist.
    let sx = amplitude_spectrum(x, rec.sample_rate_hz);
    let sy = amplitude_spectrum(y, rec.sample_rate_hz);
    let f_max = if f1 > 0.0 { 5.0 * f1 } else { 200.0 }.min(0.5 * rec.sample_rate_hz);
    let spec = |s: &crate::signal::Spectrum| {
        s.freqs_hz
            .iter()
            .zip(&s.amplitudes)
            .skip(1)
            .filter(|(f, _)| **f <= f_max)
            .map(|(f, a)| (*f, a * UM))
            .collect::<Vec<_>>()
    };
    let peak_marks: Vec<(f64, f64)> = [0.5, 1.0, 2.0]
        .iter()
        .zip(summary.peaks_x.iter().zip(&summary.peaks_y))
        .map(|(k, (a, b))| (k * f1, a.max(*b) * UM))
        .collect();
    let resolution = sx.resolution();
    line_chart(
        &file("spectrum"),
        &Chart {
            title: &format!("Amplitude spectrum, {name}, {label} (Hann, {resolution:.2} Hz bins)"),
            x_label: "frequency (Hz)",
            y_label: "amplitude (µm)",
            series: vec![
                Series::new("x (horizontal)", spec(&sx), Style::Line),
                Series::new("y (vertical)", spec(&sy), Style::Line),
                Series::new("½X, 1X, 2X peaks", if f1 > 0.0 { peak_marks } else { vec![] }, Style::Points),
            ],
            x_range: Some((0.0, f_max)),
            y_range: None,
            equal_aspect: false,
        },
    )?;

    // Poincaré map.
    let title = format!("Poincaré map, {name}, {label}");
    if marks.is_empty() {
        message_picture(
            &file("poincare"),
            &title,
            "the record is shorter than one revolution: no once-per-revolution samples",
        )?;
    } else {
        let (lo_x, hi_x) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
        let (lo_y, hi_y) = y.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
        line_chart(
            &file("poincare"),
            &Chart {
                title: &title,
                x_label: "x, horizontal (µm)",
                y_label: "y, vertical (µm)",
                series: vec![Series::new(
                    format!(
                        "{} revolutions, {} distinct point(s): {}",
                        marks.len(),
                        summary.period,
                        summary.motion.label()
                    ),
                    marks,
                    Style::Points,
                )],
                // The orbit's extent, so that the points sit where they are on the orbit.
                x_range: Some(((lo_x - 0.03 * (hi_x - lo_x)) * UM, (hi_x + 0.03 * (hi_x - lo_x)) * UM)),
                y_range: Some(((lo_y - 0.03 * (hi_y - lo_y)) * UM, (hi_y + 0.03 * (hi_y - lo_y)) * UM)),
                equal_aspect: true,
            },
        )?;
    }
    Ok(summary)
}

/// The faults of a parameter set, for titles.
pub fn faults_label(p: &Parameters) -> &'static str {
    match (p.looseness.enabled, p.rub.enabled) {
        (true, true) => "looseness + rub",
        (true, false) => "looseness",
        (false, true) => "rub",
        (false, false) => "no faults",
    }
}

/// `rotorbed simulate --rotor FILE`.
fn run_rotor(args: &Args, path: &Path, samples: usize) -> Result<(), CliError> {
    use super::rotor_file::{self, Schedule};
    let run = rotor_file::load(&args.run, path)?;
    let (speed, settle, rate) = (args.speed_rpm, args.settle, args.sample_rate);
    let started = std::time::Instant::now();
    let (run, rec) = with_big_stack(move || -> Result<_, CliError> {
        let mut sim = run.simulator(speed)?;
        let settle = (settle * rate).round() as usize;
        let dt = 1.0 / rate;
        let schedule =
            Schedule { dt, settle, settle_rpm: speed, samples, t0: settle as f64 * dt, speed_rpm: |_| speed };
        let rec = rotor_file::record(&mut sim, &schedule)?;
        Ok((run, rec))
    })?;
    let wall = started.elapsed().as_secs_f64();
    let (probes, rubs) = (&run.probes, &run.rubs);

    let csv = args.out.join("outputs.csv");
    rotor_file::write_csv(&csv, &run, &rec)?;
    let label = format!("{} rpm, rotor {}", args.speed_rpm, run.name);
    say!("{label}: settled {} s, recorded {} s at {} Hz in {wall:.1} s of wall time", args.settle, args.duration, rate);
    say!("wrote {}", csv.display());
    let trace = Trace { time: &rec.time, angle: &rec.angle, speed_rpm: args.speed_rpm, sample_rate_hz: rate };
    say!(
        "{:<16} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11}  motion",
        "probe",
        "1/2X x um",
        "1X x um",
        "2X x um",
        "1/2X y um",
        "1X y um",
        "2X y um"
    );
    for (name, c) in probes.iter().zip(&rec.probes) {
        let s = pictures_xy(&args.out, &trace, (name, name), &c[0], &c[1], &label)?;
        say!("{:<16} {}  {}", name, s.peaks_um(), s.motion.label());
    }
    for (name, f) in rubs.iter().zip(&rec.rub_force) {
        let touching = f.iter().filter(|&&v| v > 0.0).count();
        let peak = f.iter().fold(0.0_f64, |a, &b| a.max(b));
        say!("rub {name}: in contact {touching} of {} samples, largest normal force {peak:.3} N", f.len());
    }
    say!("wrote the pictures to {}", args.out.display());
    Ok(())
}

/// Runs `rotorbed simulate`.
pub fn run(args: &Args) -> Result<(), CliError> {
    check_speed(args.speed_rpm, "--speed-rpm")?;
    if !(args.duration.is_finite() && args.duration > 0.0) {
        return Err(format!("--duration must be a positive number of seconds, got {}", args.duration));
    }
    check_sample_rate(args.sample_rate)?;
    check_settle(args.settle)?;
    let samples = (args.duration * args.sample_rate).round() as usize;
    if samples < 4 {
        return Err(format!(
            "--duration {} s gives {samples} samples at {} Hz; at least 4 are needed",
            args.duration, args.sample_rate
        ));
    }
    if samples > 50_000_000 {
        return Err(format!(
            "--duration {} s gives {samples} samples at {} Hz; at most 5e7",
            args.duration, args.sample_rate
        ));
    }
    if let Some(path) = &args.rotor {
        std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
        return run_rotor(args, path, samples);
    }
    let params = run_parameters(args.run.params.as_deref(), args.run.faults, args.speed_rpm)?;
    std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;

    let started = std::time::Instant::now();
    let (kind, speed, settle, rate) = (args.run.model, args.speed_rpm, args.settle, args.sample_rate);
    let rec = with_big_stack(move || record(kind, params, speed, settle, samples, rate))?;
    let sim_wall = started.elapsed().as_secs_f64();

    let csv = args.out.join("outputs.csv");
    write_csv(&csv, &rec)?;
    let label = format!("{} rpm, {}, {} model", args.speed_rpm, faults_label(&params), args.run.model.name());
    say!(
        "{label}: settled {} s, recorded {} s at {} Hz in {sim_wall:.1} s of wall time",
        args.settle,
        args.duration,
        args.sample_rate
    );
    say!("wrote {}", csv.display());
    say!(
        "{:<14} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>8}  motion",
        "location",
        "1/2X x um",
        "1X x um",
        "2X x um",
        "1/2X y um",
        "1X y um",
        "2X y um",
        "points"
    );
    for loc in &LOCATIONS {
        let s = pictures(&args.out, &rec, loc, &label)?;
        say!(
            "{:<14} {} {:>8}  {}",
            loc.name,
            s.peaks_um(),
            if s.revolutions == 0 { "-".to_string() } else { format!("{}/{}", s.period, s.revolutions) },
            s.motion.label()
        );
    }
    say!("(points = distinct Poincaré points / revolutions; motion: period n, or non-periodic, docs/cli.md)");
    say!("wrote the pictures to {}", args.out.display());
    Ok(())
}
