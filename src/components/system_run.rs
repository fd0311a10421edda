//! A [`System`] run in process, exactly as the fixed-step (Jacobi) master of
//! `fmu-build/ssp_run.py` runs its system file in fmpy: every FMU is set its values, the start
//! values are passed through the connections once per component (initialisation mode), every
//! FMU is initialized, the connections are passed once more; then at each communication point
//! `t_k = start + k·h` every FMU steps to `t_k + h` with its inputs held, and only then are its
//! outputs copied to the inputs they feed (`factor·value + 0`, as the runner computes it). The
//! calls reach the FMUs' model adapters unchanged ([`crate::fmi::native`]), so this run and the
//! fmpy master compute the same numbers; it is the native reference the engines are compared
//! with, and it owns no equation of its own.

use crate::fmi::native::NativeModel;
use crate::fmi::variables::VarType;

use super::system::{Setting, System, SystemError};

/// A connector resolved to its component and row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Probe {
    part: usize,
    row: usize,
    integer: bool,
}

#[derive(Debug, Clone, Copy)]
struct Wire {
    from: Probe,
    to: Probe,
    factor: f64,
}

/// A system's FMUs coupled in process.
pub struct NativeRun {
    system: System,
    models: Vec<Box<dyn NativeModel>>,
    wires: Vec<Wire>,
    /// Each FMU's own time (where its last step ended).
    clocks: Vec<f64>,
    steps: u64,
    /// The outputs of the last step are not yet passed on (they are, before the next step): a
    /// sample between steps sees what the runner writes, the step's outputs before the exchange.
    pending: bool,
}

impl NativeRun {
    /// The system's FMUs, given their values and initialized, the connections passed.
    pub fn new(system: &System) -> Result<Self, SystemError> {
        system.check()?;
        let mut models = Vec::new();
        for part in &system.parts {
            let mut model = (part.adapter()?.native)();
            let refused = |name: &str, e: crate::fmi::model_interface::ModelError| {
                SystemError(format!("{}.{name}: {}", part.name, e.0))
            };
            for (row, r, setting) in part.settings()? {
                match setting {
                    Setting::Real(x) => model.set_real(row, x),
                    Setting::Integer(n) => model.set_integer(row, n),
                }
                .map_err(|e| refused(r.name, e))?;
            }
            for (name, value) in &part.starts {
                let (row, _) = part.row(name)?;
                model.set_real(row, *value).map_err(|e| refused(name, e))?;
            }
            models.push(model);
        }
        let mut run = Self {
            system: system.clone(),
            models,
            wires: Vec::new(),
            clocks: vec![0.0; system.parts.len()],
            steps: 0,
            pending: false,
        };
        for link in &system.links {
            let wire = Wire {
                from: run.probe(link.from.0, link.from.1)?,
                to: run.probe(link.to.0, link.to.1)?,
                factor: link.factor.unwrap_or(1.0),
            };
            run.wires.push(wire);
        }
        for _ in 0..run.models.len() {
            run.transfer()?;
        }
        for (part, model) in system.parts.iter().zip(run.models.iter_mut()) {
            model
                .initialize(0.0)
                .map_err(|e| SystemError(format!("{}: initialization: {}", part.name, e.0)))?;
        }
        run.transfer()?;
        Ok(run)
    }

    pub fn system(&self) -> &System {
        &self.system
    }

    /// The time of the last communication point.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.system.step
    }

    pub fn step_size(&self) -> f64 {
        self.system.step
    }

    /// A variable of a component, to [`read`](Self::read) it fast at every sample.
    pub fn probe(&self, part: &str, variable: &str) -> Result<Probe, SystemError> {
        let index = self
            .system
            .parts
            .iter()
            .position(|p| p.name == part)
            .ok_or_else(|| SystemError(format!("{}: no component {part}", self.system.name)))?;
        let (row, r) = self.system.parts[index].row(variable)?;
        Ok(Probe {
            part: index,
            row,
            integer: r.ty != VarType::Real,
        })
    }

    /// Its value now (an Integer or Enumeration as a number).
    pub fn read(&self, probe: Probe) -> Result<f64, SystemError> {
        let model = &self.models[probe.part];
        let value = if probe.integer {
            model.get_integer(probe.row).map(f64::from)
        } else {
            model.get_real(probe.row)
        };
        value.map_err(|e| {
            SystemError(format!(
                "{}: reading variable {}: {}",
                self.system.parts[probe.part].name, probe.row, e.0
            ))
        })
    }

    /// The value of `part.variable` now.
    pub fn value(&self, part: &str, variable: &str) -> Result<f64, SystemError> {
        self.read(self.probe(part, variable)?)
    }

    /// The model of a component, for a caller that knows its type.
    pub fn model<M: 'static>(&self, part: &str) -> Option<&M> {
        let index = self.system.parts.iter().position(|p| p.name == part)?;
        self.models[index].as_any().downcast_ref()
    }

    /// Every output read first, then every input set (Jacobi).
    fn transfer(&mut self) -> Result<(), SystemError> {
        let mut values = Vec::with_capacity(self.wires.len());
        for wire in &self.wires {
            values.push(self.read(wire.from)?);
        }
        for (wire, value) in self.wires.iter().zip(values) {
            let model = &mut self.models[wire.to.part];
            let set = if wire.to.integer {
                // An integer read as f64 is exact.
                model.set_integer(wire.to.row, value as i32)
            } else {
                model.set_real(wire.to.row, wire.factor * value + 0.0)
            };
            set.map_err(|e| {
                SystemError(format!(
                    "at t = {} s, {}: {}",
                    self.steps as f64 * self.system.step,
                    self.system.parts[wire.to.part].name,
                    e.0
                ))
            })?;
        }
        Ok(())
    }

    /// One communication step.
    pub fn step(&mut self) -> Result<(), SystemError> {
        if self.pending {
            self.transfer()?;
        }
        let t = self.steps as f64 * self.system.step;
        let to = t + self.system.step;
        for (i, model) in self.models.iter_mut().enumerate() {
            // As the FMI instance does: from its own time to the master's point plus the step.
            model.do_step(self.clocks[i], to).map_err(|e| {
                SystemError(format!(
                    "at t = {t} s, {}: {}",
                    self.system.parts[i].name, e.0
                ))
            })?;
            self.clocks[i] = to;
        }
        self.steps += 1;
        self.pending = true;
        Ok(())
    }

    /// Steps until `t_end` (the last step ends at the first communication point at or past it),
    /// showing `each` the start and every step.
    pub fn run_until(
        &mut self,
        t_end: f64,
        mut each: impl FnMut(&Self) -> Result<(), SystemError>,
    ) -> Result<(), SystemError> {
        if !(t_end.is_finite() && t_end > 0.0) {
            return Err(SystemError(format!("end time {t_end} s is not positive")));
        }
        each(self)?;
        while self.time() < t_end * (1.0 - 1e-12) {
            self.step()?;
            each(self)?;
        }
        Ok(())
    }
}
