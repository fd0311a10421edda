//! Native reference runs with exactly the solver options of the FMU's Co-Simulation: in one
//! piece (sampled on a grid), or cut into communication steps as a master does, with the pump
//! flow `q` held constant over each step (as fmpy applies inputs).

use relief_valve::components::relief_valve::sim_options;
use relief_valve::components::relief_valve::variables::{DESCRIPTION, Var, start};
use relief_valve::model::{ReliefValve, State, ValveParams, flight};
use relief_valve::sim::{Event, Mode, Observer, Simulator};

/// One sample: time, state, mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub time: f64,
    pub state: State<3>,
    pub mode: Mode,
}

/// What a run records.
#[derive(Debug, Default)]
pub struct Record {
    pub samples: Vec<Sample>,
    pub events: Vec<Event<3>>,
}

impl Observer<3> for Record {
    fn on_event(&mut self, e: &Event<3>) {
        self.events.push(*e);
    }

    fn on_sample(&mut self, time: f64, state: &State<3>, mode: Mode) {
        self.samples.push(Sample {
            time,
            state: *state,
            mode,
        });
    }
}

/// A reference run.
#[derive(Debug, Clone)]
pub struct Run {
    pub params: ValveParams,
    pub start: State<3>,
    pub rtol: f64,
    pub atol: f64,
    pub t_end: f64,
    /// Sample interval (one piece) or communication step (cut).
    pub dt: f64,
    /// Cut into communication steps of `dt`, sampling after each.
    pub cut: bool,
    /// `(t, q)`: from time t on (at the first step starting at or after it), the pump flow is q.
    pub schedule: Vec<(f64, f64)>,
}

/// The model identifier of the FMU these runs are the reference of.
pub const IDENTIFIER: &str = DESCRIPTION.model_identifier;

impl Default for Run {
    /// The FMU's default experiment with its start values.
    fn default() -> Self {
        let params = ValveParams::default();
        Self {
            start: State::<3>::new(0.0, 0.0, params.delta),
            params,
            rtol: start(Var::Rtol),
            atol: start(Var::Atol),
            t_end: DESCRIPTION.default_experiment.stop_time,
            dt: DESCRIPTION.default_experiment.step_size,
            cut: false,
            schedule: Vec::new(),
        }
    }
}

impl Run {
    pub fn simulate(&self) -> Result<Record, String> {
        let valve = ReliefValve::new(self.params).map_err(|e| e.to_string())?;
        let mut sim = Simulator::new(valve, 0.0, self.start, sim_options(self.rtol, self.atol))
            .map_err(|e| e.to_string())?;
        let mut record = Record::default();
        if !self.cut {
            sim.advance_sampled(self.t_end, self.dt, &mut record)
                .map_err(|e| e.to_string())?;
            return Ok(record);
        }
        // As fmpy's co-simulation loop: next point = start + (n + 1)·dt, clipped to the stop time.
        let mut time = 0.0f64;
        let mut n = 0u64;
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0);
        record.samples.push(Sample {
            time,
            state: *sim.state(),
            mode: sim.mode(),
        });
        while !(time > self.t_end || close(time, self.t_end)) {
            let mut next = (n + 1) as f64 * self.dt;
            if next > self.t_end && !close(next, self.t_end) {
                next = self.t_end;
            }
            if let Some(&(_, q)) = self.schedule.iter().rev().find(|(t, _)| *t <= time) {
                let mut p = *sim.model();
                p.params.q = q;
                sim.set_model(p);
            }
            let h = next - time;
            sim.advance_to(time + h, &mut record)
                .map_err(|e| e.to_string())?;
            time = next;
            n += 1;
            record.samples.push(Sample {
                time,
                state: *sim.state(),
                mode: sim.mode(),
            });
        }
        Ok(record)
    }
}

fn mode_number(mode: Mode) -> i32 {
    match mode {
        Mode::Flight => 0,
        Mode::Stick => 1,
    }
}

/// Samples as CSV: `time,lift,velocity,pressure,valve_flow,mode`.
pub fn samples_csv(samples: &[Sample]) -> String {
    let mut out = String::from("time,lift,velocity,pressure,valve_flow,mode\n");
    for s in samples {
        let y = &s.state;
        out.push_str(&format!(
            "{:e},{:e},{:e},{:e},{:e},{}\n",
            s.time,
            y[0],
            y[1],
            y[2],
            flight::valve_flow(y),
            mode_number(s.mode)
        ));
    }
    out
}

/// Events as CSV: `time,kind,lift,velocity,pressure` (before) and the same after.
pub fn events_csv(events: &[Event<3>]) -> String {
    let mut out = String::from(
        "time,kind,lift_before,velocity_before,pressure_before,lift_after,velocity_after,pressure_after\n",
    );
    for e in events {
        let (b, a) = (&e.before, &e.after);
        out.push_str(&format!(
            "{:e},{},{:e},{:e},{:e},{:e},{:e},{:e}\n",
            e.time,
            e.kind.name(),
            b[0],
            b[1],
            b[2],
            a[0],
            a[1],
            a[2]
        ));
    }
    out
}

/// The reference result of the default experiment: (samples CSV, events CSV).
pub fn default_experiment() -> Result<(String, String), String> {
    let record = Run::default().simulate()?;
    Ok((samples_csv(&record.samples), events_csv(&record.events)))
}
