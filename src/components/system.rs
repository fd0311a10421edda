//! A co-simulation system described once: its components (an FMU of the registry and an
//! instance name), the values each is given (by the names of the FMU's own variable table),
//! the connections between them, the communication step and the stop time. `fmu-build` writes
//! the SSP file from it, and [`super::system_run::NativeRun`] runs the very same components in
//! process as a fixed-step master does; both read every name, kind, type and unit from the
//! FMUs' tables, so a misspelt parameter or a connection between different units is refused
//! when the system is built ([`System::check`]), never in a run.
//!
//! The physics stays in `crate::hydraulics`; this is the FMI side of a circuit, as the FMUs are.

use crate::fmi::registry::{Adapter, Row};
use crate::fmi::variables::{Causality, Initial, VarType};

use super::by_identifier;

/// A system that cannot be built or run, with the component and variable it is about.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct SystemError(pub String);

/// A value given to a parameter or to an input's start, of the variable's type.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    /// An Enumeration, by the name of one of its type's items.
    Item(&'static str),
}

/// A component of a system: an FMU of the registry by model identifier.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The instance name (unique in the system).
    pub name: &'static str,
    pub model: &'static str,
    /// The variables the system file lists as connectors: the connected ones and those a run
    /// records.
    pub connectors: Vec<&'static str>,
    /// Parameters and input start values (a system file's parameter bindings).
    pub values: Vec<(&'static str, Value)>,
    /// Start values of outputs with `initial = exact` (a valve's lift), which FMI lets a master
    /// set before initialization but an SSP parameter binding may not carry: a native run
    /// only (a disturbed equilibrium), refused by the SSP writer.
    pub starts: Vec<(&'static str, f64)>,
}

impl Part {
    pub fn new(name: &'static str, model: &'static str, connectors: &[&'static str]) -> Self {
        Self {
            name,
            model,
            connectors: connectors.to_vec(),
            values: Vec::new(),
            starts: Vec::new(),
        }
    }

    /// The part with `variable` set to `value` (a Real).
    pub fn real(mut self, variable: &'static str, value: f64) -> Self {
        self.values.push((variable, Value::Real(value)));
        self
    }

    pub fn integer(mut self, variable: &'static str, value: i32) -> Self {
        self.values.push((variable, Value::Integer(value)));
        self
    }

    /// The part with the Enumeration `variable` set to the item named `item`.
    pub fn item(mut self, variable: &'static str, item: &'static str) -> Self {
        self.values.push((variable, Value::Item(item)));
        self
    }

    pub fn start(mut self, variable: &'static str, value: f64) -> Self {
        self.starts.push((variable, value));
        self
    }

    /// The FMU of the registry.
    pub fn adapter(&self) -> Result<&'static Adapter, SystemError> {
        by_identifier(self.model).ok_or_else(|| {
            SystemError(format!(
                "{}: no FMU {} in the registry",
                self.name, self.model
            ))
        })
    }

    /// The row of `variable` in the FMU's table and its index there.
    pub fn row(&self, variable: &str) -> Result<(usize, Row), SystemError> {
        let rows = (self.adapter()?.rows)();
        rows.iter()
            .position(|r| r.name == variable)
            .map(|i| (i, rows[i]))
            .ok_or_else(|| {
                SystemError(format!(
                    "{}: {} has no variable {variable}",
                    self.name, self.model
                ))
            })
    }

    /// The values checked against the table: each names a parameter or input of the value's
    /// type, an Enumeration an item of its type. As (row index, row, value as the FMU is set:
    /// a Real or an Integer, an item by its value).
    pub fn settings(&self) -> Result<Vec<(usize, Row, Setting)>, SystemError> {
        let mut out = Vec::new();
        for (name, value) in &self.values {
            let (index, row) = self.row(name)?;
            if !matches!(row.causality, Causality::Parameter | Causality::Input) {
                return Err(SystemError(format!(
                    "{}.{name} is not a parameter or input",
                    self.name
                )));
            }
            let setting = match (value, row.ty) {
                (Value::Real(x), VarType::Real) => Setting::Real(*x),
                (Value::Integer(n), VarType::Integer) => Setting::Integer(*n),
                (Value::Item(item), VarType::Enumeration) => {
                    Setting::Integer(self.item_value(name, &row, item)?)
                }
                (Value::Item(_), _) => {
                    return Err(SystemError(format!(
                        "{}.{name} is not an Enumeration",
                        self.name
                    )));
                }
                (_, VarType::Enumeration) => {
                    return Err(SystemError(format!(
                        "{}.{name} is not a {}: give an Enumeration by item name",
                        self.name,
                        match value {
                            Value::Real(_) => "Real",
                            _ => "Integer",
                        }
                    )));
                }
                (_, ty) => {
                    return Err(SystemError(format!(
                        "{}.{name} is an {} variable, given a {}",
                        self.name,
                        ty.name(),
                        match value {
                            Value::Real(_) => "Real",
                            _ => "Integer",
                        }
                    )));
                }
            };
            out.push((index, row, setting));
        }
        for (name, _) in &self.starts {
            let (_, row) = self.row(name)?;
            if row.ty != VarType::Real || row.initial != Initial::Exact {
                return Err(SystemError(format!(
                    "{}.{name} has no start value a master may set (a Real with initial = exact)",
                    self.name
                )));
            }
        }
        Ok(out)
    }

    fn item_value(&self, name: &str, row: &Row, item: &str) -> Result<i32, SystemError> {
        let enumerations = (self.adapter()?.description)().enumerations;
        let ty = enumerations
            .iter()
            .find(|e| Some(e.name) == row.declared_type)
            .ok_or_else(|| SystemError(format!("{}.{name} is not an Enumeration", self.name)))?;
        match ty.items.iter().find(|i| i.name == item) {
            Some(i) => i32::try_from(i.value).map_err(|_| {
                SystemError(format!(
                    "{}.{name} = {item}: item value {} is out of range",
                    self.name, i.value
                ))
            }),
            None => {
                let items: Vec<&str> = ty.items.iter().map(|i| i.name).collect();
                Err(SystemError(format!(
                    "{}.{name} = {item} is not an item of {} ({})",
                    self.name,
                    ty.name,
                    items.join(", ")
                )))
            }
        }
    }

    /// A connector's row: an input, output or parameter of the FMU.
    pub fn connector(&self, variable: &str) -> Result<(usize, Row), SystemError> {
        let (index, row) = self.row(variable)?;
        match row.causality {
            Causality::Input | Causality::Output | Causality::Parameter => Ok((index, row)),
            other => Err(SystemError(format!(
                "{}.{variable}: a {} cannot be a connector",
                self.name,
                other.name()
            ))),
        }
    }
}

/// A value as the FMU is set: Integers and Enumerations through the same setter (FMI 2.0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setting {
    Real(f64),
    Integer(i32),
}

/// An output of one part feeding an input of another, times a factor for a sign convention
/// that differs (an SSP `ssc:LinearTransformation`).
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    pub from: (&'static str, &'static str),
    pub to: (&'static str, &'static str),
    pub factor: Option<f64>,
}

impl Link {
    pub fn new(from: (&'static str, &'static str), to: (&'static str, &'static str)) -> Self {
        Self {
            from,
            to,
            factor: None,
        }
    }

    pub fn scaled(mut self, factor: f64) -> Self {
        self.factor = Some(factor);
        self
    }
}

/// A system and its default experiment (from time 0).
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    pub name: &'static str,
    pub description: &'static str,
    pub parts: Vec<Part>,
    pub links: Vec<Link>,
    /// The communication step (s).
    pub step: f64,
    /// The stop time (s).
    pub stop: f64,
}

impl System {
    pub fn part(&self, name: &str) -> Result<&Part, SystemError> {
        self.parts
            .iter()
            .find(|p| p.name == name)
            .ok_or_else(|| SystemError(format!("{}: no component {name}", self.name)))
    }

    /// Everything a run or a system file needs to hold: unique part names, each part's
    /// connectors and values against its FMU's table, every link from a listed output to a
    /// listed input of the same type and unit, every listed input fed exactly once, a positive
    /// step and stop.
    pub fn check(&self) -> Result<(), SystemError> {
        let err = |m: String| Err(SystemError(format!("{}: {m}", self.name)));
        if !(self.step.is_finite() && self.step > 0.0) {
            return err(format!(
                "communication step {} s is not positive",
                self.step
            ));
        }
        if !(self.stop.is_finite() && self.stop > 0.0) {
            return err(format!("stop time {} s is not positive", self.stop));
        }
        for (i, part) in self.parts.iter().enumerate() {
            if self.parts[..i].iter().any(|p| p.name == part.name) {
                return err(format!("two components are named {}", part.name));
            }
            for name in &part.connectors {
                part.connector(name)?;
            }
            part.settings()?;
        }
        let mut fed: Vec<(&str, &str)> = Vec::new();
        for link in &self.links {
            let end = |(part, var): (&str, &'static str)| -> Result<Row, SystemError> {
                let p = self.part(part)?;
                if !p.connectors.contains(&var) {
                    return Err(SystemError(format!(
                        "{}: {part}.{var} is not a connector of {part}",
                        self.name
                    )));
                }
                Ok(p.connector(var)?.1)
            };
            let (from, to) = (end(link.from)?, end(link.to)?);
            let text = format!(
                "{}.{} → {}.{}",
                link.from.0, link.from.1, link.to.0, link.to.1
            );
            if from.causality != Causality::Output || to.causality != Causality::Input {
                return err(format!(
                    "{text} runs from an {} to an {}: it must run from an output to an input",
                    from.causality.name(),
                    to.causality.name()
                ));
            }
            if from.ty != to.ty || from.declared_type != to.declared_type {
                return err(format!(
                    "{text} joins different types ({} to {})",
                    from.ty.name(),
                    to.ty.name()
                ));
            }
            if from.unit != to.unit {
                return err(format!(
                    "{text} joins different units ({} to {})",
                    from.unit.unwrap_or("none"),
                    to.unit.unwrap_or("none")
                ));
            }
            if link.factor.is_some() && from.ty != VarType::Real {
                return err(format!("{text}: only a Real can be scaled"));
            }
            if fed.contains(&link.to) {
                return err(format!(
                    "input {}.{} is connected twice",
                    link.to.0, link.to.1
                ));
            }
            fed.push(link.to);
        }
        for part in &self.parts {
            for name in &part.connectors {
                if part.connector(name)?.1.causality == Causality::Input
                    && !fed.contains(&(part.name, name))
                {
                    return err(format!("input {}.{name} is not connected", part.name));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line() -> Part {
        Part::new("line", "TlmLine", &[])
    }

    #[test]
    fn a_value_is_checked_against_the_fmu_s_own_table() {
        let s = line().item("port2_sampling", "point").settings().unwrap();
        assert_eq!(s[0].2, Setting::Integer(1));
        let e = |p: Part| p.settings().unwrap_err().0;
        assert_eq!(
            e(line().real("port2_sampling", 1.0)),
            "line.port2_sampling is not a Real: give an Enumeration by item name"
        );
        assert_eq!(
            e(line().item("port1_sampling", "spline")),
            "line.port1_sampling = spline is not an item of Sampling (mean, point)"
        );
        assert_eq!(
            e(line().item("length", "mean")),
            "line.length is not an Enumeration"
        );
        assert_eq!(
            e(line().real("lenght", 2.0)),
            "line: TlmLine has no variable lenght"
        );
        assert_eq!(
            e(line().real("reaches", 2.0)),
            "line.reaches is an Integer variable, given a Real"
        );
        assert_eq!(
            e(line().real("c1", 2.0)),
            "line.c1 is not a parameter or input"
        );
        assert_eq!(
            e(Part::new("x", "NoSuchFmu", &[]).real("a", 1.0)),
            "x: no FMU NoSuchFmu in the registry"
        );
    }

    #[test]
    fn a_link_must_join_an_output_to_an_input_of_the_same_unit_once() {
        let system = |links: Vec<Link>| System {
            name: "S",
            description: "",
            parts: vec![
                Part::new("tank", "Tank", &["c", "zc", "p", "q", "delivered"]),
                Part::new("line", "TlmLine", &["p1", "q1", "c1", "zc", "p2", "q2"]),
            ],
            links,
            step: 1e-3,
            stop: 1.0,
        };
        let good = || {
            vec![
                Link::new(("tank", "p"), ("line", "p1")),
                Link::new(("tank", "q"), ("line", "q1")),
                Link::new(("line", "c1"), ("tank", "c")),
                Link::new(("line", "zc"), ("tank", "zc")),
            ]
        };
        let mut unfed = system(good());
        unfed.parts[1].connectors.truncate(4);
        unfed.check().unwrap();
        let e = |links| system(links).check().unwrap_err().0;
        assert_eq!(e(good()), "S: input line.p2 is not connected");
        let mut links = good();
        links[0] = Link::new(("tank", "delivered"), ("line", "p1"));
        let mut s = system(links);
        s.parts[1].connectors.truncate(4);
        assert_eq!(
            s.check().unwrap_err().0,
            "S: tank.delivered → line.p1 joins different units (m3 to Pa)"
        );
        let mut links = good();
        links[0] = Link::new(("line", "c1"), ("tank", "p"));
        assert!(e(links).contains("runs from an output to an output"));
    }
}
