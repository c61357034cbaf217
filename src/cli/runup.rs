//! `rotorbed runup`: the rotor through a linear run-up, every output as
//! CSV, and what a run-up is read by: a waterfall of short-time spectra
//! against speed (the form of the paper's Figs. 5 and 6(a)), the ½X, 1X
//! and 2X order tracks, and the frequency bands of the short-time spectra.

use std::io::Write;
use std::path::PathBuf;

use rotorbed_core::params::RPM;

use super::monitor_plots::{self, Samples};
use super::monitoring::{self, Log, Names};
use super::report::{
    check_band_threshold, column, order_chart, paper_places, print_bands, signals_of, write_bands, BandSignal,
};
use super::rotor_file::{self, Schedule};
use super::simulate::{check_sample_rate, check_settle, check_speed, faults_label, run_parameters, LOCATIONS};
use super::{with_big_stack, AnySimulator, CliError};
use crate::bands::{self, Detection, DEFAULT_THRESHOLD};
use crate::plot::waterfall;
use crate::signal::{amplitude_spectrum, order_in_angle_window, unwrap_angle};

/// Default number of revolutions in an order-tracking window.
pub const DEFAULT_TRACK_REVOLUTIONS: u32 = 16;

/// Options of `rotorbed runup`.
///
/// The rotor starts at rest in its static equilibrium at `--from-rpm`
/// (journals on their walls at 0 rpm), stays there for `--settle` seconds,
/// then the speed rises linearly to `--to-rpm` over `--duration` seconds;
/// the ramp is recorded at the sample rate.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Speed at the start, rpm.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub from_rpm: f64,
    /// Speed at the end, rpm.
    #[arg(long, allow_negative_numbers = true)]
    pub to_rpm: f64,
    /// Length of the run-up, s (> 0).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: f64,
    /// Faults, model and parameter file.
    #[command(flatten)]
    pub run: super::RunOptions,
    /// Time at the start speed before the ramp, not recorded, s (>= 0).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub settle: f64,
    /// Sample rate of the CSV and the analyses, Hz.
    #[arg(long, default_value_t = super::simulate::DEFAULT_SAMPLE_RATE_HZ, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// Length of each short-time spectrum of the waterfall, s. By default
    /// `1/√(ḟ_r)` (ḟ_r the run-up's rate in Hz/s), the window whose
    /// resolution equals the drift of 1X across it (0.245 s for 0 → 10000 rpm
    /// in 10 s), within 0.1–2 s. Windows overlap by half.
    #[arg(long, allow_negative_numbers = true)]
    pub window: Option<f64>,
    /// Revolutions in each order-tracking window (even, >= 4): the ½X, 1X and
    /// 2X tracks are angle-domain Fourier coefficients over this many
    /// revolutions, which keeps the orders apart whatever the ramp.
    #[arg(long, default_value_t = DEFAULT_TRACK_REVOLUTIONS)]
    pub track_revolutions: u32,
    /// A frequency component counts as present when its spectral peak is at
    /// least this fraction of the 1X amplitude.
    #[arg(long, default_value_t = DEFAULT_THRESHOLD, allow_negative_numbers = true)]
    pub band_threshold: f64,
    /// The signal whose frequency bands are printed (`bands.csv` has all
    /// four): `journal-right-y` by default. Not with `--rotor`, which
    /// prints the bands of every probe's y.
    #[arg(long, value_enum)]
    pub bands_at: Option<BandSignal>,
    /// Width of the speed cells the bands are read in, rpm: a component is
    /// present in a cell when at least half of the short-time spectra there
    /// hold it.
    #[arg(long, default_value_t = 250.0, allow_negative_numbers = true)]
    pub bands_step_rpm: f64,
    /// Output folder (created): `runup.csv`, `tracks.csv`, `bands.csv`,
    /// `components.csv`, the waterfalls `disc2_x_waterfall.png`,
    /// `disc2_y_waterfall.png`, `journal_right_x_waterfall.png`,
    /// `journal_right_y_waterfall.png` and the tracks `disc2_tracks.png`,
    /// `journal_right_tracks.png`. With `--rotor`: the same for every
    /// probe (`{probe}_x_waterfall.png`, …, `{probe}_tracks.png`), the CSV
    /// columns named from its probes and rubs.
    #[arg(long)]
    pub out: PathBuf,
    /// Rotor file (TOML, docs/rotor-file.md): run that rotor's reduced
    /// model up, every probe measured. `--faults` switches its rubs and
    /// looseness; `--params` may set `gravity` and `solver.*` only.
    #[arg(long, value_name = "FILE.toml")]
    pub rotor: Option<PathBuf>,
    /// Revolutions in the monitor's window (even, 2 to 64): the monitor
    /// (docs/monitoring.md) is fed at every internal step and its
    /// indicators written at every completed revolution to `monitor.csv`,
    /// drawn in `bode.png`, `polar.png`, `centreline.png` and `orbits.png`
    /// (with `full-spectrum.png` from the samples).
    #[arg(long, default_value_t = monitoring::DEFAULT_REVOLUTIONS)]
    pub monitor_revolutions: usize,
    /// Speeds of the orbits in `orbits.png`, rpm, comma separated (at most
    /// 6, within the run's): by default 30 %, 60 % and 90 % of the way
    /// from `--from-rpm` to `--to-rpm`.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub orbit_rpm: Vec<f64>,
}

/// The default window of the short-time spectra for a run-up whose running
/// frequency changes at `rate_hz_per_s`: `1/√rate`, within 0.1–2 s.
pub fn default_window(rate_hz_per_s: f64) -> f64 {
    if rate_hz_per_s > 0.0 {
        (1.0 / rate_hz_per_s.sqrt()).clamp(0.1, 2.0)
    } else {
        2.0
    }
}

/// One point of the order tracks.
#[derive(Clone, Debug)]
pub struct TrackPoint {
    /// Time at the window's centre, s.
    pub time_s: f64,
    /// Speed there, rpm.
    pub speed_rpm: f64,
    /// ½X, 1X, 2X of each signal (each place's x then y), m.
    pub orders: Vec<[f64; 3]>,
}

/// The index range of the samples whose angle lies within `half` of
/// `centre`, one sample wider each side, when `angle` is monotonic (a
/// run-up that keeps its direction); the whole record otherwise.
fn window_range(angle: &[f64], centre: f64, half: f64, increasing: Option<bool>) -> (usize, usize) {
    let n = angle.len();
    let (lo, hi) = match increasing {
        Some(true) => (angle.partition_point(|&a| a < centre - half), angle.partition_point(|&a| a <= centre + half)),
        Some(false) => (angle.partition_point(|&a| a > centre + half), angle.partition_point(|&a| a >= centre - half)),
        None => return (0, n),
    };
    (lo.saturating_sub(1), (hi + 1).min(n))
}

/// The ½X, 1X and 2X tracks: angle windows of `revolutions`, a quarter of
/// that apart.
pub fn order_tracks(
    time: &[f64],
    speed_rpm: &[f64],
    angle: &[f64],
    signals: &[Vec<f64>],
    revolutions: u32,
) -> Vec<TrackPoint> {
    let u = unwrap_angle(angle);
    let n = u.len();
    if n < 3 {
        return Vec::new();
    }
    let monotonic = if u.windows(2).all(|w| w[1] >= w[0]) {
        Some(true)
    } else if u.windows(2).all(|w| w[1] <= w[0]) {
        Some(false)
    } else {
        None
    };
    let half = std::f64::consts::PI * revolutions as f64;
    let hop = half / 2.0;
    let (first, last) = (u[0].min(u[n - 1]), u[0].max(u[n - 1]));
    let mut out = Vec::new();
    let mut centre = first + half;
    while centre + half <= last {
        let (i0, i1) = window_range(&u, centre, half, monotonic);
        let mut orders = vec![[0.0; 3]; signals.len()];
        let mut complete = true;
        for (s, sig) in signals.iter().enumerate() {
            for (k, order) in [0.5, 1.0, 2.0].iter().enumerate() {
                match order_in_angle_window(&u[i0..i1], &sig[i0..i1], *order, centre, half) {
                    Some(a) => orders[s][k] = a,
                    None => complete = false,
                }
            }
        }
        if complete {
            // The sample nearest the centre angle gives time and speed.
            let c = (i0..i1).min_by(|&a, &b| (u[a] - centre).abs().total_cmp(&(u[b] - centre).abs())).unwrap_or(i0);
            out.push(TrackPoint { time_s: time[c], speed_rpm: speed_rpm[c], orders });
        }
        centre += hop;
    }
    if monotonic == Some(false) {
        out.reverse();
    }
    out
}

fn check(args: &Args) -> Result<(), CliError> {
    check_speed(args.from_rpm, "--from-rpm")?;
    check_speed(args.to_rpm, "--to-rpm")?;
    if !(args.duration.is_finite() && args.duration > 0.0) {
        return Err(format!("--duration must be a positive number of seconds, got {}", args.duration));
    }
    check_settle(args.settle)?;
    check_sample_rate(args.sample_rate)?;
    check_band_threshold(args.band_threshold)?;
    if !(args.bands_step_rpm.is_finite() && args.bands_step_rpm > 0.0) {
        return Err(format!("--bands-step-rpm must be a positive number of rpm, got {}", args.bands_step_rpm));
    }
    let top = args.from_rpm.abs().max(args.to_rpm.abs());
    // The rotor angle must advance less than half a turn a sample.
    if top / 60.0 >= 0.5 * args.sample_rate {
        return Err(format!(
            "--sample-rate {} Hz is too low for {top} rpm: the rotor must turn less than half a revolution a sample",
            args.sample_rate
        ));
    }
    let samples = args.duration * args.sample_rate;
    if samples > 5e7 {
        return Err(format!(
            "--duration {} s gives {samples:.0} samples at {} Hz; at most 5e7",
            args.duration, args.sample_rate
        ));
    }
    if let Some(w) = args.window {
        if !(w.is_finite() && w * args.sample_rate >= 16.0 && w <= args.duration) {
            return Err(format!("--window must be at least 16 samples long and no longer than --duration, got {w} s"));
        }
    }
    if args.track_revolutions < 4 || args.track_revolutions % 2 == 1 {
        return Err(format!("--track-revolutions must be even and at least 4, got {}", args.track_revolutions));
    }
    monitoring::check_revolutions(args.monitor_revolutions)?;
    monitor_plots::check_orbit_speeds(&args.orbit_rpm, args.from_rpm, args.to_rpm)
}

/// The orbits' speeds, rpm: the given ones or the defaults.
fn orbit_speeds(args: &Args) -> Vec<f64> {
    if args.orbit_rpm.is_empty() {
        monitor_plots::default_orbit_speeds(args.from_rpm, args.to_rpm)
    } else {
        args.orbit_rpm.clone()
    }
}

/// Samples in each short-time spectrum for a record of `n` samples.
fn spectrum_len(args: &Args, n: usize) -> usize {
    let rate_hz = (args.to_rpm - args.from_rpm).abs() / 60.0 / args.duration;
    let window = args.window.unwrap_or_else(|| default_window(rate_hz).min(args.duration));
    ((window * args.sample_rate).round() as usize).clamp(16, n.max(16))
}

/// A recorded run-up as its analyses read it.
struct Ramp<'a> {
    /// Time of each sample from the start of the ramp, s.
    time: &'a [f64],
    /// Speed at each sample, rpm.
    speed_rpm: &'a [f64],
    /// Rotor angle at each sample, rad.
    angle: &'a [f64],
    /// Each place's x then y at each sample, m (the order of
    /// [`signals_of`]).
    signals: &'a [Vec<f64>],
    /// Every probe's x and y at each sample, m.
    probes: &'a [[Vec<f64>; 2]],
    /// The monitor's log and its channels' names.
    log: &'a Log,
    names: &'a Names,
}

/// What a run-up prints besides what every run-up does.
struct Report {
    /// The places measured (file stem, name for people).
    places: Vec<(String, String)>,
    /// The signals whose band tables are printed.
    printed: Vec<usize>,
    /// The run, for titles.
    label: String,
}

/// Runs `rotorbed runup`.
pub fn run(args: &Args) -> Result<(), CliError> {
    check(args)?;
    let (from, to, duration, settle, rate) = (args.from_rpm, args.to_rpm, args.duration, args.settle, args.sample_rate);
    // The speed at time t of the ramp, rpm.
    let ramp_rpm = move |t: f64| from + (to - from) * (t / duration).min(1.0);
    let (settle, samples) = ((settle * rate).round() as usize, (duration * rate).round() as usize);
    let csv = args.out.join("runup.csv");
    if let Some(path) = &args.rotor {
        if args.bands_at.is_some() {
            return Err("--bands-at names a signal of the built-in paper rotor; with --rotor the bands of every probe's y are printed".into());
        }
        let run = rotor_file::load(&args.run, path)?;
        std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
        let started = std::time::Instant::now();
        let window = args.monitor_revolutions;
        let (run, rec, log, names) = with_big_stack(move || -> Result<_, CliError> {
            let mut sim = run.simulator(from)?;
            let dt = 1.0 / rate;
            // (the monitor starts after the settling: its samples are the record's)
            let settling = Schedule { dt, settle, settle_rpm: from, samples: 0, t0: 0.0, speed_rpm: ramp_rpm };
            rotor_file::record(&mut sim, &settling)?;
            let mut monitor = Box::new(sim.monitor(window)?);
            let mut log = Log::new(&monitor);
            let names = run.monitor_names().for_monitor(&monitor);
            let schedule = Schedule { dt, settle: 0, settle_rpm: from, samples, t0: 0.0, speed_rpm: ramp_rpm };
            let rec = rotor_file::record_monitored(&mut sim, &schedule, Some((&mut monitor, &mut log)))?;
            Ok((run, rec, log, names))
        })?;
        let wall = started.elapsed().as_secs_f64();
        rotor_file::write_csv(&csv, &run, &rec)?;
        say!("run-up of rotor {}: {} samples at {rate} Hz in {wall:.1} s of wall time", run.name, rec.time.len());
        say!("wrote {}", csv.display());
        let places = run.places();
        let report = Report {
            printed: (0..places.len()).map(|l| 2 * l + 1).collect(),
            label: format!("{from} → {to} rpm in {duration} s, rotor {}", run.name),
            places,
        };
        let signals: Vec<Vec<f64>> = rec.probes.iter().flat_map(|[x, y]| [x.clone(), y.clone()]).collect();
        let ramp = Ramp {
            time: &rec.time,
            speed_rpm: &rec.speed_rpm,
            angle: &rec.angle,
            signals: &signals,
            probes: &rec.probes,
            log: &log,
            names: &names,
        };
        return analyse(args, &ramp, &report);
    }
    let params = run_parameters(args.run.params.as_deref(), args.run.faults, args.from_rpm)?;
    std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;

    let started = std::time::Instant::now();
    let (kind, window) = (args.run.model, args.monitor_revolutions);
    let (time, speed_rpm, outputs, probes, log, names) = with_big_stack(move || -> Result<_, CliError> {
        let mut sim = AnySimulator::new(kind, params)?;
        let dt = 1.0 / rate;
        for _ in 0..settle {
            sim.step(dt, from * RPM).map_err(|e| format!("settling at {from} rpm: {e}"))?;
        }
        let mut monitor = Box::new(sim.monitor(window)?);
        let mut log = Log::new(&monitor);
        let names = Names::paper().for_monitor(&monitor);
        let (mut time, mut speed, mut outputs) =
            (Vec::with_capacity(samples), Vec::with_capacity(samples), Vec::with_capacity(samples));
        let mut probes = vec![[Vec::with_capacity(samples), Vec::with_capacity(samples)]; names.probes.len()];
        for k in 1..=samples {
            let t = k as f64 * dt;
            let rpm = ramp_rpm(t);
            sim.step_monitored(dt, rpm * RPM, &mut monitor)
                .map_err(|e| format!("at {t:.4} s of the run-up ({rpm:.0} rpm): {e}"))?;
            log.after_step(t, &monitor);
            time.push(t);
            speed.push(rpm);
            outputs.push(sim.outputs());
            for (c, p) in probes.iter_mut().zip(&sim.readings().probes) {
                c[0].push(p[0]);
                c[1].push(p[1]);
            }
        }
        Ok((time, speed, outputs, probes, log, names))
    })?;
    let wall = started.elapsed().as_secs_f64();
    {
        let io = |e: std::io::Error| format!("cannot write {}: {e}", csv.display());
        let mut out = std::io::BufWriter::new(std::fs::File::create(&csv).map_err(io)?);
        writeln!(out, "{}", super::csv_header()).map_err(io)?;
        for ((t, rpm), o) in time.iter().zip(&speed_rpm).zip(&outputs) {
            writeln!(out, "{}", super::csv_row(*t, *rpm, o)).map_err(io)?;
        }
        out.flush().map_err(io)?;
    }
    let label = format!("{from} → {to} rpm in {duration} s, {}, {} model", faults_label(&params), kind.name());
    say!("run-up {label}: {} samples at {rate} Hz in {wall:.1} s of wall time", time.len());
    say!("wrote {}", csv.display());
    let column = |f: fn(&rotorbed_core::Outputs) -> f64| -> Vec<f64> { outputs.iter().map(f).collect() };
    let signals: Vec<Vec<f64>> = LOCATIONS.iter().flat_map(|l| [column(l.x), column(l.y)]).collect();
    let report = Report {
        places: paper_places(),
        printed: vec![args.bands_at.unwrap_or(BandSignal::JournalRightY).position()],
        label,
    };
    let angle = column(|o| o.rotor_angle);
    let ramp = Ramp {
        time: &time,
        speed_rpm: &speed_rpm,
        angle: &angle,
        signals: &signals,
        probes: &probes,
        log: &log,
        names: &names,
    };
    analyse(args, &ramp, &report)
}

/// The waterfalls, order tracks and bands of a recorded run-up.
fn analyse(args: &Args, ramp: &Ramp, report: &Report) -> Result<(), CliError> {
    let (from, to, duration, rate) = (args.from_rpm, args.to_rpm, args.duration, args.sample_rate);
    let signals = ramp.signals;
    let described = signals_of(&report.places);
    let names: Vec<String> = described.iter().map(|s| s.0.clone()).collect();
    // Short-time spectra, half-overlapping Hann windows.
    let rate_hz = (to - from).abs() / 60.0 / duration;
    let len = spectrum_len(args, ramp.time.len());
    let hop = (len / 2).max(1);
    // A component's frequency moves by ±half its drift across a window; 1X
    // drifts by ḟ_r T, in bins ḟ_r T².
    let t_w = len as f64 / rate;
    let tolerance_bins = 1.0 + 0.5 * rate_hz * t_w * t_w;
    let mut speeds = Vec::new();
    let mut spectra: Vec<Vec<Vec<f64>>> = vec![Vec::new(); signals.len()];
    let mut detections: Vec<Vec<Detection>> = Vec::new();
    let mut freqs = Vec::new();
    let mut start = 0;
    while start + len <= ramp.time.len() {
        let rpm = ramp.speed_rpm[start..start + len].iter().sum::<f64>() / len as f64;
        let mut row: Vec<Detection> = Vec::with_capacity(signals.len());
        for (s, sig) in signals.iter().enumerate() {
            let mut sp = amplitude_spectrum(&detrend(&sig[start..start + len]), rate);
            sp.amplitudes[0] = 0.0;
            row.push(bands::detect_within(&sp, rpm, args.band_threshold, tolerance_bins));
            if freqs.is_empty() {
                freqs = sp.freqs_hz.clone();
            }
            spectra[s].push(sp.amplitudes);
        }
        speeds.push(rpm);
        detections.push(row);
        start += hop;
    }
    let tracks = order_tracks(ramp.time, ramp.speed_rpm, ramp.angle, signals, args.track_revolutions);

    let label = &report.label;
    let cells = cell_detections(&detections, signals.len(), args.bands_step_rpm);
    if !speeds.is_empty() {
        for (s, (name, _)) in described.iter().enumerate() {
            let (place, axis) = (&report.places[s / 2].1, ["horizontal x", "vertical y"][s % 2]);
            waterfall(
                &args.out.join(format!("{name}_waterfall.png")),
                &format!("Run-up waterfall, {place} {axis}, {label}"),
                &speeds,
                &freqs,
                &spectra[s],
            )?;
        }
        write_bands(&args.out, &names, &cells)?;
    }
    write_tracks(&args.out, &names, &tracks)?;
    for (l, (stem, name)) in report.places.iter().enumerate() {
        let rows: Vec<(f64, [f64; 3], [f64; 3])> =
            tracks.iter().map(|p| (p.speed_rpm, p.orders[2 * l], p.orders[2 * l + 1])).collect();
        order_chart(
            &args.out.join(format!("{stem}_tracks.png")),
            &format!("½X, 1X and 2X order tracks, {name}, {label}"),
            &rows,
        )?;
    }

    say!(
        "short-time spectra: {} windows of {:.3} s ({:.2} Hz bins), half overlapping; order tracks: {} windows of {} revolutions",
        speeds.len(),
        len as f64 / rate,
        rate / len as f64,
        tracks.len(),
        args.track_revolutions
    );
    if speeds.is_empty() {
        say!("(the run-up is shorter than one window: no waterfall, no bands)");
    } else {
        let grid =
            format!("{} rpm cells at their centres, a component in half the cell's spectra", args.bands_step_rpm);
        for &s in &report.printed {
            print_bands(&described[s].1, args.band_threshold, &grid, &column(&cells, s));
        }
    }
    monitoring::write_csv(&args.out, ramp.names, &ramp.log.rows)?;
    let samples = Samples { time: ramp.time, speed_rpm: ramp.speed_rpm, angle: ramp.angle, probes: ramp.probes, rate };
    let run = monitor_plots::Run { label, names: ramp.names, log: ramp.log, samples };
    monitor_plots::draw(&args.out, &run, &orbit_speeds(args), len)?;
    say!(
        "monitor: {} revolutions logged ({} with a full window of {}) to monitor.csv; bode.png, polar.png, centreline.png, full-spectrum.png, orbits.png",
        ramp.log.rows.len(),
        ramp.log.full().count(),
        ramp.log.window
    );
    say!("\nwrote the waterfalls, tracks, bands and monitor pictures to {}", args.out.display());
    Ok(())
}

/// The windows' detections (`signals` of them in each) gathered into speed
/// cells, signal by signal.
fn cell_detections(detections: &[Vec<Detection>], signals: usize, step_rpm: f64) -> Vec<Vec<Detection>> {
    let per_signal: Vec<Vec<Detection>> =
        (0..signals).map(|s| bands::cells(&column(detections, s), step_rpm)).collect();
    let cells = per_signal.first().map_or(0, Vec::len);
    (0..cells).map(|i| per_signal.iter().map(|c| c[i].clone()).collect()).collect()
}

/// `x` less its least-squares straight line: a run-up's window holds the
/// drift of the static position with speed, which would otherwise leak
/// into the lowest bins.
pub fn detrend(x: &[f64]) -> Vec<f64> {
    let n = x.len() as f64;
    let tm = (n - 1.0) / 2.0;
    let xm = x.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, v) in x.iter().enumerate() {
        let t = i as f64 - tm;
        sxy += t * (v - xm);
        sxx += t * t;
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    x.iter().enumerate().map(|(i, v)| v - xm - slope * (i as f64 - tm)).collect()
}

/// `tracks.csv`: time, speed and ½X, 1X, 2X of each signal (`names`).
fn write_tracks(dir: &std::path::Path, names: &[String], tracks: &[TrackPoint]) -> Result<(), CliError> {
    let path = dir.join("tracks.csv");
    let io = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
    let mut out = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io)?);
    let mut header = vec!["time_s".to_string(), "speed_rpm".to_string()];
    for name in names {
        for order in ["half_x", "1x", "2x"] {
            header.push(format!("{name}_{order}_m"));
        }
    }
    writeln!(out, "{}", header.join(",")).map_err(io)?;
    for p in tracks {
        let values: Vec<String> = p.orders.iter().flatten().map(|v| format!("{v:e}")).collect();
        writeln!(out, "{},{},{}", p.time_s, p.speed_rpm, values.join(",")).map_err(io)?;
    }
    out.flush().map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn detrending_removes_a_line_and_keeps_the_rest() {
        let x: Vec<f64> = (0..100).map(|i| 3.0 + 0.5 * i as f64 + (0.3 * i as f64).sin()).collect();
        let d = detrend(&x);
        let sine: Vec<f64> = (0..100).map(|i| (0.3 * i as f64).sin()).collect();
        let d_sine = detrend(&sine);
        for (a, b) in d.iter().zip(&d_sine) {
            assert!((a - b).abs() < 1e-9);
        }
        assert!(detrend(&[1.0, 2.0, 3.0]).iter().all(|v| v.abs() < 1e-12));
    }

    #[test]
    fn the_default_window_matches_resolution_to_drift() {
        // 0 → 10000 rpm in 10 s: 16.7 Hz/s, window 0.245 s (4.1 Hz bins, 4.1 Hz drift).
        let w = default_window(10000.0 / 60.0 / 10.0);
        assert!((w - 0.2449).abs() < 1e-3, "{w}");
        assert_eq!(default_window(1e6), 0.1);
        assert_eq!(default_window(0.0), 2.0);
    }

    /// A run-up from 600 to 6000 rpm in 6 s with known ½X, 1X, 2X on each
    /// signal: the tracks read them at each speed, and in either direction.
    #[test]
    fn order_tracks_follow_known_orders_through_a_ramp() {
        let fs = 3200.0;
        let n = (6.0 * fs) as usize;
        for (from, to) in [(600.0, 6000.0), (-600.0, -6000.0)] {
            let f = |t: f64| (from + (to - from) * t / 6.0) / 60.0;
            let phase = |t: f64| TAU * (from / 60.0 * t + 0.5 * (to - from) / 60.0 / 6.0 * t * t);
            let time: Vec<f64> = (0..n).map(|k| k as f64 / fs).collect();
            let speed: Vec<f64> = time.iter().map(|&t| f(t) * 60.0).collect();
            let angle: Vec<f64> = time.iter().map(|&t| phase(t).rem_euclid(TAU)).collect();
            // Amplitudes rising with |speed|; each signal scaled differently.
            let amp =
                |s: usize, k: usize, rpm: f64| (1 + s) as f64 * [1e-6, 5e-6, 2e-6][k] * (1.0 + rpm.abs() / 6000.0);
            let signals: [Vec<f64>; 4] = std::array::from_fn(|s| {
                time.iter()
                    .zip(&speed)
                    .map(|(&t, &rpm)| {
                        let p = phase(t);
                        amp(s, 0, rpm) * (0.5 * p).cos()
                            + amp(s, 1, rpm) * (p + 0.4).cos()
                            + amp(s, 2, rpm) * (2.0 * p).sin()
                    })
                    .collect()
            });
            let tracks = order_tracks(&time, &speed, &angle, &signals, 16);
            assert!(tracks.len() > 50, "{}", tracks.len());
            // Ascending in time either way.
            assert!(tracks.windows(2).all(|w| w[1].time_s > w[0].time_s));
            for p in &tracks {
                for s in 0..4 {
                    for k in 0..3 {
                        let want = amp(s, k, p.speed_rpm);
                        let got = p.orders[s][k];
                        // The amplitude changes across the window; 1 %.
                        assert!(
                            (got - want).abs() < 0.01 * want,
                            "{from}: {} rpm, signal {s}, order {k}: {got} vs {want}",
                            p.speed_rpm
                        );
                    }
                }
            }
        }
    }
}
