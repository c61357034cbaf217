//! The linear model of any rotor file, full-order or reduced: the shaft
//! with its discs, the pedestals on their supports, the linear bearings'
//! coefficients at the speed, and the oil films linearised about the static
//! equilibrium at that speed (faults off: no rub, every pedestal on its
//! linear support). Its matrices give the damped modes and the Campbell
//! diagram of the rotor (`rotorbed modes|campbell --rotor FILE`).
//!
//! ## Coordinates
//! The shaft's (all `4 × nodes` DOF, or the reduction's boundary
//! translations and modal coordinates), then `x, y` of each pedestal. A
//! bearing acts between its journal's translations and its pedestal's (or
//! the ground): a film with the force `F(x_j − x_p, ẋ_j − ẋ_p, Ω)` of
//! paper eqs. (10)–(12) on the journal and `−F` on the pedestal; a linear
//! bearing with `−K(Ω) (x_j − x_p) − C(Ω) (ẋ_j − ẋ_p)`.
//!
//! ## The static equilibrium
//! `K₀ u = W + F(u)` at zero velocity, by Newton–Raphson on the whole
//! model with the films' analytic tangents, continued in gravity from the
//! weightless rotor (whose equilibrium is the centred one) in ten equal
//! steps so that each Newton starts near its solution, with backtracking
//! on the residual.

use nalgebra::{DMatrix, DVector};
use rotorbed_core::forces::oil_film::ShortBearing;
use rotorbed_core::reduced::rayleigh_coefficients;

use crate::full::FullShaft;
use crate::linear::{whirling_modes, WhirlingMode};
use crate::reduction::Reduction;
use crate::rotor::{BearingLaw, Coefficients, Damping, ProbeAt, Rotor};

/// Full-order or reduced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// Every node's four DOF.
    Full,
    /// The rotor file's Craig-Bampton reduction.
    Reduced,
}

/// `M`, `C`, `G`, `K` of `M ü + (C + Ω G) u̇ + K u = f`.
#[derive(Clone, Debug)]
pub struct Matrices {
    /// Mass.
    pub m: DMatrix<f64>,
    /// Damping.
    pub c: DMatrix<f64>,
    /// Gyroscopic (times Ω in the equations).
    pub g: DMatrix<f64>,
    /// Stiffness.
    pub k: DMatrix<f64>,
}

/// The linear model of a rotor.
#[derive(Clone, Debug)]
pub struct LinearModel {
    rotor: Rotor,
    /// The shaft's matrices in the model's shaft coordinates.
    shaft: Matrices,
    weight_per_g: DVector<f64>,
    /// Index of each shaft node's x in the shaft coordinates (y follows),
    /// `None` for a node the reduction does not keep.
    node_x: Vec<Option<usize>>,
    /// Highest fixed-interface frequency kept, Hz (reduced model).
    pub interface_hz: Option<f64>,
    /// Coordinates of the reduced shaft, or the full one.
    n_shaft: usize,
}

impl LinearModel {
    /// The model of `rotor` of the given order.
    pub fn new(rotor: &Rotor, order: Order) -> Self {
        let full = FullShaft::of(rotor);
        let (alpha, beta) = match rotor.damping {
            Damping::Rayleigh { xi, .. } => {
                let [w1, w2] = full.rayleigh_omega();
                rayleigh_coefficients(xi[0], xi[1], w1, w2)
            }
            Damping::Coefficients { alpha, beta } => (alpha, beta),
        };
        let (m, k, g, ce, weight_per_g, node_x, interface_hz) = match order {
            Order::Full => {
                let node_x = (0..rotor.n_nodes()).map(|n| Some(4 * n)).collect();
                (
                    full.mass.clone(),
                    full.stiffness.clone(),
                    full.gyroscopic.clone(),
                    full.element_damping.clone(),
                    full.weight_per_g.clone(),
                    node_x,
                    None,
                )
            }
            Order::Reduced => {
                let red = Reduction::of_rotor(&full, rotor);
                let boundary = rotor.boundary_nodes();
                let node_x =
                    (0..rotor.n_nodes()).map(|n| boundary.iter().position(|&b| b == n).map(|p| 2 * p)).collect();
                let top = red.interface_frequencies_hz.last().copied();
                (red.mass, red.stiffness, red.gyroscopic, red.element_damping, red.weight_per_g, node_x, top)
            }
        };
        // The Rayleigh pair and the elements' own damping (paper eq. (8)).
        let c = &m * alpha + &k * beta + ce;
        let n_shaft = m.nrows();
        Self { rotor: rotor.clone(), shaft: Matrices { m, c, g, k }, weight_per_g, node_x, interface_hz, n_shaft }
    }

    /// The highest frequency the reduction resolves, Hz: a quarter of the
    /// highest fixed-interface frequency it keeps (the paper rotor's twelve
    /// modes reach 4.3 kHz; its damped modes on the oil films agree with
    /// the full model's within 0.5 % up to 1.1 kHz, its 1.3 kHz mode at
    /// 5000 rpm by 1.1 %). `None` for the full-order model.
    pub fn resolved_hz(&self) -> Option<f64> {
        self.interface_hz.map(|f| f / 4.0)
    }

    /// Number of coordinates.
    pub fn len(&self) -> usize {
        self.n_shaft + 2 * self.rotor.pedestals.len()
    }

    /// Whether the model has no coordinates (never).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The rotor.
    pub fn rotor(&self) -> &Rotor {
        &self.rotor
    }

    /// Index of the x of shaft node `n` (y follows).
    pub fn node_x(&self, n: usize) -> usize {
        self.node_x[n].expect("bearings, rubs, discs, unbalances and probes are at kept nodes")
    }

    /// Index of the x of pedestal `p` (y follows).
    pub fn pedestal_x(&self, p: usize) -> usize {
        self.n_shaft + 2 * p
    }

    /// The `(x, y)` index pairs of every kept node's translation and every
    /// pedestal, for the whirl of a mode.
    fn translations(&self) -> Vec<(usize, usize)> {
        let mut out: Vec<(usize, usize)> = self.node_x.iter().flatten().map(|&x| (x, x + 1)).collect();
        out.extend((0..self.rotor.pedestals.len()).map(|p| (self.pedestal_x(p), self.pedestal_x(p) + 1)));
        out
    }

    /// Journal and housing indices of a bearing: `(journal x, pedestal x)`.
    fn ends(&self, b: usize) -> (usize, Option<usize>) {
        let bearing = &self.rotor.bearings[b];
        (self.node_x(bearing.node), bearing.pedestal.map(|p| self.pedestal_x(p)))
    }

    /// The matrices without the films: shaft, pedestals on their linear
    /// supports (faults off), linear bearings at `speed` (rad/s).
    pub fn base(&self, speed: f64) -> Matrices {
        let n = self.len();
        let grow = |a: &DMatrix<f64>| {
            let mut out = DMatrix::zeros(n, n);
            out.view_mut((0, 0), (self.n_shaft, self.n_shaft)).copy_from(a);
            out
        };
        let mut out =
            Matrices { m: grow(&self.shaft.m), c: grow(&self.shaft.c), g: grow(&self.shaft.g), k: grow(&self.shaft.k) };
        for (p, ped) in self.rotor.pedestals.iter().enumerate() {
            let i = self.pedestal_x(p);
            for d in 0..2 {
                out.m[(i + d, i + d)] += ped.mass;
                out.c[(i + d, i + d)] += ped.damping[d];
                out.k[(i + d, i + d)] += ped.stiffness[d];
            }
        }
        for b in 0..self.rotor.bearings.len() {
            if let Some(co) = self.rotor.bearings[b].law.coefficients_at(speed) {
                let (j, p) = self.ends(b);
                couple(&mut out.k, j, p, co.stiffness, 1.0);
                couple(&mut out.c, j, p, co.damping, 1.0);
            }
        }
        out
    }

    /// The weight on every coordinate, N, with gravity `gravity` in −y.
    pub fn weight(&self, gravity: f64) -> DVector<f64> {
        let mut w = DVector::zeros(self.len());
        w.rows_mut(0, self.n_shaft).copy_from(&(&self.weight_per_g * gravity));
        for (p, ped) in self.rotor.pedestals.iter().enumerate() {
            w[self.pedestal_x(p) + 1] -= ped.mass * gravity;
        }
        w
    }

    /// The films' forces at `u` (zero velocity) and their stiffness
    /// `−∂F/∂u`, at `speed`.
    fn films(&self, u: &DVector<f64>, speed: f64) -> (DVector<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = self.len();
        let (mut f, mut k, mut c) = (DVector::zeros(n), DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        for (b, bearing) in self.rotor.bearings.iter().enumerate() {
            let BearingLaw::Film(params) = &bearing.law else { continue };
            let film = ShortBearing::from(params);
            let (j, p) = self.ends(b);
            let rel = |d: usize| u[j + d] - p.map_or(0.0, |p| u[p + d]);
            let t = film.force_and_tangent([rel(0), rel(1)], [0.0, 0.0], speed);
            for d in 0..2 {
                f[j + d] += t.force[d];
                if let Some(p) = p {
                    f[p + d] -= t.force[d];
                }
            }
            couple(&mut k, j, p, t.d_position, -1.0);
            couple(&mut c, j, p, t.d_velocity, -1.0);
        }
        (f, k, c)
    }

    /// The static equilibrium at `speed` (rad/s) under `gravity` (m/s²),
    /// faults off; an error when Newton–Raphson does not converge.
    pub fn equilibrium(&self, speed: f64, gravity: f64) -> Result<DVector<f64>, String> {
        let base = self.base(speed);
        let mut u = DVector::zeros(self.len());
        const STAGES: usize = 10;
        for stage in 1..=STAGES {
            let w = self.weight(gravity * stage as f64 / STAGES as f64);
            let residual = |u: &DVector<f64>| {
                let (f, _, _) = self.films(u, speed);
                &base.k * u - &w - f
            };
            let mut r = residual(&u);
            let mut converged = false;
            for _ in 0..100 {
                // Converged when the residual is at the rounding of the
                // largest force in the balance.
                let scale = w.amax().max((&base.k * &u).amax()).max(1e-12);
                if r.amax() <= 1e-9 * scale {
                    converged = true;
                    break;
                }
                let (_, kf, _) = self.films(&u, speed);
                let jac = &base.k + kf;
                let du = jac.lu().solve(&r).ok_or("the static stiffness is singular: is every bearing loaded?")?;
                // Backtracking: halve the step until the residual falls.
                let mut step = 1.0;
                loop {
                    let trial = &u - &du * step;
                    let rt = residual(&trial);
                    if rt.amax() < r.amax() || step < 1e-6 {
                        (u, r) = (trial, rt);
                        break;
                    }
                    step *= 0.5;
                }
            }
            if !converged {
                return Err(format!(
                    "the static equilibrium at {:.1} rpm did not converge (residual {:e} N)",
                    speed * 30.0 / std::f64::consts::PI,
                    r.amax()
                ));
            }
        }
        // A residual at rounding makes no equilibrium of a rotor that is not
        // held statically in some direction (a shaft pivoting about its one
        // bearing with a stiffness): the shaft's stiffness there is zero but
        // for the rounding of its assembly or reduction, and so any
        // displacement along it balances.
        self.held(&u, speed)?;
        Ok(u)
    }

    /// Whether the supports hold the rotor statically at `u`: their
    /// stiffness (the pedestals' springs, the linear bearings' and the films'
    /// tangent; the shaft's apart) on the rigid motions of the shaft (in
    /// each plane a translation and a tilt) and of each pedestal is regular,
    /// to rounding. Its entries are exact sums of the supports' own, so a
    /// direction no support holds gives a singular value at the rounding of
    /// the largest, whatever the shaft's rounding.
    fn held(&self, u: &DVector<f64>, speed: f64) -> Result<(), String> {
        let (n, pedestals) = (self.len(), self.rotor.pedestals.len());
        let (_, mut supports, _) = self.films(u, speed);
        for (p, ped) in self.rotor.pedestals.iter().enumerate() {
            let i = self.pedestal_x(p);
            for d in 0..2 {
                supports[(i + d, i + d)] += ped.stiffness[d];
            }
        }
        for b in 0..self.rotor.bearings.len() {
            if let Some(co) = self.rotor.bearings[b].law.coefficients_at(speed) {
                let (j, p) = self.ends(b);
                couple(&mut supports, j, p, co.stiffness, 1.0);
            }
        }
        // The rigid motions at the kept nodes' translations (the supports
        // act on nothing else), tilts about the shaft's middle per its length.
        let z = self.rotor.node_positions();
        let length = z[z.len() - 1];
        let mut rigid = DMatrix::zeros(n, 4 + 2 * pedestals);
        for (node, x) in self.node_x.iter().enumerate() {
            if let Some(x) = *x {
                let tilt = (z[node] - length / 2.0) / length;
                for d in 0..2 {
                    rigid[(x + d, 2 * d)] = 1.0;
                    rigid[(x + d, 2 * d + 1)] = tilt;
                }
            }
        }
        for p in 0..pedestals {
            for d in 0..2 {
                rigid[(self.pedestal_x(p) + d, 4 + 2 * p + d)] = 1.0;
            }
        }
        let on_rigid = rigid.transpose() * supports * &rigid;
        let sv = on_rigid.singular_values();
        if sv.min() <= 64.0 * f64::EPSILON * sv.max() {
            return Err(format!(
                "the supports do not hold the rotor statically in every direction (their stiffness on the rigid \
                 motions of the shaft and pedestals is singular: {:e} of {:e}); a bearing of damping alone, or \
                 stiff in one direction only?",
                sv.min(),
                sv.max()
            ));
        }
        Ok(())
    }

    /// The force the ground exerts on the rotor and its pedestals at the
    /// displacement `u` (zero velocity), N, `[x, y]`: the films and linear
    /// bearings of the housings on the ground, and each pedestal's support.
    /// At a static equilibrium it balances the weight.
    pub fn ground_reaction(&self, u: &DVector<f64>, speed: f64) -> [f64; 2] {
        let mut out = [0.0; 2];
        for (b, bearing) in self.rotor.bearings.iter().enumerate() {
            let (j, p) = self.ends(b);
            if p.is_some() {
                continue;
            }
            let position = [u[j], u[j + 1]];
            let force = match &bearing.law {
                BearingLaw::Film(params) => ShortBearing::from(params).force(position, [0.0, 0.0], speed),
                BearingLaw::Linear { .. } => {
                    let k = bearing.law.coefficients_at(speed).expect("linear").stiffness;
                    [0, 1].map(|r| -(k[r][0] * position[0] + k[r][1] * position[1]))
                }
            };
            out = [out[0] + force[0], out[1] + force[1]];
        }
        for (p, ped) in self.rotor.pedestals.iter().enumerate() {
            let i = self.pedestal_x(p);
            out = [out[0] - ped.stiffness[0] * u[i], out[1] - ped.stiffness[1] * u[i + 1]];
        }
        out
    }

    /// Each bearing's linear coefficients at `speed` (rad/s), in the
    /// rotor's order: a film's linearised about the static equilibrium
    /// under `gravity` (its tangent at the journal's position relative to
    /// its housing, at rest: `K = −∂F/∂u`, `C = −∂F/∂u̇`), a linear
    /// bearing's from its table.
    pub fn bearing_coefficients(&self, speed: f64, gravity: f64) -> Result<Vec<Coefficients>, String> {
        let u = self.equilibrium(speed, gravity)?;
        let mut out = Vec::new();
        for (b, bearing) in self.rotor.bearings.iter().enumerate() {
            let coefficients = match &bearing.law {
                BearingLaw::Film(params) => {
                    let (j, p) = self.ends(b);
                    let rel = |d: usize| u[j + d] - p.map_or(0.0, |p| u[p + d]);
                    let t = ShortBearing::from(params).force_and_tangent([rel(0), rel(1)], [0.0, 0.0], speed);
                    let minus = |a: [[f64; 2]; 2]| a.map(|row| row.map(|x| -x));
                    Coefficients { speed, stiffness: minus(t.d_position), damping: minus(t.d_velocity) }
                }
                BearingLaw::Linear { .. } => bearing.law.coefficients_at(speed).expect("a linear bearing"),
            };
            out.push(coefficients);
        }
        Ok(out)
    }

    /// The model linearised about its static equilibrium at `speed`: the
    /// films' stiffness and damping added to [`Self::base`].
    pub fn linearized(&self, speed: f64, gravity: f64) -> Result<Matrices, String> {
        let u = self.equilibrium(speed, gravity)?;
        let (_, kf, cf) = self.films(&u, speed);
        let mut out = self.base(speed);
        out.k += kf;
        out.c += cf;
        Ok(out)
    }

    /// The shaft alone on isotropic linear springs of `k` N/m at every
    /// bearing's node, no pedestal (the linear validation cases).
    pub fn on_supports(&self, k: f64) -> Matrices {
        let mut out = self.shaft.clone();
        for b in &self.rotor.bearings {
            let x = self.node_x(b.node);
            out.k[(x, x)] += k;
            out.k[(x + 1, x + 1)] += k;
        }
        out
    }

    /// Damped modes of `matrices` (of this model, or of [`Self::on_supports`])
    /// at `speed`, below `max_hz`, with their whirl read at every kept node.
    pub fn modes(&self, matrices: &Matrices, speed: f64, max_hz: f64, max_damping: f64) -> Vec<WhirlingMode> {
        let n = matrices.m.nrows();
        let pairs: Vec<(usize, usize)> = self.translations().into_iter().filter(|&(_, y)| y < n).collect();
        whirling_modes(&matrices.m, &matrices.c, &matrices.g, &matrices.k, speed, &pairs, max_hz, max_damping)
    }

    /// The `(x, y)` indices a probe reads (the mean of its nodes).
    pub fn probe_indices(&self, probe: usize) -> Vec<usize> {
        match &self.rotor.probes[probe].at {
            ProbeAt::Nodes(nodes) => nodes.iter().map(|&n| self.node_x(n)).collect(),
            ProbeAt::Pedestal(p) => vec![self.pedestal_x(*p)],
        }
    }
}

/// Adds `sign · A` of a 2 × 2 law between `j` (journal x) and `p` (housing
/// x, or the ground): `+A` on (j, j) and (p, p), `−A` on (j, p) and (p, j).
fn couple(out: &mut DMatrix<f64>, j: usize, p: Option<usize>, a: [[f64; 2]; 2], sign: f64) {
    for r in 0..2 {
        for c in 0..2 {
            let v = sign * a[r][c];
            out[(j + r, j + c)] += v;
            if let Some(p) = p {
                out[(p + r, p + c)] += v;
                out[(j + r, p + c)] -= v;
                out[(p + r, j + c)] -= v;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random rotor file (rotorbed-fuzz rotor-files, seed 2, file 778,
    /// reduced): short stiff elements, a film of 2.8 µm clearance, a bearing
    /// of damping alone. The high modes of its full-order model are a
    /// cluster of eigenvalues near zero of the inverse first-order matrix,
    /// on which nalgebra's Schur iteration cycled for ever.
    const DECADES: &str = r#"
[rotor]
name = "decades"

[[material]]
name = "steel"
density = 7940.0
youngs_modulus = 2e11
poisson_ratio = 0.3

[[material]]
name = "Inconel 718"
density = 8074.0
youngs_modulus = 194294344876.5596
shear_modulus = 7.531e10

[[material]]
name = "aluminium"
density = 2800.0
youngs_modulus = 6.8e10
shear_modulus = 2.56e10

[[shaft]]
count = 3
length = 5.5533100724391556e-2
outer_diameter = 0.011994509535982845
material = "steel"

[[shaft]]
count = 5
length = 0.011
outer_diameter = 0.0088
material = "steel"

[[shaft]]
length = 0.067
outer_diameter = 0.011859668725191756
material = "Inconel 718"

[[shaft]]
count = 11
length = 0.007271807688468676
outer_diameter = 0.016
material = "steel"

[[shaft]]
count = 3
length = 0.051
outer_diameter = 0.017
material = "aluminium"

[[shaft]]
length = 0.258
outer_diameter = [2.0974638262446728e-2, 0.018]
material = "aluminium"

[[shaft]]
count = 7
length = 0.16414101267850123
outer_diameter = 0.0147
material = "Inconel 718"

[[disc]]
node = 13
outer_diameter = 6.216086212684164e-2
width = 0.07037
material = "Inconel 718"

[[pedestal]]
name = "housing_3"
mass = 29.67
stiffness = [9522412988.839602, 5.8e9]

[[pedestal]]
name = "housing_4"
mass = 6.81
stiffness = 4.89e6

[[bearing]]
node = 5
type = "film"
length = 0.0057
diameter = 0.011
clearance = 2.77e-6
viscosity = 0.09913198273663194

[[bearing]]
node = 6
type = "linear"
cxx = 1762.8071181566556
cyy = 600.0
pedestal = "housing_3"

[[bearing]]
node = 3
type = "linear"
kxx = 1.62e8
kxy = 8.8e7
kyx = -1.1e8
cxx = 68.04812512861965
cxy = 12.0
cyx = 1.5
cyy = 72.0
pedestal = "housing_4"

[damping]
xi1 = 0.076
xi2 = 0.085
support_stiffness = 7.99e6
"#;

    /// A shaft on one film and one bearing of damping alone: it pivots
    /// about the film. The full model's stiffness is singular in the
    /// pivoting; the reduced model's is singular but for rounding, and its
    /// Newton iteration met a residual at rounding with the free end 5e7 m
    /// off and the supports carrying the weight only to 3e-4 (rotorbed-fuzz
    /// rotor-files, seed 3, file 623). Both are refused.
    #[test]
    fn a_rotor_not_held_in_every_direction_has_no_static_equilibrium() {
        let text = r#"
[rotor]
name = "pivot"
first_node = 0

[[material]]
name = "titanium"
density = 4317.921624242972
youngs_modulus = 1.1144618637397429e11
shear_modulus = 4.158439790073667e10

[[shaft]]
length = 6.488351919511613e-2
outer_diameter = 0.06782037851241318
material = "titanium"

[[disc]]
node = 0
mass = 123.6319793072395
polar_inertia = 2.58058718535785
diametral_inertia = 2.6409565990201815

[[bearing]]
node = 0
type = "film"
length = 0.03514395580668736
diameter = 6.155895417136583e-2
clearance = 2.2665615673372927e-5
viscosity = 0.04315321952042141

[[bearing]]
node = 1
type = "linear"
cxx = 5.236867874866379e3
cyy = 4036.538846478319

[reduction]
modes = 2
"#;
        let rotor = Rotor::from_toml(text, "pivot.toml").unwrap();
        for order in [Order::Full, Order::Reduced] {
            let e = LinearModel::new(&rotor, order).equilibrium(452.72526705386673, 9.81).unwrap_err();
            assert!(e.contains("singular"), "{order:?}: {e}");
        }
    }

    /// The damped modes of both models, at the speed the fuzzer drew: they
    /// are found (`modes` returns), finite, and the full and the reduced
    /// model agree on the lowest.
    #[test]
    fn the_modes_of_a_rotor_spanning_many_decades_are_found() {
        let rotor = Rotor::from_toml(DECADES, "decades.toml").unwrap();
        let speed = 68.39542307880943;
        let lowest: Vec<f64> = [Order::Full, Order::Reduced]
            .into_iter()
            .map(|order| {
                let model = LinearModel::new(&rotor, order);
                let m = model.linearized(speed, 9.81).unwrap();
                let modes = model.modes(&m, speed, 110.0, 0.5);
                assert!(!modes.is_empty());
                assert!(modes.iter().all(|m| m.frequency_hz.is_finite() && m.damping_ratio.is_finite()), "{modes:?}");
                modes[0].frequency_hz
            })
            .collect();
        assert!((lowest[0] - lowest[1]).abs() < 1e-3 * lowest[0], "{lowest:?}");
    }
}
