//! The monitor `rotorbed runup` feeds at every internal step
//! (`rotorbed_core::monitor`, docs/monitoring.md): its window, its alarm
//! settings, the indicators logged at each completed revolution and their
//! CSV, `monitor.csv` (which `rotorbed sweep` writes too, one row a speed).

use std::io::Write;
use std::path::Path;

use rotorbed_core::layout::MAX_PROBES;
use rotorbed_core::monitor::{AlarmSettings, DirectLevels, Indicators, Monitor, ORDERS};

use super::CliError;

/// Default window of the monitor, revolutions.
pub const DEFAULT_REVOLUTIONS: usize = 8;

/// The largest window, revolutions (the monitor's ring).
pub const CAPACITY: usize = 64;

/// The monitor of a run: every probe a rotor file may have.
pub type RunMonitor = Monitor<MAX_PROBES, CAPACITY>;

/// Refuses a window the monitor cannot keep.
pub fn check_revolutions(n: usize) -> Result<(), CliError> {
    if n < 2 || !n.is_multiple_of(2) || n > CAPACITY {
        return Err(format!(
            "--monitor-revolutions must be even (½X has a period of two revolutions) and from 2 to {CAPACITY}, got {n}"
        ));
    }
    Ok(())
}

/// The alarms of a run: the direct against ISO 7919-3's levels at the
/// window's speed, capped by the smallest diametral clearance of the
/// film journals `clearances` (m); 1X levels off; the default delay and
/// dead band.
pub fn settings(clearances: &[f64]) -> AlarmSettings {
    let c = clearances.iter().copied().fold(f64::INFINITY, f64::min);
    AlarmSettings { direct: DirectLevels::Iso { diametral_clearance: 2.0 * c }, ..AlarmSettings::default() }
}

/// A monitor of `sim` over `window` revolutions with the run's alarms
/// ([`settings`]), whichever simulator the run steps.
pub fn monitor_of<const N: usize, const H: usize, const NL: usize>(
    sim: &rotorbed_core::Simulator<N, H, NL>,
    window: usize,
) -> Result<RunMonitor, CliError> {
    sim.monitor(window, settings(&sim.channels().clearances)).map_err(|e| format!("--monitor-revolutions: {e}"))
}

/// The names of what the monitor watches, in its channels' order: each
/// as (CSV stem, name for people).
#[derive(Clone, Debug, Default)]
pub struct Names {
    /// Probes.
    pub probes: Vec<(String, String)>,
    /// Film journals.
    pub journals: Vec<(String, String)>,
    /// Rubs.
    pub rubs: Vec<(String, String)>,
    /// Pedestals.
    pub pedestals: Vec<(String, String)>,
}

impl Names {
    /// The built-in paper rotor's.
    pub fn paper() -> Self {
        let pairs = |list: &[(&str, &str)]| list.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
        Names {
            probes: pairs(&[
                ("disc1", "disc 1"),
                ("disc2", "disc 2"),
                ("journal_left", "left journal"),
                ("journal_right", "right journal"),
                ("pedestal", "pedestal"),
            ]),
            journals: pairs(&[("bearing_left", "left bearing"), ("bearing_right", "right bearing")]),
            rubs: pairs(&[("rub", "rub")]),
            pedestals: pairs(&[("pedestal", "pedestal")]),
        }
    }

    /// Names for everything: given ones, then numbered ones where the list
    /// is shorter than the monitor's channels.
    fn fill(list: &[(String, String)], n: usize, what: &str) -> Vec<(String, String)> {
        (0..n)
            .map(|i| list.get(i).cloned().unwrap_or_else(|| (format!("{what}{}", i + 1), format!("{what} {}", i + 1))))
            .collect()
    }

    /// These names for the monitor's channels (each list the length of its
    /// channels).
    pub fn for_monitor(&self, m: &RunMonitor) -> Self {
        let c = m.channels();
        Names {
            probes: Self::fill(&self.probes, c.probes, "probe"),
            journals: Self::fill(&self.journals, c.clearances.len(), "journal"),
            rubs: Self::fill(&self.rubs, c.rubs, "rub"),
            pedestals: Self::fill(&self.pedestals, c.pedestals, "pedestal"),
        }
    }
}

/// The indicators at one completed revolution.
#[derive(Clone, Debug)]
pub struct Row {
    /// Time of the sample the revolution completed in, s.
    pub time_s: f64,
    /// The window's indicators.
    pub indicators: Indicators<MAX_PROBES>,
    /// Each probe's alert and danger.
    pub alarms: Vec<(bool, bool)>,
}

/// The indicators of a run, one row a completed revolution.
#[derive(Clone, Debug, Default)]
pub struct Log {
    /// The rows, in time.
    pub rows: Vec<Row>,
    /// The window, revolutions.
    pub window: usize,
    /// Each film journal's radial clearance, m.
    pub clearances: Vec<f64>,
    seen: u32,
}

impl Log {
    /// An empty log of `monitor`.
    pub fn new(monitor: &RunMonitor) -> Self {
        Log {
            rows: Vec::new(),
            window: monitor.window(),
            clearances: monitor.channels().clearances.to_vec(),
            seen: monitor.revolutions(),
        }
    }

    /// Logs the indicators if a revolution completed in the step that
    /// ended at `time_s`.
    pub fn after_step(&mut self, time_s: f64, monitor: &RunMonitor) {
        if monitor.revolutions() == self.seen {
            return;
        }
        self.seen = monitor.revolutions();
        let indicators = monitor.indicators();
        let alarms =
            monitor.alarms().probes[..indicators.probes.len()].iter().map(|a| (a.alert(), a.danger())).collect();
        self.rows.push(Row { time_s, indicators, alarms });
    }

    /// The rows of a full window.
    pub fn full(&self) -> impl Iterator<Item = &Row> {
        self.rows.iter().filter(|r| r.indicators.revolutions == self.window)
    }
}

/// Revolutions a second to rpm.
pub fn rpm(speed: f64) -> f64 {
    speed * 60.0 / std::f64::consts::TAU
}

/// The order names in column names, [`ORDERS`]' order.
const ORDER_STEMS: [&str; 4] = ["half_x", "1x", "2x", "3x"];

/// Writes `monitor.csv` in `dir`, one row each of `rows` (a run-up's: one
/// a completed revolution; a sweep's: one a speed) — the
/// time (s), the window's revolutions and mean speed (rpm); each probe's
/// x and y gap and direct (m), ½X, 1X, 2X, 3X amplitudes (m, zero to
/// peak) and phase lags (degrees); its Smax and forward and backward 1X
/// (m); each film journal's mean position (m), eccentricity ratio and
/// attitude (degrees); each rub's contact fraction and impacts; each
/// pedestal's lift fraction; each probe's alert and danger (0 or 1).
pub fn write_csv(dir: &Path, names: &Names, rows: &[Row]) -> Result<(), CliError> {
    debug_assert_eq!(ORDERS.len(), ORDER_STEMS.len());
    let path = dir.join("monitor.csv");
    let io = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
    let mut out = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io)?);
    let mut header: Vec<String> = ["time_s", "window_revolutions", "speed_rpm"].map(String::from).into();
    for (p, _) in &names.probes {
        for axis in ["x", "y"] {
            header.extend([format!("{p}_{axis}_gap_m"), format!("{p}_{axis}_direct_m")]);
            for o in ORDER_STEMS {
                header.extend([format!("{p}_{axis}_{o}_m"), format!("{p}_{axis}_{o}_phase_deg")]);
            }
        }
        header.extend([format!("{p}_smax_m"), format!("{p}_forward_1x_m"), format!("{p}_backward_1x_m")]);
    }
    for (j, _) in &names.journals {
        header.extend([
            format!("{j}_x_m"),
            format!("{j}_y_m"),
            format!("{j}_eccentricity"),
            format!("{j}_attitude_deg"),
        ]);
    }
    for (r, _) in &names.rubs {
        header.extend([format!("{r}_contact_fraction"), format!("{r}_impacts")]);
    }
    for (p, _) in &names.pedestals {
        header.push(format!("{p}_lift_fraction"));
    }
    for (p, _) in &names.probes {
        header.extend([format!("{p}_alert"), format!("{p}_danger")]);
    }
    writeln!(out, "{}", header.join(",")).map_err(io)?;
    for row in rows {
        let ind = &row.indicators;
        let mut v = vec![format!("{:.6}", row.time_s), ind.revolutions.to_string(), format!("{:.3}", rpm(ind.speed))];
        for p in &ind.probes {
            for a in &p.axes {
                v.extend([format!("{:e}", a.gap), format!("{:e}", a.direct)]);
                for o in &a.orders {
                    v.extend([format!("{:e}", o.amplitude), format!("{:.3}", o.phase.to_degrees())]);
                }
            }
            v.extend([format!("{:e}", p.smax), format!("{:e}", p.forward), format!("{:e}", p.backward)]);
        }
        for j in &ind.journals {
            v.extend([
                format!("{:e}", j.position[0]),
                format!("{:e}", j.position[1]),
                format!("{:.5}", j.eccentricity),
                format!("{:.3}", j.attitude.to_degrees()),
            ]);
        }
        for (c, i) in ind.contact.iter().zip(&ind.impacts) {
            v.extend([format!("{c:.5}"), i.to_string()]);
        }
        v.extend(ind.lift.iter().map(|l| format!("{l:.5}")));
        for (alert, danger) in &row.alarms {
            v.extend([(*alert as u8).to_string(), (*danger as u8).to_string()]);
        }
        writeln!(out, "{}", v.join(",")).map_err(io)?;
    }
    out.flush().map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_must_be_even_and_fit() {
        assert!(check_revolutions(8).is_ok());
        for bad in [0, 1, 7, CAPACITY + 2] {
            let e = check_revolutions(bad).unwrap_err();
            assert!(e.contains("--monitor-revolutions"), "{e}");
        }
    }
}
