//! The lossless transmission line of hydraulics.md §4 (TLM), the one component of a circuit that
//! holds a delay:
//!
//! ```text
//! c1(t) = p2(t − T) + Zc·q2(t − T)      c2(t) = p1(t − T) + Zc·q1(t − T)
//! p_i = c_i + Zc·q_i                     T = L/a,  Zc = ρ·a/Ap
//! ```
//!
//! `q_i` is the flow *into* the line at port `i`. The ends of the line solve their own port
//! equations from `c` and `Zc` ([`TlmEnd`]); the line only carries waves.
//!
//! **Sampled form.** A fixed-step (Jacobi) co-simulation master exchanges values once per
//! communication step `h`. An end holds `c` over a step and reports the *step averages* of its
//! port pressure and flow; the wave `w = p̄ + Zc·q̄` it sends is then constant over that step, and
//! the line delays these piecewise-constant waves by exactly `T`. Nothing is interpolated when
//! `T = n·h`; otherwise the delayed interval straddles two steps and their exact mean is taken.
//! Because the averages of step `k` reach the line only at the start of step `k + 1`, and its
//! outputs reach the other end one exchange later, the line can honour the delay only if
//! `T ≥ 2·h`: a longer step is refused, not silently delayed further. The bookkeeping is exactly
//! conservative: what enters and is not yet out is [`Line::stored_volume`].

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::model::DomainError;

/// Relative slack when deciding that `T/h` is a whole number or that a step equals the first
/// one (co-simulation engines count time in integer ticks and convert it to seconds).
const STEP_SLACK: f64 = 1e-9;

/// A pipe: length, inner diameter, wave speed and fluid density (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LineParams {
    /// Length L (m).
    pub length: f64,
    /// Inner diameter (m).
    pub diameter: f64,
    /// Speed of sound in the filled pipe a (m/s).
    pub wave_speed: f64,
    /// Fluid density ρ (kg/m³).
    pub density: f64,
}

impl LineParams {
    /// A 5 m water line of 20 mm bore (delay 4 ms): the defaults of the line FMU.
    pub const DEFAULT: LineParams = LineParams {
        length: 5.0,
        diameter: 0.02,
        wave_speed: 1250.0,
        density: 1000.0,
    };

    pub fn validate(&self) -> Result<(), DomainError> {
        positive("length", self.length)?;
        positive("diameter", self.diameter)?;
        positive("wave_speed", self.wave_speed)?;
        positive("density", self.density)
    }

    /// The flow area Ap = π·d²/4 (m²).
    pub const fn area(&self) -> f64 {
        std::f64::consts::PI * self.diameter * self.diameter / 4.0
    }

    /// The delay T = L/a (s).
    pub const fn delay(&self) -> f64 {
        self.length / self.wave_speed
    }

    /// The characteristic impedance Zc = ρ·a/Ap (Pa·s/m³).
    pub const fn impedance(&self) -> f64 {
        self.density * self.wave_speed / self.area()
    }
}

impl Default for LineParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Refuses anything but a finite positive value, naming it.
pub fn positive(name: &'static str, value: f64) -> Result<(), DomainError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(DomainError {
            name,
            value,
            domain: "a finite number > 0",
        })
    }
}

/// Refuses anything but a finite value, naming it.
pub fn finite(name: &'static str, value: f64) -> Result<(), DomainError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(DomainError {
            name,
            value,
            domain: "a finite number",
        })
    }
}

/// What one port of a line shows over a communication step: the mean pressure (Pa) and the
/// mean flow into the line (m³/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Port {
    pub pressure: f64,
    pub flow: f64,
}

impl Port {
    /// The wave sent into the line, `p + Zc·q`.
    pub fn wave(&self, zc: f64) -> f64 {
        self.pressure + zc * self.flow
    }
}

/// Why an end of a line refused a step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct EndError(pub String);

/// A component at the end of a line: it solves its port equation `p = c + Zc·q` together with
/// its own dynamics, with the wave variable `c` held over a communication step.
pub trait TlmEnd {
    /// The port at the present state for the wave variable `c` (what it shows before a step).
    fn port(&self, c: f64, zc: f64) -> Port;
    /// Advances over a step of length `h` with `c` held; returns the step averages.
    fn advance(&mut self, c: f64, zc: f64, h: f64) -> Result<Port, EndError>;
}

/// Why the line refused a step or a start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LineError {
    #[error(transparent)]
    Domain(#[from] DomainError),
    #[error(
        "communication step {step} s is too long for the line delay T = {delay} s: a fixed-step \
         exchange needs T >= 2·h (the averages of a step reach the line one step later), so use \
         h <= {} s, best T/h a whole number",
        delay / 2.0
    )]
    StepTooLong { step: f64, delay: f64 },
    #[error(
        "communication step {step} s differs from the first step {first} s: the line delays its \
         waves by a whole number of steps and needs a constant step"
    )]
    StepChanged { step: f64, first: f64 },
    #[error(
        "communication step {step} s cannot step a line of {reaches} reaches: the reach time \
         L/(N·a) = {reach_time} s must be a whole number (>= 1) of steps, e.g. h = {reach_time} s"
    )]
    ReachStep {
        step: f64,
        reach_time: f64,
        reaches: usize,
    },
    #[error("port {port}: {name} = {value} is not finite")]
    NotFinite {
        port: usize,
        name: &'static str,
        value: f64,
    },
}

/// Refuses a port report with a pressure or flow that is not finite, naming the port (1 or 2).
pub fn check_ports(ports: &[Port; 2]) -> Result<(), LineError> {
    for (i, port) in ports.iter().enumerate() {
        for (name, value) in [("pressure", port.pressure), ("flow", port.flow)] {
            if !value.is_finite() {
                return Err(LineError::NotFinite {
                    port: i + 1,
                    name,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// What an end reports of a step: its means over the step (exact and conservative), or its
/// values at the end of the step (a component that cannot integrate its flow); the line then
/// takes the trapezoid of successive values as the step's wave, which is second order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Sampling {
    #[default]
    Mean,
    Point,
}

/// A line with its waves in transit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Line {
    params: LineParams,
    zc: f64,
    delay: f64,
    /// The waves entering before the start: the line at rest at its initial pressure and flow.
    history: [f64; 2],
    /// The communication step, fixed by the first step.
    step: Option<f64>,
    /// The delay in steps, `T/h` (snapped to a whole number when it is one).
    delay_steps: f64,
    /// The waves that entered port 1 and port 2 in step `first + j`, oldest first.
    cells: VecDeque<[f64; 2]>,
    first: i64,
    /// Steps taken.
    steps: i64,
    /// The wave variables `c1, c2` for the current step.
    c: [f64; 2],
    sampling: [Sampling; 2],
    /// For a port with point values: the wave at the start of the step last received.
    last_point: [f64; 2],
}

impl Line {
    /// A line at rest at `pressure` (Pa), carrying the uniform flow `flow` (m³/s) from port 1
    /// to port 2.
    pub fn new(params: LineParams, pressure: f64, flow: f64) -> Result<Self, LineError> {
        params.validate()?;
        finite("initial pressure", pressure)?;
        finite("initial flow", flow)?;
        let zc = params.impedance();
        // Port 1 takes in `flow`, port 2 gives it out: q1 = flow, q2 = −flow.
        let history = [pressure + zc * flow, pressure - zc * flow];
        Ok(Self {
            params,
            zc,
            delay: params.delay(),
            history,
            step: None,
            delay_steps: 0.0,
            cells: VecDeque::new(),
            first: 0,
            steps: 0,
            c: [history[1], history[0]],
            sampling: [Sampling::Mean; 2],
            last_point: history,
        })
    }

    /// Says how the end at `port` (0 or 1) reports its steps (before the first step).
    pub fn set_sampling(&mut self, port: usize, sampling: Sampling) {
        if let Some(slot) = self.sampling.get_mut(port) {
            *slot = sampling;
        }
    }

    pub fn params(&self) -> &LineParams {
        &self.params
    }

    /// The characteristic impedance Zc.
    pub fn impedance(&self) -> f64 {
        self.zc
    }

    /// The delay T.
    pub fn delay(&self) -> f64 {
        self.delay
    }

    /// The wave variables `[c1, c2]` the ends hold over the current step.
    pub fn wave_variables(&self) -> [f64; 2] {
        self.c
    }

    /// Checks a step length against the delay and the first step, before anything changes.
    pub fn check_step(&self, h: f64) -> Result<(), LineError> {
        positive("communication step", h)?;
        if let Some(first) = self.step {
            if (h - first).abs() > STEP_SLACK * first {
                return Err(LineError::StepChanged { step: h, first });
            }
        } else if h > self.delay / 2.0 * (1.0 + STEP_SLACK) {
            return Err(LineError::StepTooLong {
                step: h,
                delay: self.delay,
            });
        }
        Ok(())
    }

    /// Takes one communication step of length `h`. `ports` are the ends' averages over the
    /// previous step, or their values at its end (what a master hands over at the start of this
    /// one); at the first step there is no previous step, and they are used only as the start
    /// values of a port with [`Sampling::Point`]. Afterwards [`Line::wave_variables`]
    /// holds the wave variables for the next step.
    pub fn advance(&mut self, h: f64, ports: [Port; 2]) -> Result<(), LineError> {
        self.check_step(h)?;
        // Also at the first step: its ports seed the point-sampled trapezoid, so a NaN there
        // would reach the waves one step later.
        check_ports(&ports)?;
        if self.step.is_none() {
            self.step = Some(h);
            let n = self.delay / h;
            self.delay_steps = if (n - n.round()).abs() <= STEP_SLACK * n {
                n.round()
            } else {
                n
            };
        }
        let waves = [ports[0].wave(self.zc), ports[1].wave(self.zc)];
        if self.steps > 0 {
            let mut cell = waves;
            for ((slot, sampling), last) in
                cell.iter_mut().zip(&self.sampling).zip(&self.last_point)
            {
                if *sampling == Sampling::Point {
                    *slot = 0.5 * (last + *slot);
                }
            }
            self.cells.push_back(cell);
        }
        for ((last, sampling), wave) in self.last_point.iter_mut().zip(&self.sampling).zip(waves) {
            if *sampling == Sampling::Point {
                // At the first step: the end's value at the start.
                *last = wave;
            }
        }
        self.steps += 1;
        // c1 for the next step is the wave that entered port 2 one delay earlier, and vice versa.
        let (from, to) = self.interval_of_step(self.steps);
        self.c = [self.mean(1, from, to), self.mean(0, from, to)];
        self.forget_old_cells();
        Ok(())
    }

    /// The stretch (in steps, step `j` being `[j, j + 1)`) of entering waves that leaves the
    /// line during step `k`.
    fn interval_of_step(&self, k: i64) -> (f64, f64) {
        let from = k as f64 - self.delay_steps;
        (from, from + 1.0)
    }

    /// The wave that entered port `port` during step `j`.
    fn cell(&self, port: usize, j: i64) -> f64 {
        if j < self.first {
            return self.history[port];
        }
        usize::try_from(j - self.first)
            .ok()
            .and_then(|i| self.cells.get(i))
            .map_or(self.history[port], |cell| cell[port])
    }

    /// The integral, in step units, of the wave entering `port` over `[from, to]`. Outside the
    /// stored cells the wave is the history value: that stretch is one term, however many steps
    /// long, so a delay of very many steps (a tiny step) costs no more than the cells held, and
    /// a bound beyond 2^53 steps (where `j + 1 == j`) cannot stall the walk.
    fn integral(&self, port: usize, from: f64, to: f64) -> f64 {
        let first = self.first as f64;
        let end = first + self.cells.len() as f64;
        let mut total = 0.0;
        let mut a = from;
        while a < to {
            let b = if a < first {
                first.min(to)
            } else if a >= end {
                to
            } else {
                (a.floor() + 1.0).min(to)
            };
            total += (b - a) * self.cell(port, a.floor() as i64);
            a = b;
        }
        total
    }

    fn mean(&self, port: usize, from: f64, to: f64) -> f64 {
        self.integral(port, from, to) / (to - from)
    }

    /// Drops the cells that have left the line and are no longer part of its stored volume.
    fn forget_old_cells(&mut self) {
        let keep = ((self.steps - 1) as f64 - self.delay_steps).floor() as i64;
        while self.first < keep && !self.cells.is_empty() {
            self.cells.pop_front();
            self.first += 1;
        }
    }

    /// The end of the last step whose port averages the line has received (s from the start).
    pub fn received_until(&self) -> f64 {
        (self.steps - 1).max(0) as f64 * self.step.unwrap_or(0.0)
    }

    /// The fluid volume stored by compression at [`Line::received_until`] (m³): the waves that
    /// have entered and not yet left, `(1/2Zc)·∫(w1 + w2)` over the last delay. It is
    /// `T·p/Zc = V·p/(ρ·a²)` for a line at rest at pressure p.
    pub fn stored_volume(&self) -> f64 {
        let Some(h) = self.step else {
            return self.delay * (self.history[0] + self.history[1]) / (2.0 * self.zc);
        };
        let to = (self.steps - 1).max(0) as f64;
        let from = to - self.delay_steps;
        let waves = self.integral(0, from, to) + self.integral(1, from, to);
        waves * h / (2.0 * self.zc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(length: f64) -> Line {
        let params = LineParams {
            length,
            ..LineParams::DEFAULT
        };
        Line::new(params, 2e5, 1e-4).unwrap()
    }

    #[test]
    fn at_rest_the_waves_carry_the_initial_pressure_and_flow() {
        let l = line(5.0);
        let zc = l.impedance();
        let [c1, c2] = l.wave_variables();
        // A tank end at 2 bar with c1 gives back q1 = 1e-4, the far end p2 = c2 − Zc·1e-4.
        assert!(((2e5 - c1) / zc - 1e-4).abs() < 1e-15);
        assert!((c2 - zc * 1e-4 - 2e5).abs() < 1e-9);
        // V·p/(ρ·a²)
        let v = l.params().area() * 5.0;
        let expected = v * 2e5 / (1000.0 * 1250.0f64.powi(2));
        assert!((l.stored_volume() - expected).abs() < 1e-12 * expected);
    }

    /// A step of 1e-20 of the delay (a delay beyond 2^53 steps, where walking it step by step
    /// would never end): the stored volume is still that of the line at rest.
    #[test]
    fn a_delay_of_very_many_steps_is_integrated_in_one_stretch() {
        let mut l = line(5.0);
        let expected = l.stored_volume();
        let h = l.params().delay() * 1e-20;
        let ports = [
            Port {
                pressure: 2e5,
                flow: 1e-4,
            },
            Port {
                pressure: 2e5,
                flow: -1e-4,
            },
        ];
        for _ in 0..3 {
            l.advance(h, ports).unwrap();
        }
        assert!((l.stored_volume() - expected).abs() < 1e-12 * expected);
    }

    #[test]
    fn a_step_longer_than_half_the_delay_is_refused_and_changes_nothing() {
        let mut l = line(5.0); // T = 4 ms
        let before = l.clone();
        let err = l.advance(3e-3, [Port::default(); 2]).unwrap_err();
        assert!(matches!(err, LineError::StepTooLong { .. }), "{err}");
        assert!(err.to_string().contains("T >= 2·h"), "{err}");
        assert_eq!(l, before);
        assert!(l.advance(2e-3, [Port::default(); 2]).is_ok());
        let err = l.advance(1e-3, [Port::default(); 2]).unwrap_err();
        assert!(matches!(err, LineError::StepChanged { .. }), "{err}");
    }

    #[test]
    fn bad_parameters_are_named() {
        for (spoil, name) in [
            (
                LineParams {
                    length: -1.0,
                    ..LineParams::DEFAULT
                },
                "length",
            ),
            (
                LineParams {
                    diameter: f64::NAN,
                    ..LineParams::DEFAULT
                },
                "diameter",
            ),
            (
                LineParams {
                    wave_speed: 0.0,
                    ..LineParams::DEFAULT
                },
                "wave_speed",
            ),
        ] {
            let err = Line::new(spoil, 0.0, 0.0).unwrap_err();
            assert!(err.to_string().contains(name), "{err}");
        }
    }

    /// A wave sent in at one port comes out at the other exactly n steps later (T = n·h), and
    /// as the exact mean of two steps when T/h is not whole.
    #[test]
    fn waves_are_delayed_by_exactly_the_delay() {
        for (n, h) in [(2.0, 2e-3), (4.0, 1e-3), (8.0, 5e-4), (2.5, 1.6e-3)] {
            let mut l = line(5.0);
            let zc = l.impedance();
            let sent = |k: i64| 1e5 + 1e3 * (k as f64).powi(2);
            let mut out = Vec::new();
            for k in 0..40i64 {
                // The ports' averages over step k − 1: a wave `sent(k − 1)` into port 1.
                let p = Port {
                    pressure: sent(k - 1) - zc * 1e-4,
                    flow: 1e-4,
                };
                out.push(l.wave_variables()[1]);
                l.advance(h, [p, Port::default()]).unwrap();
            }
            for (k, &c2) in out.iter().enumerate().skip(12) {
                let from = k as f64 - n;
                let j = from.floor();
                let f = from - j;
                let expected = (1.0 - f) * sent(j as i64) + f * sent(j as i64 + 1);
                assert!(
                    (c2 - expected).abs() <= 1e-9 * expected,
                    "n = {n}, step {k}: c2 = {c2}, expected {expected}"
                );
            }
        }
    }
}
