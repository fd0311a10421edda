//! A pipe with friction by the method of characteristics (hydraulics.md §7): N reaches of
//! length Δx = L/N and travel time Δt = L/(N·a), behind the same TLM port contract as the
//! lossless line ([`super::pipe::TlmLine`]).
//!
//! **Scheme.** Each reach is a lossless delay of Δt carrying the characteristic waves
//! `p + Zc·Q` (C+) and `p − Zc·Q` (C−); the wall friction of a reach is lumped into
//! resistances at the computing sections: `Δx·F` at each of the N − 1 interior sections and
//! `Δx·F/2` at each end, `F(Q)` the friction gradient of [`super::friction`]. At an interior
//! section the arriving waves `a⁺, a⁻` and the resistance give
//!
//! ```text
//! a⁺ − Zc·Q − (a⁻ + Zc·Q) = Δx·F(Q)        (the C+ and C− compatibility equations)
//! ```
//!
//! solved for Q with F linearised at the section's last flow (exact for laminar friction and in
//! a steady flow) and implicit in the unsteady term; the section sends on `p_R + Zc·Q`
//! downstream and `p_L − Zc·Q` upstream, `p_L, p_R` the pressures either side of its
//! resistance. Because a resistance passes the same flow on
//! both sides, the scheme conserves volume exactly; in a steady flow the pressure drop is
//! `Σ Δx·F = L·F(Q)`, Darcy–Weisbach exactly. With friction `none` the sections pass the waves
//! on untouched, and the line is the lossless delay of [`super::line::Line`].
//!
//! **Column separation** (switchable, [`super::cavitation`]): a section whose pressure would
//! fall below the vapour floor is held there while a cavity takes up the flow imbalance, and
//! the cavity collapses in the step whose closing pressure reaches the floor (DVCM).
//!
//! **Ends and steps.** The ends solve their own port equations from `c` and `Zc`; the end's
//! half resistance is folded into `c` with the friction of the end's last reported flow
//! (explicit, as a TLM end must be). The line steps with the communication step h, which must
//! divide Δt (Δt = k·h, k ≥ 1) and satisfy the lossless line's `T ≥ 2h`: then an end's report
//! of step j reaches the first section before it is needed, and the sampled form is that of
//! [`super::line`] (means held over a step, or point values taken as trapezoids).

use serde::{Deserialize, Serialize};

use super::cavitation::{Cavitation, cavity_section};
use super::friction::{FrictionModel, FrictionParams, SteadyFriction, Weighting};
use super::line::{LineError, LineParams, Port, Sampling, check_ports, finite};
use super::pipe::TlmLine;
use crate::model::DomainError;

/// Relative slack when deciding that Δt/h is a whole number (as in `line.rs`).
const STEP_SLACK: f64 = 1e-9;

/// A pipe with friction and reaches.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MocParams {
    pub line: LineParams,
    pub friction: FrictionParams,
    /// The number of reaches N (≥ 1).
    pub reaches: usize,
    /// The vapour-pressure floor at the interior sections (DVCM).
    pub cavitation: Cavitation,
}

impl MocParams {
    pub fn validate(&self) -> Result<(), DomainError> {
        self.line.validate()?;
        self.friction.validate(self.line.diameter)?;
        self.cavitation.validate()?;
        if self.reaches == 0 {
            return Err(DomainError {
                name: "reaches",
                value: 0.0,
                domain: "a whole number >= 1 (-)",
            });
        }
        Ok(())
    }

    /// The travel time of one reach, Δt = L/(N·a) (s).
    pub fn reach_time(&self) -> f64 {
        self.line.delay() / self.reaches as f64
    }

    /// The reach length Δx = L/N (m).
    pub fn reach_length(&self) -> f64 {
        self.line.length / self.reaches as f64
    }
}

/// The unsteady-friction memory of one computing section: the convolution's partial sums
/// `y_k` (m/s) and the velocity they last saw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Memory {
    y: Vec<f64>,
    velocity: f64,
    /// Colebrook's last `1/√f` here (0: none yet), to start the next step's iteration from.
    colebrook: f64,
}

/// The friction of the line at the chosen step, evaluated at a section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Wall {
    model: FrictionModel,
    steady: SteadyFriction,
    area: f64,
    /// `ρ·16ν/d²` (kg/m³/s): the unsteady gradient is it times `Σ y_k`.
    unsteady_gain: f64,
    /// Per term, over one step: `exp(−n_k·Δτ)` and `m_k·(1 − exp(−n_k·Δτ))/(n_k·Δτ)`.
    decay: Vec<f64>,
    jump: Vec<f64>,
    /// `Σ jump`.
    jump_sum: f64,
}

impl Wall {
    fn new(params: &MocParams, h: f64) -> Self {
        let line = &params.line;
        let f = &params.friction;
        let d2 = line.diameter * line.diameter;
        let (decay, jump) = if f.model == FrictionModel::Unsteady {
            let w = Weighting::zielke();
            let dtau = 4.0 * f.viscosity * h / d2;
            w.m.iter()
                .zip(&w.n)
                .map(|(m, n)| {
                    let e = (-n * dtau).exp();
                    (e, m * (-(-n * dtau).exp_m1()) / (n * dtau))
                })
                .unzip()
        } else {
            (Vec::new(), Vec::new())
        };
        Self {
            model: f.model,
            steady: SteadyFriction::new(line.density, line.diameter, f),
            area: line.area(),
            unsteady_gain: line.density * 16.0 * f.viscosity / d2,
            jump_sum: jump.iter().sum(),
            decay,
            jump,
        }
    }

    fn memory(&self, flow: f64) -> Memory {
        Memory {
            y: vec![0.0; self.decay.len()],
            velocity: flow / self.area,
            colebrook: 0.0,
        }
    }

    /// The gradient at flow `q` is `F = slope·q + offset` over this step: the steady part
    /// linearised at the section's last flow, the unsteady part with its memory advanced by the
    /// step (implicit in the new velocity).
    /// The memory is left decayed by the step (`y_k ← e_k·y_k`), for [`Wall::remember`] to
    /// add the new velocity's jump: one pass over the terms each.
    fn linear(&self, memory: &mut Memory, last_flow: f64) -> (f64, f64) {
        let mut slope = self
            .steady
            .resistance_from(last_flow, &mut memory.colebrook);
        let mut offset = 0.0;
        if self.model == FrictionModel::Unsteady {
            let mut carried = 0.0;
            for (y, e) in memory.y.iter_mut().zip(&self.decay) {
                *y *= e;
                carried += *y;
            }
            offset = self.unsteady_gain * (carried - self.jump_sum * memory.velocity);
            slope += self.unsteady_gain * self.jump_sum / self.area;
        }
        (slope, offset)
    }

    /// Advances the memory to the flow `q` at the end of the step: decayed by the step first
    /// (by [`Wall::linear`] at an interior section, here at an end), plus the jump.
    fn remember(&self, memory: &mut Memory, q: f64, decayed: bool) {
        let v = q / self.area;
        let dv = v - memory.velocity;
        if decayed {
            for (y, j) in memory.y.iter_mut().zip(&self.jump) {
                *y += j * dv;
            }
        } else {
            for ((y, e), j) in memory.y.iter_mut().zip(&self.decay).zip(&self.jump) {
                *y = e * *y + j * dv;
            }
        }
        memory.velocity = v;
    }

    /// The gradient at flow `q` with the memory as it stands (for an end, explicit).
    fn gradient(&self, memory: &mut Memory, q: f64) -> f64 {
        let steady = self.steady.resistance_from(q, &mut memory.colebrook) * q;
        if self.model == FrictionModel::Unsteady {
            steady + self.unsteady_gain * memory.y.iter().sum::<f64>()
        } else {
            steady
        }
    }
}

/// The waves in transit in one direction of one reach, by cell (step) number: a ring of
/// `samples + 1` slots, so a section can write the cell `j` while its neighbour still reads
/// `j − samples` of the same ring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Reach {
    slots: Vec<f64>,
}

impl Reach {
    fn slot(&self, cell: i64) -> usize {
        cell.rem_euclid(self.slots.len() as i64) as usize
    }
    fn get(&self, cell: i64) -> f64 {
        self.slots[self.slot(cell)]
    }
    fn set(&mut self, cell: i64, value: f64) {
        let i = self.slot(cell);
        self.slots[i] = value;
    }
    fn sum(&self, from: i64, to: i64) -> f64 {
        (from..=to).map(|cell| self.get(cell)).sum()
    }
}

/// What depends on the communication step, fixed by the first step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Grid {
    h: f64,
    /// Steps per reach, Δt/h.
    samples: i64,
    wall: Wall,
    /// `forward[r]`: C+ waves from section r to r + 1; `backward[r]`: C− waves from r + 1 to r.
    forward: Vec<Reach>,
    backward: Vec<Reach>,
    /// The interior sections 1 … N − 1: last flow and friction memory.
    flow: Vec<f64>,
    memory: Vec<Memory>,
    /// Their vapour cavities (m³) and lowest pressures at the last step (Pa).
    cavity: Vec<f64>,
    pressure: Vec<f64>,
    /// The two ends: last reported flow into the line, memory, and the friction folded into
    /// `c` of the steps `k` (slot `k mod 3`) so that the wave sent back uses the same number.
    end_flow: [f64; 2],
    end_memory: [Memory; 2],
    end_friction: [[f64; 3]; 2],
}

/// A line by the method of characteristics, with its waves and friction memory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MocLine {
    params: MocParams,
    zc: f64,
    initial_pressure: f64,
    initial_flow: f64,
    grid: Option<Grid>,
    steps: i64,
    c: [f64; 2],
    sampling: [Sampling; 2],
    last_point: [Port; 2],
}

impl MocLine {
    /// A line in the steady state of the uniform flow `flow` (m³/s, port 1 to port 2), with
    /// `pressure` (Pa) at port 1 and the friction drop along it.
    pub fn new(params: MocParams, pressure: f64, flow: f64) -> Result<Self, LineError> {
        params.validate()?;
        finite("initial pressure", pressure)?;
        finite("initial flow", flow)?;
        let lowest = pressure - params.line.length * line_gradient(&params, flow).max(0.0);
        let floor = params.cavitation.floor();
        if lowest.min(pressure) < floor {
            return Err(DomainError {
                name: "initial pressure",
                value: lowest.min(pressure),
                domain: "at or above the vapour floor vapour_pressure − outlet_pressure (Pa)",
            }
            .into());
        }
        let zc = params.line.impedance();
        let mut line = Self {
            params,
            zc,
            initial_pressure: pressure,
            initial_flow: flow,
            grid: None,
            steps: 0,
            c: [0.0; 2],
            sampling: [Sampling::Mean; 2],
            last_point: [
                Port { pressure, flow },
                Port {
                    pressure: pressure - params.line.length * line_gradient(&params, flow),
                    flow: -flow,
                },
            ],
        };
        let f = line_gradient(&params, flow);
        let half = 0.5 * params.reach_length() * f;
        let arrivals = line.initial_waves(0);
        line.c = [
            arrivals.1 + half,
            line.initial_waves(params.reaches - 1).0 - half,
        ];
        Ok(line)
    }

    pub fn params(&self) -> &MocParams {
        &self.params
    }

    /// The vapour cavities at the interior sections 1 … N − 1 (m³; empty before the first step).
    pub fn cavities(&self) -> &[f64] {
        self.grid.as_ref().map_or(&[], |g| &g.cavity)
    }

    /// The lowest pressure at each interior section at the last step (Pa; the lower side of
    /// its resistance).
    pub fn section_pressures(&self) -> &[f64] {
        self.grid.as_ref().map_or(&[], |g| &g.pressure)
    }

    /// Their total volume (m³).
    pub fn cavity_volume(&self) -> f64 {
        self.cavities().iter().sum()
    }

    /// The steady waves `(C+, C−)` in reach `r` at the start: its pressure is that at its middle.
    fn initial_waves(&self, r: usize) -> (f64, f64) {
        let f = line_gradient(&self.params, self.initial_flow);
        let p = self.initial_pressure - (r as f64 + 0.5) * self.params.reach_length() * f;
        let z = self.zc * self.initial_flow;
        (p + z, p - z)
    }

    fn grid_for(&self, h: f64) -> Result<Grid, LineError> {
        let reach_time = self.params.reach_time();
        let k = reach_time / h;
        let whole = k.round();
        if whole < 1.0 || (k - whole).abs() > STEP_SLACK * k {
            return Err(LineError::ReachStep {
                step: h,
                reach_time,
                reaches: self.params.reaches,
            });
        }
        let samples = whole as i64;
        let n = self.params.reaches;
        let ring = |r: usize, forward: bool| {
            let (f, b) = self.initial_waves(r);
            Reach {
                slots: vec![if forward { f } else { b }; samples as usize + 1],
            }
        };
        let wall = Wall::new(&self.params, h);
        let q = self.initial_flow;
        let f = line_gradient(&self.params, q);
        let half = 0.5 * self.params.reach_length();
        Ok(Grid {
            h,
            samples,
            forward: (0..n).map(|r| ring(r, true)).collect(),
            backward: (0..n).map(|r| ring(r, false)).collect(),
            flow: vec![q; n - 1],
            memory: vec![wall.memory(q); n - 1],
            cavity: vec![0.0; n - 1],
            pressure: (1..n)
                .map(|i| self.initial_waves(i).0 - self.zc * q)
                .collect(),
            end_flow: [q, -q],
            end_memory: [wall.memory(q), wall.memory(-q)],
            end_friction: [[half * f; 3], [-half * f; 3]],
            wall,
        })
    }

    /// The step averages an end with point values stands for: the trapezoid of successive ones.
    fn received(&mut self, ports: [Port; 2]) -> [Port; 2] {
        let mut out = ports;
        for ((port, sampling), last) in out.iter_mut().zip(&self.sampling).zip(&mut self.last_point)
        {
            if *sampling == Sampling::Point {
                let now = *port;
                port.pressure = 0.5 * (last.pressure + now.pressure);
                port.flow = 0.5 * (last.flow + now.flow);
                *last = now;
            }
        }
        out
    }
}

/// The steady friction gradient of the line at `flow` (0 without friction).
fn line_gradient(params: &MocParams, flow: f64) -> f64 {
    if params.friction.model == FrictionModel::None {
        0.0
    } else {
        SteadyFriction::new(params.line.density, params.line.diameter, &params.friction)
            .gradient(flow)
    }
}

impl TlmLine for MocLine {
    fn impedance(&self) -> f64 {
        self.zc
    }

    fn wave_variables(&self) -> [f64; 2] {
        self.c
    }

    fn check_step(&self, h: f64) -> Result<(), LineError> {
        super::line::positive("communication step", h)?;
        let delay = self.params.line.delay();
        if let Some(grid) = &self.grid {
            if (h - grid.h).abs() > STEP_SLACK * grid.h {
                return Err(LineError::StepChanged {
                    step: h,
                    first: grid.h,
                });
            }
            return Ok(());
        }
        if h > delay / 2.0 * (1.0 + STEP_SLACK) {
            return Err(LineError::StepTooLong { step: h, delay });
        }
        self.grid_for(h).map(|_| ())
    }

    fn advance(&mut self, h: f64, ports: [Port; 2]) -> Result<(), LineError> {
        self.check_step(h)?;
        check_ports(&ports)?;
        if self.grid.is_none() {
            self.grid = Some(self.grid_for(h)?);
        }
        let k = self.steps;
        let ports = if k == 0 {
            // The start values seed the trapezoid of a point-sampled end; nothing is sent.
            for ((last, sampling), port) in
                self.last_point.iter_mut().zip(&self.sampling).zip(ports)
            {
                if *sampling == Sampling::Point {
                    *last = port;
                }
            }
            None
        } else {
            Some(self.received(ports))
        };
        let zc = self.zc;
        let half = 0.5 * self.params.reach_length();
        let dx = self.params.reach_length();
        let n = self.params.reaches;
        let lossless = self.params.friction.model == FrictionModel::None;
        let Some(grid) = self.grid.as_mut() else {
            unreachable!("the grid is set above");
        };
        let s = grid.samples;
        // The ends' reports of step k − 1 enter the line.
        if let Some(ports) = ports {
            let slot = (k - 1).rem_euclid(3) as usize;
            for (end, port) in ports.iter().enumerate() {
                let wave = port.pressure + zc * port.flow - grid.end_friction[end][slot];
                if end == 0 {
                    grid.forward[0].set(k - 1, wave);
                } else {
                    grid.backward[n - 1].set(k - 1, wave);
                }
                if !lossless {
                    grid.wall
                        .remember(&mut grid.end_memory[end], port.flow, false);
                }
                grid.end_flow[end] = port.flow;
            }
        }
        // The interior sections at step k, from the waves sent one reach time earlier. Every
        // ring has s + 1 slots, so the slots of cells k − s and k are the same in all of them.
        let floor = self.params.cavitation.floor();
        let (arriving, sending) = (grid.forward[0].slot(k - s), grid.forward[0].slot(k));
        for i in 1..n {
            let a_plus = grid.forward[i - 1].slots[arriving];
            let a_minus = grid.backward[i].slots[arriving];
            let (ahead, behind, liquid_low, mut q) = if lossless {
                (a_plus, a_minus, 0.5 * (a_plus + a_minus), 0.0)
            } else {
                let (slope, offset) = grid.wall.linear(&mut grid.memory[i - 1], grid.flow[i - 1]);
                let q = (a_plus - a_minus - dx * offset) / (2.0 * zc + dx * slope);
                // The pressures either side of the section's resistance, sent on.
                let (p_left, p_right) = (a_plus - zc * q, a_minus + zc * q);
                (p_right + zc * q, p_left - zc * q, p_left.min(p_right), q)
            };
            grid.pressure[i - 1] = liquid_low;
            let (ahead, behind) = if grid.cavity[i - 1] > 0.0 || liquid_low < floor {
                // Column separation: the section at the floor, or its cavity collapsing (the
                // section's own resistance is bypassed while it holds vapour).
                let (p, ahead, behind, volume) =
                    cavity_section(a_plus, a_minus, grid.cavity[i - 1], floor, zc, grid.h);
                grid.cavity[i - 1] = volume;
                grid.pressure[i - 1] = p;
                // The mean of the flows into and out of the cavity.
                q = (a_plus - a_minus) / (2.0 * zc);
                (ahead, behind)
            } else {
                (ahead, behind)
            };
            if !lossless {
                grid.wall.remember(&mut grid.memory[i - 1], q, true);
                grid.flow[i - 1] = q;
            }
            grid.forward[i].slots[sending] = ahead;
            grid.backward[i - 1].slots[sending] = behind;
        }
        // The wave variables for step k + 1, with each end's half resistance folded in.
        let next = (k + 1).rem_euclid(3) as usize;
        let arrivals = [
            grid.backward[0].get(k + 1 - s),
            grid.forward[n - 1].get(k + 1 - s),
        ];
        for (end, arrival) in arrivals.into_iter().enumerate() {
            let f = if lossless {
                0.0
            } else {
                half * grid
                    .wall
                    .gradient(&mut grid.end_memory[end], grid.end_flow[end])
            };
            grid.end_friction[end][next] = f;
            self.c[end] = arrival + f;
        }
        self.steps += 1;
        Ok(())
    }

    /// The waves sent and not yet taken in by the section (or end) they travel to, as of the
    /// last report received: `h/(2Zc)·Σ(w⁺ + w⁻)`, `V·p/(ρa²)` for a line at rest at p; less
    /// the vapour cavities, which hold no liquid (so what entered the ports is what this grew).
    fn stored_volume(&self) -> f64 {
        let Some(grid) = &self.grid else {
            let n = self.params.reaches;
            let sum: f64 = (0..n)
                .map(|r| {
                    let (f, b) = self.initial_waves(r);
                    f + b
                })
                .sum();
            return self.params.reach_time() * sum / (2.0 * self.zc);
        };
        let n = self.params.reaches;
        let s = grid.samples;
        // After the step k (= steps − 1): interior sections have sent through k, the ends
        // through k − 1; a section takes in what was sent s steps before its own step, an end
        // what its next `c` (step k + 1) does not yet hold.
        let k = self.steps - 1;
        let last_sent = |from_end: bool| if from_end { k - 1 } else { k };
        let last_taken = |by_end: bool| if by_end { k - 1 - s } else { k - s };
        let mut total = 0.0;
        for r in 0..n {
            // forward[r]: sent by section r (an end if r = 0), taken by r + 1 (an end if N).
            total += grid.forward[r].sum(last_taken(r + 1 == n) + 1, last_sent(r == 0));
            // backward[r]: sent by section r + 1, taken by section r.
            total += grid.backward[r].sum(last_taken(r == 0) + 1, last_sent(r + 1 == n));
        }
        total * grid.h / (2.0 * self.zc) - grid.cavity.iter().sum::<f64>()
    }

    fn set_sampling(&mut self, port: usize, sampling: Sampling) {
        if let Some(slot) = self.sampling.get_mut(port) {
            *slot = sampling;
        }
    }
}
