//! The FMU's variables: ONE declarative table, the single source of truth for value references,
//! types, causality, variability, start values and descriptions, for FMI 2.0 and FMI 3.0 alike.
//! Both `modelDescription.xml` files are generated from it ([`super::model_description`]), the C
//! ABIs look value references up in it, and the valve binds each row to its physics by [`Var`],
//! never by number. Value references are unique across all variables (FMI 3.0 requires it;
//! FMI 2.0 allows it), so one number names one variable in both FMUs.

use crate::model::ValveParams;
use crate::solver::Tolerances;

/// The base type of a variable: FMI 2.0 `Real`/`Integer`, FMI 3.0 `Float64`/`Int32`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
}

impl VarType {
    /// The FMI 2.0 element name.
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
        }
    }

    /// The FMI 3.0 element name.
    pub fn fmi3_name(self) -> &'static str {
        match self {
            VarType::Real => "Float64",
            VarType::Integer => "Int32",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Local,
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
pub enum Role {
    /// A parameter or input.
    Known,
    /// A continuous state.
    State,
    /// The derivative of the state with this key.
    Derivative(Var),
    /// An output (listed under `ModelStructure/Outputs`).
    Output,
    /// The independent variable (time).
    Independent,
    /// An event indicator (FMI 3.0 `ModelStructure/EventIndicator`), in the order of the
    /// indicator vector.
    EventIndicator,
}

/// Which quantity of the valve a row is: the key the model binds to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Var {
    Time,
    Kappa,
    Beta,
    Delta,
    R,
    BypassTolerance,
    Rtol,
    Atol,
    Q,
    Lift,
    Velocity,
    Pressure,
    DerLift,
    DerVelocity,
    DerPressure,
    ValveFlow,
    Mode,
    ImpactCount,
    BypassCount,
    ReleaseCount,
    ImpactIndicator,
    ReleaseIndicator,
}

/// One row of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub key: Var,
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
    pub role: Role,
    /// Variables the value depends on (`ModelStructure` dependencies), by key; `None` means
    /// "depends on everything" (no `dependencies` attribute).
    pub depends_on: Option<&'static [Var]>,
    pub description: &'static str,
}

/// Defaults of the rows, so each row states only what is particular to it.
const BASE: Variable = Variable {
    key: Var::Kappa,
    name: "",
    vr: 0,
    ty: VarType::Real,
    causality: Causality::Local,
    variability: Variability::Continuous,
    initial: Initial::Calculated,
    start: None,
    nominal: None,
    role: Role::Known,
    depends_on: None,
    description: "",
};

const fn parameter(
    key: Var,
    name: &'static str,
    vr: u32,
    start: f64,
    description: &'static str,
) -> Variable {
    Variable {
        key,
        name,
        vr,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Initial::Exact,
        start: Some(start),
        description,
        ..BASE
    }
}

const fn state(
    key: Var,
    name: &'static str,
    vr: u32,
    start: f64,
    nominal: f64,
    description: &'static str,
) -> Variable {
    Variable {
        key,
        name,
        vr,
        initial: Initial::Exact,
        start: Some(start),
        nominal: Some(nominal),
        role: Role::State,
        description,
        ..BASE
    }
}

const fn derivative(
    key: Var,
    of: Var,
    name: &'static str,
    vr: u32,
    nominal: f64,
    depends_on: &'static [Var],
    description: &'static str,
) -> Variable {
    Variable {
        key,
        name,
        vr,
        nominal: Some(nominal),
        role: Role::Derivative(of),
        depends_on: Some(depends_on),
        description,
        ..BASE
    }
}

const fn counter(key: Var, name: &'static str, vr: u32, description: &'static str) -> Variable {
    Variable {
        key,
        name,
        vr,
        ty: VarType::Integer,
        causality: Causality::Output,
        variability: Variability::Discrete,
        role: Role::Output,
        description,
        ..BASE
    }
}

/// Defaults come from the physics and the solver, where they are written once.
const P: ValveParams = ValveParams::DEFAULT;
const T: Tolerances = Tolerances::DEFAULT;

/// The table. Order is the order of `ModelVariables` (indices in dependencies are 1-based
/// positions in it).
pub const VARIABLES: &[Variable] = &[
    Variable {
        key: Var::Time,
        name: "time",
        vr: 0,
        causality: Causality::Independent,
        initial: Initial::None,
        role: Role::Independent,
        description: "simulation time",
        ..BASE
    },
    parameter(
        Var::Kappa,
        "kappa",
        1,
        P.kappa,
        "viscous damping kappa (>= 0)",
    ),
    parameter(
        Var::Beta,
        "beta",
        2,
        P.beta,
        "system compliance to spring stiffness ratio beta (> 0)",
    ),
    parameter(
        Var::Delta,
        "delta",
        3,
        P.delta,
        "spring precompression when closed delta (> 0)",
    ),
    parameter(
        Var::R,
        "r",
        4,
        P.r,
        "coefficient of restitution at the seat r (0 < r < 1)",
    ),
    parameter(
        Var::BypassTolerance,
        "bypass_tolerance",
        5,
        P.bypass_tolerance,
        "tolerance epsilon of the chatter bypass test (> 0)",
    ),
    parameter(
        Var::Rtol,
        "rtol",
        6,
        T.rtol,
        "relative tolerance of the internal solver (Co-Simulation)",
    ),
    parameter(
        Var::Atol,
        "atol",
        7,
        T.atol,
        "absolute tolerance of the internal solver (Co-Simulation)",
    ),
    Variable {
        key: Var::Q,
        name: "q",
        vr: 8,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: Initial::None,
        start: Some(P.q),
        description: "pump flow rate q (>= 0)",
        ..BASE
    },
    state(
        Var::Lift,
        "lift",
        9,
        0.0,
        0.01,
        "plug displacement above the seat y1 (>= 0)",
    ),
    state(Var::Velocity, "velocity", 10, 0.0, 0.1, "plug velocity y2"),
    state(
        Var::Pressure,
        "pressure",
        11,
        P.delta,
        10.0,
        "system pressure y3 (>= 0); follows delta unless set",
    ),
    derivative(
        Var::DerLift,
        Var::Lift,
        "der(lift)",
        12,
        0.1,
        &[Var::Velocity],
        "lift rate",
    ),
    derivative(
        Var::DerVelocity,
        Var::Velocity,
        "der(velocity)",
        13,
        1.0,
        &[Var::Lift, Var::Velocity, Var::Pressure],
        "plug acceleration",
    ),
    derivative(
        Var::DerPressure,
        Var::Pressure,
        "der(pressure)",
        14,
        1.0,
        &[Var::Q, Var::Lift, Var::Pressure],
        "pressure rate",
    ),
    Variable {
        key: Var::ValveFlow,
        name: "valve_flow",
        vr: 15,
        causality: Causality::Output,
        role: Role::Output,
        nominal: Some(0.01),
        depends_on: Some(&[Var::Lift, Var::Pressure]),
        description: "valve flow lift*sqrt(pressure)",
        ..BASE
    },
    Variable {
        description: "0 = flight (off the seat), 1 = stick (resting on the seat)",
        ..counter(Var::Mode, "mode", 16, "")
    },
    counter(
        Var::ImpactCount,
        "impact_count",
        17,
        "number of ordinary impacts so far",
    ),
    counter(
        Var::BypassCount,
        "bypass_count",
        18,
        "number of chatter bypasses so far",
    ),
    counter(
        Var::ReleaseCount,
        "release_count",
        19,
        "number of releases from the seat so far",
    ),
    Variable {
        key: Var::ImpactIndicator,
        name: "impact_indicator",
        vr: 20,
        role: Role::EventIndicator,
        description: "event indicator of impacts: lift over the last outgoing speed, crosses zero at an impact (flight; 1 in stick)",
        ..BASE
    },
    Variable {
        key: Var::ReleaseIndicator,
        name: "release_indicator",
        vr: 21,
        role: Role::EventIndicator,
        description: "event indicator of the release: the free acceleration, rises through zero at release (stick; -1 in flight)",
        ..BASE
    },
];

/// The row of a value reference of a type.
pub fn lookup(ty: VarType, vr: u32) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.ty == ty && v.vr == vr)
}

/// The row of a key (every key has exactly one row; checked by a test).
pub fn row(key: Var) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.key == key)
}

/// The value reference of a key.
pub fn vr(key: Var) -> Option<u32> {
    row(key).map(|v| v.vr)
}

/// The 1-based index of a key in `ModelVariables`.
pub fn index(key: Var) -> Option<usize> {
    VARIABLES.iter().position(|v| v.key == key).map(|i| i + 1)
}

/// The row of a value reference, whatever its type (value references are unique).
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.vr == vr)
}

/// The event indicators, in the order of the indicator vector.
pub fn event_indicators() -> impl Iterator<Item = &'static Variable> {
    VARIABLES.iter().filter(|v| v.role == Role::EventIndicator)
}

/// The continuous states, in the order of the state vector.
pub fn states() -> impl Iterator<Item = &'static Variable> {
    VARIABLES.iter().filter(|v| v.role == Role::State)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_unique_across_all_variables_and_keys_unique() {
        for (i, a) in VARIABLES.iter().enumerate() {
            for b in &VARIABLES[i + 1..] {
                assert!(
                    a.vr != b.vr,
                    "{} and {} share a value reference",
                    a.name,
                    b.name
                );
                assert_ne!(a.key, b.key, "{} and {} share a key", a.name, b.name);
                assert_ne!(a.name, b.name);
            }
        }
    }

    #[test]
    fn derivatives_follow_the_state_order() {
        let states: Vec<Var> = states().map(|v| v.key).collect();
        let ders: Vec<Var> = VARIABLES
            .iter()
            .filter_map(|v| match v.role {
                Role::Derivative(of) => Some(of),
                _ => None,
            })
            .collect();
        assert_eq!(states, ders);
        assert_eq!(states, [Var::Lift, Var::Velocity, Var::Pressure]);
    }
}
