//! A linear bearing's coefficients between and beyond the speeds of its
//! table, by the rotor file's rule ([`Interpolation`]): the same values as
//! the harness's linear analyses (`rotor::BearingLaw::coefficients_at`),
//! so that a time simulation and `modes` see one bearing.

use super::Coefficients;

/// How a table's coefficients vary with speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Linear between the speeds, the end values held beyond them
    /// (the rotor file's `"linear"`).
    Linear,
    /// Linear between the speeds and the end segments extended beyond
    /// them (ROSS's `"linear"`: scipy's `interp1d`, `fill_value =
    /// "extrapolate"`).
    LinearExtended,
    /// ROSS's `"pchip"`: between the speeds of three or more the cubic
    /// Hermite through the rows with scipy's `PchipInterpolator` slopes
    /// ([`pchip_slope`]), beyond the ends the end value plus the end slope
    /// times the distance; two speeds as [`Interpolation::LinearExtended`].
    Pchip,
}

impl Interpolation {
    /// Its code in a model image.
    pub const fn code(self) -> u8 {
        match self {
            Interpolation::Linear => 0,
            Interpolation::LinearExtended => 1,
            Interpolation::Pchip => 2,
        }
    }

    /// The rule of a code, if it is one.
    pub const fn from_code(code: u8) -> Option<Self> {
        match code {
            0 => Some(Interpolation::Linear),
            1 => Some(Interpolation::LinearExtended),
            2 => Some(Interpolation::Pchip),
            _ => None,
        }
    }
}

/// Entry `e` of a row: `e < 4` the stiffness `[[kxx, kxy], [kyx, kyy]]`
/// row by row, else the damping.
fn entry(c: &Coefficients, e: usize) -> f64 {
    let m = if e < 4 { &c.stiffness } else { &c.damping };
    m[(e / 2) % 2][e % 2]
}

/// The slope d_i of the monotone cubic through the rows (three or more)
/// at row `i`, as scipy's `PchipInterpolator` takes it (Fritsch–Butland):
/// with `h_k = x_{k+1} − x_k` and secants `s_k`, inside `d_i = 0` where
/// `s_{i−1}` and `s_i` differ in sign or one is 0, else
/// `(w₁ + w₂)/d_i = w₁/s_{i−1} + w₂/s_i`, `w₁ = 2h_i + h_{i−1}`,
/// `w₂ = h_i + 2h_{i−1}`; at the ends the three-point formula
/// `((2h₀ + h₁)s₀ − h₀s₁)/(h₀ + h₁)`, 0 if its sign is not `s₀`'s, `3s₀`
/// if `s₀`, `s₁` differ in sign and it exceeds `3|s₀|` (mirrored at the
/// last row).
pub fn pchip_slope(xs: impl Fn(usize) -> f64, ys: impl Fn(usize) -> f64, n: usize, i: usize) -> f64 {
    let h = |k: usize| xs(k + 1) - xs(k);
    let s = |k: usize| (ys(k + 1) - ys(k)) / h(k);
    let edge = |h0: f64, h1: f64, s0: f64, s1: f64| {
        let d = ((2.0 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
        if sign(d) != sign(s0) {
            0.0
        } else if sign(s0) != sign(s1) && libm::fabs(d) > 3.0 * libm::fabs(s0) {
            3.0 * s0
        } else {
            d
        }
    };
    if i == 0 {
        return edge(h(0), h(1), s(0), s(1));
    }
    if i == n - 1 {
        return edge(h(n - 2), h(n - 3), s(n - 2), s(n - 3));
    }
    let (s0, s1) = (s(i - 1), s(i));
    if s0 * s1 > 0.0 {
        let (w1, w2) = (2.0 * h(i) + h(i - 1), h(i) + 2.0 * h(i - 1));
        (w1 + w2) / (w1 / s0 + w2 / s1)
    } else {
        0.0
    }
}

/// numpy's sign: 0 for 0.
fn sign(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// The coefficients of a table (ascending in speed, one row or more) at
/// `speed` (rad/s) by `rule`.
pub fn coefficients_in(table: &[Coefficients], rule: Interpolation, speed: f64) -> Coefficients {
    let n = table.len();
    let (first, last) = (table[0], table[n - 1]);
    if n == 1 || (rule == Interpolation::Linear && speed <= first.speed) {
        return Coefficients { speed, ..first };
    }
    if rule == Interpolation::Linear && speed >= last.speed {
        return Coefficients { speed, ..last };
    }
    // The interval: the first whose upper speed is at or above `speed`
    // (the end ones beyond the table).
    let mut k = 0;
    while k < n - 2 && table[k + 1].speed < speed {
        k += 1;
    }
    let x = |i: usize| table[i].speed;
    let value = |e: usize| {
        let y = |i: usize| entry(&table[i], e);
        let (h, secant) = (x(k + 1) - x(k), (y(k + 1) - y(k)) / (x(k + 1) - x(k)));
        if rule == Interpolation::Linear {
            // (as the time step always took it: bit for bit the same runs)
            return y(k) + (speed - x(k)) / h * (y(k + 1) - y(k));
        }
        if rule == Interpolation::LinearExtended || n == 2 {
            return y(k) + (speed - x(k)) * secant;
        }
        let slope = |i: usize| pchip_slope(x, y, n, i);
        if speed < x(0) {
            return y(0) + (speed - x(0)) * slope(0);
        }
        if speed > x(n - 1) {
            return y(n - 1) + (speed - x(n - 1)) * slope(n - 1);
        }
        // The cubic Hermite of the interval.
        let t = (speed - x(k)) / h;
        let (h00, h10) = ((1.0 + 2.0 * t) * (1.0 - t) * (1.0 - t), t * (1.0 - t) * (1.0 - t));
        let (h01, h11) = (t * t * (3.0 - 2.0 * t), t * t * (t - 1.0));
        h00 * y(k) + h10 * h * slope(k) + h01 * y(k + 1) + h11 * h * slope(k + 1)
    };
    let matrix = |base: usize| [[value(base), value(base + 1)], [value(base + 2), value(base + 3)]];
    Coefficients { speed, stiffness: matrix(0), damping: matrix(4) }
}
