//! The simulator fed to a monitor ([`crate::monitor`]): what it watches on
//! this rotor, and a step that samples it at every internal step.

use heapless::Vec;

use super::load::BearingForce;
use super::outputs::readings;
use super::{drive, Model, Simulator, StepError};
use crate::layout::{MAX_BEARINGS, MAX_PEDESTALS, MAX_RUBS};
use crate::monitor::{AlarmSettings, Channels, Monitor, MonitorError, Sample};
use crate::state::State;

impl<const N: usize, const H: usize, const NL: usize> Simulator<N, H, NL> {
    /// What a monitor of this rotor watches: its probes, its film
    /// journals (each bearing with an oil film, in the layout's order),
    /// its rubs and its pedestals.
    pub fn channels(&self) -> Channels {
        let model = &self.model;
        let mut clearances = Vec::new();
        for b in &model.load.bearings {
            if let BearingForce::Film(film) = b.law {
                let _ = clearances.push(film.clearance);
            }
        }
        Channels {
            probes: model.layout.probes.len(),
            clearances,
            rubs: model.layout.rubs.len(),
            pedestals: model.load.supports.len(),
        }
    }

    /// A monitor of this rotor over windows of `window` revolutions with
    /// the alarms `settings`, its first sample the present state.
    pub fn monitor<const C: usize, const R: usize>(
        &self,
        window: usize,
        settings: AlarmSettings,
    ) -> Result<Monitor<C, R>, MonitorError> {
        let mut slot = None;
        self.monitor_in(&mut slot, window, settings)?;
        Ok(slot.expect("monitor_in fills its slot"))
    }

    /// [`Simulator::monitor`] in place, into `slot` ([`Monitor::new_in`]).
    pub fn monitor_in<'m, const C: usize, const R: usize>(
        &self,
        slot: &'m mut Option<Monitor<C, R>>,
        window: usize,
        settings: AlarmSettings,
    ) -> Result<&'m mut Monitor<C, R>, MonitorError> {
        let monitor = Monitor::new_in(slot, self.channels(), window, settings, self.state.rotor_angle)?;
        sample(&self.model, &self.state, 0.0, 0.0, monitor)?;
        Ok(monitor)
    }

    /// Starts `monitor` (this rotor's) again from the present state, in
    /// place: what [`Simulator::monitor`] would build with its window and
    /// settings, without a monitor-sized value on the stack.
    pub fn start_monitor<const C: usize, const R: usize>(
        &self,
        monitor: &mut Monitor<C, R>,
    ) -> Result<(), MonitorError> {
        if *monitor.channels() != self.channels() {
            return Err(MonitorError::Sample);
        }
        monitor.restart(self.state.rotor_angle);
        sample(&self.model, &self.state, 0.0, 0.0, monitor)
    }

    /// [`Simulator::step`], the monitor sampling every internal step. On
    /// an error the state is left as it was and the monitor starts again
    /// from it (its samples since would belong to a motion that did not
    /// happen).
    pub fn step_monitored<const C: usize, const R: usize>(
        &mut self,
        interval: f64,
        speed: f64,
        monitor: &mut Monitor<C, R>,
    ) -> Result<(), StepError> {
        if *monitor.channels() != self.channels() {
            return Err(StepError::Monitor(MonitorError::Sample));
        }
        let Self { model, engine, state, last_stats, .. } = self;
        let result = drive::<N, H, NL>(
            model,
            engine,
            state,
            last_stats,
            interval,
            speed,
            Some(&mut |m, s, h, turned| {
                // (the channels match: a sample cannot be refused)
                let _ = sample(m, s, h, turned, monitor);
            }),
        );
        if result.is_err() {
            // (the channels match, checked above)
            let _ = self.start_monitor(monitor);
        }
        result
    }

    /// [`Simulator::step_from`], the monitor sampling every internal step
    /// ([`Simulator::step_monitored`]).
    pub fn step_from_monitored<const C: usize, const R: usize>(
        &mut self,
        interval: f64,
        start_speed: f64,
        end_speed: f64,
        monitor: &mut Monitor<C, R>,
    ) -> Result<(), StepError> {
        self.jump_then(interval, start_speed, |sim| sim.step_monitored(interval, end_speed, monitor))
    }
}

/// Samples `state` of `model` into `monitor`: the step was `h` s long and
/// turned the rotor by `turned` rad.
fn sample<const N: usize, const H: usize, const C: usize, const R: usize>(
    model: &Model<H>,
    state: &State<N>,
    h: f64,
    turned: f64,
    monitor: &mut Monitor<C, R>,
) -> Result<(), MonitorError> {
    let r = readings(model, state);
    let u = &state.kinematics.displacement;
    let mut journals: Vec<[f64; 2], MAX_BEARINGS> = Vec::new();
    for b in &model.load.bearings {
        if let BearingForce::Film(_) = b.law {
            let (j, p) = (b.journal, b.housing);
            let housing = p.map_or([0.0; 2], |p| [u[p], u[p + 1]]);
            let _ = journals.push([u[j] - housing[0], u[j + 1] - housing[1]]);
        }
    }
    let mut lifted: Vec<bool, MAX_PEDESTALS> = Vec::new();
    for j in 0..model.load.supports.len() {
        let _ = lifted.push(u[model.load.pedestal_base + 2 * j + 1] > 0.0);
    }
    let contacts: Vec<bool, MAX_RUBS> = r.rub_contact;
    monitor.sample(&Sample {
        time_step: h,
        angle_step: turned,
        probes: &r.probes,
        journals: &journals,
        contacts: &contacts,
        lifted: &lifted,
    })
}
