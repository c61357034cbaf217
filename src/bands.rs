//! Which frequency components a vibration spectrum holds, and the speed
//! bands over which the same set is present: the form of the paper's
//! Table 2.
//!
//! The candidates at running frequency `f_r` are
//! - the orders `k/n · f_r` for `n ≤ 5` and `k/n ≤ 3` (fractions in lowest
//!   terms: ½X, ⅓X, …, 3X);
//! - `f_n1`, the strongest peak that is no order (a natural frequency the
//!   rotor vibrates at by itself: oil whirl or whip), and the combinations
//!   `f_r − f_n1` and `f_r + f_n1`.
//!
//! A component is **present** when the spectrum has a peak (a bin larger than
//! its left neighbour and no smaller than its right one) within a tolerance
//! (one bin for a steady record) of its frequency whose amplitude is at least
//! `threshold` × the 1X amplitude. Bins 0 and 1 hold the mean and what a
//! drift leaves after the mean is removed, never a resolved line: peaks
//! there are not counted.
//! The Hann spectrum of a steady tone falls monotonically away from its
//! peak bin, so a tone makes one peak and no side peaks: each peak is a line
//! in the signal (in a broadband, chaotic spectrum the peaks of the
//! continuum count too, as they do to an eye reading a waterfall). Where two
//! candidates lie within the tolerance of a peak, the nearer takes it.
//!
//! Orders are only looked for where the spectrum can tell them apart: the
//! orders with denominators up to n lie `f_r / (n(n − 1))` apart at the
//! closest (`f_r/20` for n = 5), and the series of denominator n is
//! looked for only when that spacing is at least twice the tolerance. With
//! the 1 Hz bins of a 1 s record: fifths from 2400 rpm, quarters from
//! 1440 rpm, thirds from 720 rpm, halves from 240 rpm, 1X from 120 rpm.
//! Below the last, nothing is resolved.

use std::collections::BTreeSet;
use std::fmt;

use crate::signal::{order_amplitude, Spectrum};

/// Default presence threshold: a component counts when its peak is at
/// least this fraction of the 1X amplitude (−34 dB).
pub const DEFAULT_THRESHOLD: f64 = 0.02;

/// Largest denominator of the orders looked for.
pub const MAX_DENOMINATOR: u32 = 5;

/// Highest order looked for.
pub const MAX_ORDER: u32 = 3;

/// A component of a rotor's vibration spectrum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Component {
    /// The order `k/n · f_r`, `k/n` in lowest terms.
    Order {
        /// Numerator.
        k: u32,
        /// Denominator.
        n: u32,
    },
    /// `f_n1`: the strongest peak that is no order.
    Natural,
    /// `f_r − f_n1` (its absolute value).
    Difference,
    /// `f_r + f_n1`.
    Sum,
}

impl Component {
    /// Frequency as a multiple of `f_r`, given `f_n1 / f_r`.
    pub fn ratio(self, natural_ratio: f64) -> f64 {
        match self {
            Component::Order { k, n } => k as f64 / n as f64,
            Component::Natural => natural_ratio,
            Component::Difference => (1.0 - natural_ratio).abs(),
            Component::Sum => 1.0 + natural_ratio,
        }
    }
}

impl fmt::Display for Component {
    /// The paper's notation: `fr`, `2fr`, `1/2fr`, `fn1`, `fr-fn1`, `fr+fn1`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Component::Order { k: 1, n: 1 } => write!(f, "fr"),
            Component::Order { k, n: 1 } => write!(f, "{k}fr"),
            Component::Order { k, n } => write!(f, "{k}/{n}fr"),
            Component::Natural => write!(f, "fn1"),
            Component::Difference => write!(f, "fr-fn1"),
            Component::Sum => write!(f, "fr+fn1"),
        }
    }
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// Every order `k/n` with `n ≤ MAX_DENOMINATOR`, `0 < k/n ≤ MAX_ORDER`, in
/// lowest terms, ascending.
pub fn orders() -> Vec<Component> {
    let mut out: Vec<Component> = (1..=MAX_DENOMINATOR)
        .flat_map(|n| (1..=MAX_ORDER * n).filter(move |&k| gcd(k, n) == 1).map(move |k| Component::Order { k, n }))
        .collect();
    out.sort_by(|a, b| a.ratio(0.0).total_cmp(&b.ratio(0.0)));
    out
}

/// The largest denominator `n ≤ MAX_DENOMINATOR` whose orders (with all of
/// smaller denominator) lie at least `2 tol` apart at running frequency
/// `fr`: spacing `fr` for n = 1, `fr / (n(n − 1))` above. 0 when not even
/// 1X is resolved.
pub fn resolvable_denominator(fr: f64, tol: f64) -> u32 {
    (1..=MAX_DENOMINATOR)
        .take_while(|&n| {
            let spacing = if n == 1 { fr } else { fr / (n * (n - 1)) as f64 };
            spacing >= 2.0 * tol
        })
        .last()
        .unwrap_or(0)
}

/// The components found in one spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct Detection {
    /// Speed, rpm.
    pub speed_rpm: f64,
    /// Each present component with the frequency (Hz) and amplitude of its
    /// peak, ascending in frequency.
    pub components: Vec<(Component, f64, f64)>,
    /// `f_n1`, Hz, when the spectrum has a peak that is no order.
    pub natural_hz: Option<f64>,
    /// Largest denominator of the orders that could be told apart (0: the
    /// spectrum cannot resolve even 1X).
    pub max_denominator: u32,
}

impl Detection {
    /// The set of components present.
    pub fn set(&self) -> BTreeSet<Component> {
        self.components.iter().map(|c| c.0).collect()
    }
}

/// Peaks of a spectrum: bins `k ≥ 2` larger than bin `k − 1`, no smaller
/// than bin `k + 1`, and at least `floor`.
fn peaks(s: &Spectrum, floor: f64) -> Vec<usize> {
    let a = &s.amplitudes;
    (2..a.len().saturating_sub(1)).filter(|&k| a[k] >= floor && a[k] > a[k - 1] && a[k] >= a[k + 1]).collect()
}

/// The components present in a steady record's `spectrum` at `speed_rpm`
/// above `threshold` × the 1X amplitude, each within one bin; see the
/// module documentation.
pub fn detect(spectrum: &Spectrum, speed_rpm: f64, threshold: f64) -> Detection {
    detect_within(spectrum, speed_rpm, threshold, 1.0)
}

/// [`detect`] with a peak accepted within `tolerance_bins` bins of a
/// component's frequency (more than one for a spectrum over which the speed
/// changes: a run-up's short-time spectra).
pub fn detect_within(spectrum: &Spectrum, speed_rpm: f64, threshold: f64, tolerance_bins: f64) -> Detection {
    let mut out = Detection { speed_rpm, components: Vec::new(), natural_hz: None, max_denominator: 0 };
    let fr = speed_rpm.abs() / 60.0;
    let df = spectrum.resolution();
    let tol = tolerance_bins * df * (1.0 + 1e-9);
    let one_x = order_amplitude(spectrum, fr, tolerance_bins.ceil().max(1.0) as usize);
    if !(fr > 0.0 && df > 0.0 && one_x > 0.0) {
        return out;
    }
    out.max_denominator = resolvable_denominator(fr, tol);
    if out.max_denominator == 0 {
        return out;
    }
    let top = MAX_ORDER as f64 * fr + tol;
    let found: Vec<(f64, f64)> = peaks(spectrum, threshold * one_x)
        .into_iter()
        .map(|k| (spectrum.freqs_hz[k], spectrum.amplitudes[k]))
        .filter(|&(f, _)| f <= top)
        .collect();
    let orders: Vec<Component> =
        orders().into_iter().filter(|o| matches!(o, Component::Order { n, .. } if *n <= out.max_denominator)).collect();
    // The order nearest to each peak, if within a bin.
    let nearest_order = |f: f64| -> Option<Component> {
        orders
            .iter()
            .map(|&o| (o, (o.ratio(0.0) * fr - f).abs()))
            .filter(|&(_, d)| d <= tol)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(o, _)| o)
    };
    let mut present: Vec<(Component, f64, f64)> = Vec::new();
    let mut strongest_other: Option<(f64, f64)> = None;
    for &(f, a) in &found {
        match nearest_order(f) {
            Some(o) => {
                // Two peaks near one order: keep the larger.
                if let Some(p) = present.iter_mut().find(|p| p.0 == o) {
                    if a > p.2 {
                        *p = (o, f, a);
                    }
                } else {
                    present.push((o, f, a));
                }
            }
            None => {
                if strongest_other.is_none_or(|(_, b)| a > b) {
                    strongest_other = Some((f, a));
                }
            }
        }
    }
    if let Some((fn1, a)) = strongest_other {
        out.natural_hz = Some(fn1);
        present.push((Component::Natural, fn1, a));
        for (c, target) in [(Component::Difference, (fr - fn1).abs()), (Component::Sum, fr + fn1)] {
            let best = found.iter().filter(|&&(f, _)| (f - target).abs() <= tol).max_by(|x, y| x.1.total_cmp(&y.1));
            if let Some(&(f, a)) = best {
                present.push((c, f, a));
            }
        }
    }
    present.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    out.components = present;
    out
}

/// Detections gathered into speed cells `step_rpm` wide (consecutive
/// detections whose speeds fall in one cell `[k·step, (k+1)·step)`): a
/// run-up's many short-time spectra, of which single ones flicker. A
/// component is present in a cell when it is present in at least half of
/// the cell's detections (its amplitude the largest found, `f_n1` the
/// median of the detections that have one); each cell is placed at its
/// centre speed. A cell resolves what its detections resolve at least.
pub fn cells(detections: &[Detection], step_rpm: f64) -> Vec<Detection> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < detections.len() {
        let cell = (detections[start].speed_rpm / step_rpm).floor();
        let end =
            start + detections[start..].iter().take_while(|d| (d.speed_rpm / step_rpm).floor() == cell).count().max(1);
        let group = &detections[start..end];
        let mut counts: Vec<(Component, usize, f64, f64)> = Vec::new();
        for d in group {
            for &(c, f, a) in &d.components {
                match counts.iter_mut().find(|x| x.0 == c) {
                    Some(x) => {
                        x.1 += 1;
                        if a > x.3 {
                            x.2 = f;
                            x.3 = a;
                        }
                    }
                    None => counts.push((c, 1, f, a)),
                }
            }
        }
        let mut naturals: Vec<f64> = group.iter().filter_map(|d| d.natural_hz).collect();
        naturals.sort_by(f64::total_cmp);
        let mut components: Vec<(Component, f64, f64)> =
            counts.into_iter().filter(|x| 2 * x.1 >= group.len()).map(|x| (x.0, x.2, x.3)).collect();
        let natural_hz = if components.iter().any(|c| c.0 == Component::Natural) {
            naturals.get(naturals.len() / 2).copied()
        } else {
            None
        };
        components.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        out.push(Detection {
            speed_rpm: (cell + 0.5) * step_rpm,
            components,
            natural_hz,
            max_denominator: group.iter().map(|d| d.max_denominator).min().unwrap_or(0),
        });
        start = end;
    }
    out
}

/// Neighbouring speeds with the same set of components.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// First speed of the band, rpm.
    pub from_rpm: f64,
    /// Last speed of the band, rpm.
    pub to_rpm: f64,
    /// Speeds of the grid in the band.
    pub speeds: usize,
    /// The components, ascending in frequency (at the band's mean `f_n1`).
    pub components: Vec<Component>,
    /// Range of `f_n1` over the band, Hz, if present.
    pub natural_hz: Option<(f64, f64)>,
    /// The spectra of the band could not resolve 1X.
    pub unresolved: bool,
}

impl Band {
    /// The components in the paper's notation, comma-separated.
    pub fn label(&self) -> String {
        self.components.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", ")
    }
}

/// Merges neighbouring detections (in the order given: the speed grid) with
/// the same set of components into bands.
pub fn bands(detections: &[Detection]) -> Vec<Band> {
    let mut out: Vec<(Band, BTreeSet<Component>, Vec<f64>)> = Vec::new();
    for d in detections {
        let set = d.set();
        let unresolved = d.max_denominator == 0;
        match out.last_mut() {
            Some((band, last, naturals)) if *last == set && band.unresolved == unresolved => {
                band.to_rpm = d.speed_rpm;
                band.speeds += 1;
                naturals.extend(d.natural_hz.map(|f| f / (d.speed_rpm.abs() / 60.0)));
                if let (Some(f), Some((lo, hi))) = (d.natural_hz, band.natural_hz.as_mut()) {
                    *lo = lo.min(f);
                    *hi = hi.max(f);
                }
            }
            _ => {
                let band = Band {
                    from_rpm: d.speed_rpm,
                    to_rpm: d.speed_rpm,
                    speeds: 1,
                    components: Vec::new(),
                    natural_hz: d.natural_hz.map(|f| (f, f)),
                    unresolved,
                };
                let naturals = d.natural_hz.map(|f| vec![f / (d.speed_rpm.abs() / 60.0)]).unwrap_or_default();
                out.push((band, set, naturals));
            }
        }
    }
    out.into_iter()
        .map(|(mut band, set, naturals)| {
            let ratio = if naturals.is_empty() { 0.0 } else { naturals.iter().sum::<f64>() / naturals.len() as f64 };
            let mut c: Vec<Component> = set.into_iter().collect();
            c.sort_by(|a, b| a.ratio(ratio).total_cmp(&b.ratio(ratio)).then(a.cmp(b)));
            band.components = c;
            band
        })
        .collect()
}

/// The bands as a table in the paper's form: speed range, components (and
/// the range of `f_n1`).
pub fn table(bands: &[Band]) -> String {
    let mut out = format!("{:<15} frequency components\n", "speed (rpm)");
    for b in bands {
        let range =
            if b.speeds == 1 { format!("{:.0}", b.from_rpm) } else { format!("{:.0} – {:.0}", b.from_rpm, b.to_rpm) };
        let natural = match b.natural_hz {
            Some((lo, hi)) if (hi - lo).abs() < 1e-9 => format!("   (fn1 = {lo:.1} Hz)"),
            Some((lo, hi)) => format!("   (fn1 = {lo:.1}–{hi:.1} Hz)"),
            None => String::new(),
        };
        let label = if b.unresolved {
            "(not resolved at this speed and resolution)".to_string()
        } else if b.components.is_empty() {
            "-".to_string()
        } else {
            b.label()
        };
        out.push_str(&format!("{range:<15} {label}{natural}\n"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::amplitude_spectrum;
    use std::f64::consts::TAU;

    fn signal(fs: f64, seconds: f64, parts: &[(f64, f64)]) -> Vec<f64> {
        let n = (fs * seconds).round() as usize;
        (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                parts.iter().enumerate().map(|(j, &(a, f))| a * (TAU * f * t + 0.7 * j as f64).sin()).sum::<f64>()
                    + 3e-4
            })
            .collect()
    }

    fn order(k: u32, n: u32) -> Component {
        Component::Order { k, n }
    }

    #[test]
    fn the_order_list_is_every_reduced_fraction_up_to_three() {
        let o = orders();
        // n = 1: 3, n = 2: 3, n = 3: 6, n = 4: 6, n = 5: 12.
        assert_eq!(o.len(), 30);
        assert_eq!(o[0], order(1, 5));
        assert_eq!(*o.last().unwrap(), order(3, 1));
        assert!(!o.contains(&order(2, 4)) && o.contains(&order(3, 4)) && o.contains(&order(14, 5)));
        let names: Vec<String> =
            [order(1, 1), order(3, 1), order(1, 2), Component::Difference].map(|c| c.to_string()).into();
        assert_eq!(names, ["fr", "3fr", "1/2fr", "fr-fn1"]);
    }

    /// 6000 rpm (f_r = 100 Hz): 1X, 2X, ⅓X (off the 1 Hz bins), a natural
    /// frequency at 27.5 Hz with its combinations, and a 3/2X below the
    /// threshold: exactly the known set is found, each at its frequency
    /// and amplitude.
    #[test]
    fn finds_exactly_the_components_put_in() {
        let fs = 3200.0;
        let parts = [
            (10e-6, 100.0),
            (2e-6, 200.0),
            (1.5e-6, 100.0 / 3.0),
            (3e-6, 27.5),
            (0.8e-6, 72.5),
            (0.5e-6, 127.5),
            (0.1e-6, 150.0),
        ];
        let s = amplitude_spectrum(&signal(fs, 2.0, &parts), fs);
        let d = detect(&s, 6000.0, DEFAULT_THRESHOLD);
        let expect: BTreeSet<Component> =
            [order(1, 1), order(2, 1), order(1, 3), Component::Natural, Component::Difference, Component::Sum].into();
        assert_eq!(d.set(), expect, "{d:?}");
        assert!((d.natural_hz.unwrap() - 27.5).abs() <= 0.5);
        for (c, f, a) in &d.components {
            let (want_a, want_f) = parts.iter().copied().find(|p| (p.1 - f).abs() <= 0.5).unwrap();
            // Hann reads an off-bin tone low by at most 15 % (scalloping).
            assert!(*a <= want_a * 1.0001 && *a > 0.84 * want_a, "{c}: {a} vs {want_a}");
            assert!((f - want_f).abs() <= 0.5, "{c} at {f} Hz");
        }
        // The 3/2X line at 1 % is found with a 0.5 % threshold.
        assert!(detect(&s, 6000.0, 0.005).set().contains(&order(3, 2)));
    }

    #[test]
    fn a_pure_synchronous_signal_has_only_fr_even_off_the_bins() {
        let fs = 3200.0;
        for rpm in [1234.5, 3000.0, 8111.0] {
            let s = amplitude_spectrum(&signal(fs, 1.0, &[(5e-5, rpm / 60.0)]), fs);
            let d = detect(&s, rpm, 0.001);
            assert_eq!(d.set(), [order(1, 1)].into(), "{rpm}: {d:?}");
            assert_eq!(d.natural_hz, None);
        }
    }

    #[test]
    fn a_period_five_subharmonic_series_is_named_by_its_orders() {
        // 8000 rpm: the 1/5 series up to 6/5 and 2X.
        let fs = 3200.0;
        let fr = 8000.0 / 60.0;
        let parts: Vec<(f64, f64)> =
            [(1.0, 10e-6), (0.2, 2e-6), (0.4, 1e-6), (0.6, 0.7e-6), (1.2, 0.5e-6), (2.0, 1e-6)]
                .iter()
                .map(|&(r, a)| (a, r * fr))
                .collect();
        // Three seconds: a whole number of revolutions, the fifths on bins.
        let s = amplitude_spectrum(&signal(fs, 3.0, &parts), fs);
        let d = detect(&s, 8000.0, DEFAULT_THRESHOLD);
        let expect: BTreeSet<Component> =
            [order(1, 5), order(2, 5), order(3, 5), order(1, 1), order(6, 5), order(2, 1)].into();
        assert_eq!(d.set(), expect, "{d:?}");
    }

    #[test]
    fn orders_are_looked_for_only_where_they_can_be_told_apart() {
        // 1 Hz bins, tolerance one bin.
        assert_eq!(resolvable_denominator(40.0, 1.0), 5);
        assert_eq!(resolvable_denominator(39.0, 1.0), 4);
        assert_eq!(resolvable_denominator(24.0, 1.0), 4);
        assert_eq!(resolvable_denominator(12.0, 1.0), 3);
        assert_eq!(resolvable_denominator(4.0, 1.0), 2);
        assert_eq!(resolvable_denominator(2.0, 1.0), 1);
        assert_eq!(resolvable_denominator(1.9, 1.0), 0);
        // 900 rpm (15 Hz) with 1 Hz bins: a ⅕X line is not a resolvable
        // order; it is the strongest peak that is none, f_n1.
        let fs = 3200.0;
        let s = amplitude_spectrum(&signal(fs, 1.0, &[(1e-5, 15.0), (1e-6, 3.0)]), fs);
        let d = detect(&s, 900.0, DEFAULT_THRESHOLD);
        assert_eq!(d.max_denominator, 3);
        assert_eq!(d.set(), [order(1, 1), Component::Natural].into(), "{d:?}");
        assert_eq!(d.natural_hz, Some(3.0));
        // Four times the record: fifths are resolved, and it is ⅕X.
        let s = amplitude_spectrum(&signal(fs, 4.0, &[(1e-5, 15.0), (1e-6, 3.0)]), fs);
        let d = detect(&s, 900.0, DEFAULT_THRESHOLD);
        assert_eq!(d.max_denominator, 5);
        assert_eq!(d.set(), [order(1, 5), order(1, 1)].into(), "{d:?}");
    }

    #[test]
    fn cells_keep_what_half_their_detections_hold() {
        let det = |rpm: f64, comps: &[Component], natural: Option<f64>| Detection {
            speed_rpm: rpm,
            components: comps.iter().map(|&c| (c, 0.0, rpm)).collect(),
            natural_hz: natural,
            max_denominator: 5,
        };
        let d = vec![
            det(1010.0, &[order(1, 1)], None),
            det(1100.0, &[order(1, 1), order(2, 1)], None),
            det(1200.0, &[order(1, 1), order(1, 2)], None),
            det(1300.0, &[order(1, 1), Component::Natural], Some(30.0)),
            det(1400.0, &[order(1, 1), Component::Natural], Some(32.0)),
            det(1450.0, &[order(1, 1), Component::Natural], Some(31.0)),
        ];
        let c = cells(&d, 250.0);
        assert_eq!(c.len(), 2);
        // 1000–1250: fr in all three, 2fr and ½fr in one each: fr only.
        assert_eq!((c[0].speed_rpm, c[0].set()), (1125.0, [order(1, 1)].into()));
        assert_eq!(c[0].components[0].2, 1200.0, "the largest amplitude");
        // 1250–1500: fn1 in all three, its median 31 Hz.
        assert_eq!(c[1].set(), [order(1, 1), Component::Natural].into());
        assert_eq!(c[1].natural_hz, Some(31.0));
    }

    #[test]
    fn neighbouring_speeds_with_one_set_merge_into_a_band() {
        let det = |rpm: f64, comps: &[Component], natural: Option<f64>| Detection {
            speed_rpm: rpm,
            components: comps.iter().map(|&c| (c, 0.0, 1.0)).collect(),
            natural_hz: natural,
            max_denominator: 5,
        };
        let sync = [order(1, 1)];
        let whirl = [order(1, 2), order(1, 1)];
        let whip = [Component::Natural, Component::Difference, order(1, 1), Component::Sum];
        let d = vec![
            det(500.0, &sync, None),
            det(750.0, &sync, None),
            det(1000.0, &whirl, None),
            det(1250.0, &sync, None),
            det(1500.0, &whip, Some(27.0)),
            det(1750.0, &whip, Some(28.0)),
        ];
        let b = bands(&d);
        assert_eq!(b.len(), 4);
        assert_eq!((b[0].from_rpm, b[0].to_rpm, b[0].speeds), (500.0, 750.0, 2));
        assert_eq!(b[1].label(), "1/2fr, fr");
        assert_eq!((b[2].from_rpm, b[2].to_rpm), (1250.0, 1250.0));
        assert_eq!(b[3].natural_hz, Some((27.0, 28.0)));
        // Sorted by frequency: fn1 ≈ 1.1 f_r lies above f_r, so f_r − f_n1 is lowest.
        assert_eq!(b[3].label(), "fr-fn1, fr, fn1, fr+fn1");
        let t = table(&b);
        assert!(t.contains("1500 – 1750") && t.contains("fn1 = 27.0–28.0 Hz"), "{t}");
    }
}
