//! The thesis valve FMU's variables (dimensionless, `model.md`): its one table and its
//! description. Defaults come from the physics and the solver, where they are written once.

use crate::components::units::MODE;
use crate::fmi::description::{Capabilities, Description, Experiment};
use crate::fmi::variables::{
    self, Variable, counter, derivative, enumeration, event_indicator, input, parameter, state,
    time,
};
use crate::model::ValveParams;
use crate::solver::Tolerances;

/// Which quantity of the valve a row is: the key the adapter binds to.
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

const P: ValveParams = ValveParams::DEFAULT;
const T: Tolerances = Tolerances::DEFAULT;

/// The table. Order is the order of `ModelVariables` (indices in dependencies are 1-based
/// positions in it).
pub const VARIABLES: &[Variable<Var>] = &[
    time(Var::Time, 0),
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
    input(Var::Q, "q", 8, P.q, "pump flow rate q (>= 0)"),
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
        nominal: Some(0.01),
        ..variables::output(
            Var::ValveFlow,
            "valve_flow",
            15,
            &[Var::Lift, Var::Pressure],
            "valve flow lift*sqrt(pressure)",
        )
    },
    enumeration(
        Var::Mode,
        "mode",
        16,
        MODE.name,
        "flight (off the seat) or stick (resting on the seat)",
    ),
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
    event_indicator(
        Var::ImpactIndicator,
        "impact_indicator",
        20,
        "event indicator of impacts: lift over the last outgoing speed, crosses zero at an impact (flight; 1 in stick)",
    ),
    event_indicator(
        Var::ReleaseIndicator,
        "release_indicator",
        21,
        "event indicator of the release: the free acceleration, rises through zero at release (stick; -1 in flight)",
    ),
];

/// The FMU's description: everything of `modelDescription.xml` that is not a variable.
pub const DESCRIPTION: Description = Description {
    model_name: "ReliefValve",
    model_identifier: "ReliefValve",
    description: "Hybrid pressure relief valve (impacting, chattering) with the Nordmark-Piiroinen chatter bypass",
    capabilities: Capabilities::ALL,
    // Issue 3: 0 → 20 with a step of 1e-3.
    default_experiment: Experiment {
        start_time: 0.0,
        stop_time: 20.0,
        tolerance: 1e-10,
        step_size: 1e-3,
    },
    units: &[],
    enumerations: &[MODE],
};

/// The row of a key.
pub fn row(key: Var) -> Option<&'static Variable<Var>> {
    variables::row(VARIABLES, key)
}

/// The value reference of a key.
pub fn vr(key: Var) -> Option<u32> {
    variables::vr(VARIABLES, key)
}

/// The 1-based index of a key in `ModelVariables`.
pub fn index(key: Var) -> Option<usize> {
    variables::index(VARIABLES, key)
}

/// The start value of a key.
pub fn start(key: Var) -> f64 {
    variables::start(VARIABLES, key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_consistent_and_its_states_are_the_valve_s() {
        assert_eq!(variables::check_table(VARIABLES), Ok(()));
        let states: Vec<Var> = variables::states(VARIABLES).map(|v| v.key).collect();
        assert_eq!(states, [Var::Lift, Var::Velocity, Var::Pressure]);
    }
}
