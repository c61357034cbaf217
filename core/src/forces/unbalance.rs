//! Mass unbalance of a spinning disc, including the tangential part from
//! angular acceleration.
//!
//! An unbalance `m e` (kg·m) at angle `φ` (the rotor angle, from `x` towards
//! `y`) sits at `e (cos φ, sin φ)` from the shaft centre. Its inertial
//! reaction on the shaft is `-m` times its acceleration relative to the
//! centre:
//!
//! ```text
//!   F = m e ( Ω² cos φ + Ω̇ sin φ ,  Ω² sin φ − Ω̇ cos φ ),   Ω = φ̇.
//! ```

/// Force on the shaft, N, of an unbalance `me` (kg·m) at rotor angle `phi`
/// (rad), speed `speed` (rad/s) and angular acceleration `accel` (rad/s²).
pub fn unbalance_force(me: f64, phi: f64, speed: f64, accel: f64) -> [f64; 2] {
    let (s, c) = libm::sincos(phi);
    unbalance_force_along(me, [c, s], speed, accel)
}

/// [`unbalance_force`] with the unbalance's direction `(cos φ, sin φ)`
/// given, so that the loads and the drive torque of one instant share one
/// `sincos`.
pub fn unbalance_force_along(me: f64, direction: [f64; 2], speed: f64, accel: f64) -> [f64; 2] {
    let [c, s] = direction;
    let w2 = speed * speed;
    [me * (w2 * c + accel * s), me * (w2 * s - accel * c)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Differentiate the unbalance's position twice numerically along a
    /// speed ramp and compare with the closed form.
    #[test]
    fn matches_second_derivative_of_the_unbalance_position() {
        let (me, w0, acc) = (1.0, 300.0, 500.0);
        let phi = |t: f64| w0 * t + 0.5 * acc * t * t;
        let pos = |t: f64| [libm::cos(phi(t)), libm::sin(phi(t))];
        let (t, h) = (0.37, 1e-5);
        for k in 0..2 {
            let accel = (pos(t + h)[k] - 2.0 * pos(t)[k] + pos(t - h)[k]) / (h * h);
            let f = unbalance_force(me, phi(t), w0 + acc * t, acc)[k];
            assert!((f + accel).abs() < 1e-3 * f.abs().max(1.0), "{f} vs {}", -accel);
        }
    }
}
