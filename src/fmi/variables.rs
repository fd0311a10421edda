//! The shape of an FMU's variable table: each model adapter (`crate::components`) declares ONE
//! table of [`Variable`] rows, keyed by its own key enum `K`, the single source of truth for value
//! references, types, causality, variability, start values, units and descriptions, for FMI 2.0
//! and FMI 3.0 alike. Both `modelDescription.xml` files are generated from it
//! ([`super::model_description`]), the instance looks value references up in it, and the adapter
//! binds each row to its physics by key, never by number. Value references are unique across all
//! variables of a table (FMI 3.0 requires it; FMI 2.0 allows it), checked by [`check_table`].

use std::fmt::Debug;

/// What a variable key must be: a plain, comparable, printable value (a fieldless enum).
pub trait Key: Copy + Eq + Debug + Send + 'static {}

impl<T: Copy + Eq + Debug + Send + 'static> Key for T {}

/// The base type of a variable: FMI 2.0 `Real`/`Integer`, FMI 3.0 `Float64`/`Int32`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    /// An enumeration of a declared type (`Variable::declared_type`): FMI 2.0 accesses it as an
    /// Integer, FMI 3.0 as an Int64.
    Enumeration,
}

impl VarType {
    /// The FMI 2.0 element name.
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Enumeration => "Enumeration",
        }
    }

    /// The FMI 3.0 element name.
    pub fn fmi3_name(self) -> &'static str {
        match self {
            VarType::Real => "Float64",
            VarType::Integer => "Int32",
            VarType::Enumeration => "Enumeration",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Local,
    /// A parameter computed from the others at initialization (FMI `calculatedParameter`).
    CalculatedParameter,
    /// Time, the independent variable.
    Independent,
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Independent => "independent",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// No `initial` attribute (FMI 2.0 forbids it for inputs).
    None,
    Exact,
    Calculated,
}

impl Initial {
    pub fn name(self) -> Option<&'static str> {
        match self {
            Initial::None => None,
            Initial::Exact => Some("exact"),
            Initial::Calculated => Some("calculated"),
        }
    }

    /// Whether the variable has a start value an importer may set before initialization.
    pub fn has_start(self) -> bool {
        !matches!(self, Initial::Calculated)
    }
}

/// The role of a variable in the model structure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role<K> {
    /// A parameter or input.
    Known,
    /// A continuous state.
    State,
    /// The derivative of the state with this key.
    Derivative(K),
    /// An output (listed under `ModelStructure/Outputs`).
    Output,
    /// The independent variable (time).
    Independent,
    /// An event indicator (FMI 3.0 `ModelStructure/EventIndicator`), in the order of the
    /// indicator vector.
    EventIndicator,
}

/// One row of a table; `K` is the model's key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable<K: 'static> {
    pub key: K,
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Initial,
    /// The start value (for `Initial::Exact` and inputs).
    pub start: Option<f64>,
    /// The nominal value of a Real (states: the scale an importer's absolute tolerance uses).
    pub nominal: Option<f64>,
    /// The unit of a Real, one of the model's unit definitions (`None`: dimensionless).
    pub unit: Option<&'static str>,
    /// The display unit an importer shows by default (one of the unit's display units).
    pub display_unit: Option<&'static str>,
    /// The declared type (an enumeration type of the model's description).
    pub declared_type: Option<&'static str>,
    pub role: Role<K>,
    /// Variables the value depends on (`ModelStructure` dependencies), by key; `None` means
    /// "depends on everything" (no `dependencies` attribute).
    pub depends_on: Option<&'static [K]>,
    pub description: &'static str,
}

/// The defaults of a row, so each row states only what is particular to it (`..base(key)`).
pub const fn base<K: Copy>(key: K) -> Variable<K> {
    Variable {
        key,
        name: "",
        vr: 0,
        ty: VarType::Real,
        causality: Causality::Local,
        variability: Variability::Continuous,
        initial: Initial::Calculated,
        start: None,
        nominal: None,
        unit: None,
        display_unit: None,
        declared_type: None,
        role: Role::Known,
        depends_on: None,
        description: "",
    }
}

/// Time, the independent variable.
pub const fn time<K: Copy>(key: K, vr: u32) -> Variable<K> {
    Variable {
        name: "time",
        vr,
        causality: Causality::Independent,
        initial: Initial::None,
        role: Role::Independent,
        description: "simulation time",
        ..base(key)
    }
}

/// A fixed parameter with a start value.
pub const fn parameter<K: Copy>(
    key: K,
    name: &'static str,
    vr: u32,
    start: f64,
    description: &'static str,
) -> Variable<K> {
    Variable {
        name,
        vr,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Initial::Exact,
        start: Some(start),
        description,
        ..base(key)
    }
}

/// A parameter computed from the others (`causality="calculatedParameter"`).
pub const fn calculated_parameter<K: Copy>(
    key: K,
    name: &'static str,
    vr: u32,
    description: &'static str,
) -> Variable<K> {
    Variable {
        name,
        vr,
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        initial: Initial::Calculated,
        description,
        ..base(key)
    }
}

/// A continuous input with a start value.
pub const fn input<K: Copy>(
    key: K,
    name: &'static str,
    vr: u32,
    start: f64,
    description: &'static str,
) -> Variable<K> {
    Variable {
        name,
        vr,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: Initial::None,
        start: Some(start),
        description,
        ..base(key)
    }
}

/// A continuous state with its start and nominal values.
pub const fn state<K: Copy>(
    key: K,
    name: &'static str,
    vr: u32,
    start: f64,
    nominal: f64,
    description: &'static str,
) -> Variable<K> {
    Variable {
        name,
        vr,
        initial: Initial::Exact,
        start: Some(start),
        nominal: Some(nominal),
        role: Role::State,
        description,
        ..base(key)
    }
}

/// The derivative of the state `of`.
pub const fn derivative<K: Copy>(
    key: K,
    of: K,
    name: &'static str,
    vr: u32,
    nominal: f64,
    depends_on: &'static [K],
    description: &'static str,
) -> Variable<K> {
    Variable {
        name,
        vr,
        nominal: Some(nominal),
        role: Role::Derivative(of),
        depends_on: Some(depends_on),
        description,
        ..base(key)
    }
}

/// A continuous output.
pub const fn output<K: Copy>(
    key: K,
    name: &'static str,
    vr: u32,
    depends_on: &'static [K],
    description: &'static str,
) -> Variable<K> {
    Variable {
        name,
        vr,
        causality: Causality::Output,
        role: Role::Output,
        depends_on: Some(depends_on),
        description,
        ..base(key)
    }
}

/// A discrete Integer output (a counter).
pub const fn counter<K: Copy>(
    key: K,
    name: &'static str,
    vr: u32,
    description: &'static str,
) -> Variable<K> {
    Variable {
        name,
        vr,
        ty: VarType::Integer,
        causality: Causality::Output,
        variability: Variability::Discrete,
        role: Role::Output,
        description,
        ..base(key)
    }
}

/// A discrete enumeration output of a declared type.
pub const fn enumeration<K: Copy>(
    key: K,
    name: &'static str,
    vr: u32,
    declared_type: &'static str,
    description: &'static str,
) -> Variable<K> {
    Variable {
        ty: VarType::Enumeration,
        declared_type: Some(declared_type),
        ..counter(key, name, vr, description)
    }
}

/// An event indicator (Model Exchange; FMI 3.0 lists it in the model structure).
pub const fn event_indicator<K: Copy>(
    key: K,
    name: &'static str,
    vr: u32,
    description: &'static str,
) -> Variable<K> {
    Variable {
        name,
        vr,
        role: Role::EventIndicator,
        description,
        ..base(key)
    }
}

/// A row with a unit (and optionally the display unit an importer shows by default).
pub const fn with_unit<K: Copy>(
    v: Variable<K>,
    unit: &'static str,
    display_unit: Option<&'static str>,
) -> Variable<K> {
    Variable {
        unit: Some(unit),
        display_unit,
        ..v
    }
}

/// A continuous state that is also an output (as the Reference FMUs' bouncing ball's height).
pub const fn output_state<K: Copy>(
    key: K,
    name: &'static str,
    vr: u32,
    start: f64,
    nominal: f64,
    description: &'static str,
) -> Variable<K> {
    Variable {
        causality: Causality::Output,
        ..state(key, name, vr, start, nominal, description)
    }
}

/// The row of a value reference of a type.
pub fn lookup<K: Key>(
    vars: &'static [Variable<K>],
    ty: VarType,
    vr: u32,
) -> Option<&'static Variable<K>> {
    vars.iter().find(|v| v.ty == ty && v.vr == vr)
}

/// The row of a key (every key has exactly one row; [`check_table`]).
pub fn row<K: Key>(vars: &'static [Variable<K>], key: K) -> Option<&'static Variable<K>> {
    vars.iter().find(|v| v.key == key)
}

/// The start value of a key (0 for a row without one).
pub fn start<K: Key>(vars: &'static [Variable<K>], key: K) -> f64 {
    row(vars, key).and_then(|v| v.start).unwrap_or(0.0)
}

/// The value reference of a key.
pub fn vr<K: Key>(vars: &'static [Variable<K>], key: K) -> Option<u32> {
    row(vars, key).map(|v| v.vr)
}

/// The 1-based index of a key in `ModelVariables`.
pub fn index<K: Key>(vars: &'static [Variable<K>], key: K) -> Option<usize> {
    vars.iter().position(|v| v.key == key).map(|i| i + 1)
}

/// The row of a value reference, whatever its type (value references are unique).
pub fn by_vr<K: Key>(vars: &'static [Variable<K>], vr: u32) -> Option<&'static Variable<K>> {
    vars.iter().find(|v| v.vr == vr)
}

/// The event indicators, in the order of the indicator vector.
pub fn event_indicators<K: Key>(
    vars: &'static [Variable<K>],
) -> impl Iterator<Item = &'static Variable<K>> {
    vars.iter().filter(|v| v.role == Role::EventIndicator)
}

/// The continuous states, in the order of the state vector.
pub fn states<K: Key>(vars: &'static [Variable<K>]) -> impl Iterator<Item = &'static Variable<K>> {
    vars.iter().filter(|v| v.role == Role::State)
}

/// The table's invariants: unique value references, keys and names; derivatives in the order
/// of the states; every Real with a unit or explicitly dimensionless is the adapter's choice,
/// but an enumeration always has a declared type and a display unit always a unit.
pub fn check_table<K: Key>(vars: &'static [Variable<K>]) -> Result<(), String> {
    for (i, a) in vars.iter().enumerate() {
        for b in &vars[i + 1..] {
            if a.vr == b.vr || a.key == b.key || a.name == b.name {
                return Err(format!(
                    "{} and {} share a value reference, key or name",
                    a.name, b.name
                ));
            }
        }
        if (a.ty == VarType::Enumeration) != a.declared_type.is_some() {
            return Err(format!(
                "{}: an enumeration needs a declared type, and only it",
                a.name
            ));
        }
        if a.display_unit.is_some() && a.unit.is_none() {
            return Err(format!("{}: a display unit without a unit", a.name));
        }
        for dep in a.depends_on.unwrap_or(&[]) {
            if row(vars, *dep).is_none() {
                return Err(format!("{} depends on {dep:?}, which has no row", a.name));
            }
        }
    }
    let states: Vec<K> = states(vars).map(|v| v.key).collect();
    let ders: Vec<K> = vars
        .iter()
        .filter_map(|v| match v.role {
            Role::Derivative(of) => Some(of),
            _ => None,
        })
        .collect();
    if states != ders {
        return Err(format!(
            "derivatives {ders:?} do not follow the states {states:?}"
        ));
    }
    Ok(())
}
