//! The valve with its first variational equations, as a hybrid model the simulator runs like the
//! valve itself: the state is `(y, M)` with `M = ∂y/∂(y₀, p)` (3 × 4: the three initial states
//! and one parameter `p`). In flight `M' = ∂f/∂y·M + [0 | ∂f/∂p]` (the analytic Jacobian of
//! `model::jacobian`); at every event `M` jumps by the saltation rule of an event `h(y, p) = 0`
//! with reset `G(y, p)`, fields `f⁻` before and `f⁺` after:
//!
//! ```text
//! ∂t/∂(y₀, p) = −(∂h/∂y·M⁻ + [0 | ∂h/∂p]) / (∂h/∂y·f⁻)
//! M⁺          = ∂G/∂y·M⁻ + [0 | ∂G/∂p] + (∂G/∂y·f⁻ − f⁺)·∂t/∂(y₀, p)
//! ```
//!
//! Events: the impact (`h = y1`, `G = (y1, −r·y2, y3)`), the end of chatter entering stick
//! (bypass or settle: `h = y1`, `G = (0, 0, y3)`; the simulator enters stick at the impact with
//! the pre-impact pressure, which is the bypass map of spec §4 followed by stick to the order of
//! the map, so this is the Jacobian of the bypass and stick as the simulator takes them), and
//! the release (`h = y3 − δ`, `G = (0, 0, δ)`). Because the trajectory is the simulator's own,
//! the Jacobian is that of exactly the map the simulator computes.

use nalgebra::{SMatrix, SVector};

use crate::analysis::bifurcation::Param;
use crate::model::{
    DomainError, ReliefValve, State, ValveParams, bypass::BypassVerdict, flight, impact, jacobian,
    stick,
};
use crate::sim::HybridModel;

/// Dimension of the extended state: 3 states and the 3 × 4 sensitivity matrix.
pub const DIM: usize = 15;

/// `∂y/∂(y₀, p)`.
pub type Sensitivity = SMatrix<f64, 3, 4>;

/// The extended state `(y, M)`, `M` stored by columns after `y`.
pub type Extended = SVector<f64, DIM>;

/// Splits an extended state.
pub fn split(s: &Extended) -> (State<3>, Sensitivity) {
    let y = State::<3>::new(s[0], s[1], s[2]);
    let m = Sensitivity::from_iterator(s.iter().skip(3).copied());
    (y, m)
}

/// Joins a state and its sensitivity.
pub fn join(y: &State<3>, m: &Sensitivity) -> Extended {
    Extended::from_iterator(y.iter().chain(m.iter()).copied())
}

/// The start of a sensitivity run: `M = [I | 0]`.
pub fn start(y: &State<3>) -> Extended {
    join(y, &Sensitivity::identity())
}

/// The valve and the parameter whose derivative is carried.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearisedValve {
    pub valve: ReliefValve,
    pub param: Param,
}

/// One event in the saltation form: `∂h/∂y`, `∂h/∂p`, `∂G/∂y`, `∂G/∂p` and the fields.
struct Saltation {
    dh_dy: SMatrix<f64, 1, 3>,
    dh_dp: f64,
    dg_dy: SMatrix<f64, 3, 3>,
    dg_dp: State<3>,
    before: State<3>,
    after: State<3>,
}

impl Saltation {
    fn apply(&self, m: &Sensitivity) -> Sensitivity {
        let mut row = self.dh_dy * m;
        row[3] += self.dh_dp;
        let dt = row * (-1.0 / (self.dh_dy * self.before)[0]);
        let mut out = self.dg_dy * m + (self.dg_dy * self.before - self.after) * dt;
        let mut last = out.column_mut(3);
        last += self.dg_dp;
        out
    }
}

/// The seat `h = y1`.
fn seat() -> SMatrix<f64, 1, 3> {
    SMatrix::<f64, 1, 3>::new(1.0, 0.0, 0.0)
}

impl LinearisedValve {
    pub fn new(params: ValveParams, param: Param) -> Result<Self, DomainError> {
        Ok(Self {
            valve: ReliefValve::new(params)?,
            param,
        })
    }

    fn params(&self) -> &ValveParams {
        &self.valve.params
    }

    /// `∂f/∂p` of the flight field.
    fn flight_dp(&self, y: &State<3>) -> State<3> {
        let p = self.params();
        match self.param {
            Param::Q => jacobian::flight_field_jacobian(p, y).wrt_q,
            Param::Delta => State::<3>::new(0.0, -1.0, 0.0),
            Param::Kappa => State::<3>::new(0.0, -y[1], 0.0),
            Param::R => State::<3>::zeros(),
        }
    }

    /// `∂f/∂p` of the stick field.
    fn stick_dp(&self) -> State<3> {
        match self.param {
            Param::Q => jacobian::stick_field_jacobian(self.params()).wrt_q,
            Param::Delta | Param::Kappa | Param::R => State::<3>::zeros(),
        }
    }

    /// The extended state after the seat event with reset `dg_dy`, `dg_dp` into field `after`.
    fn seat_event(
        &self,
        s: &Extended,
        y_after: State<3>,
        dg_dy: SMatrix<f64, 3, 3>,
        dg_dp: State<3>,
        after: State<3>,
    ) -> Extended {
        let (y, m) = split(s);
        let jump = Saltation {
            dh_dy: seat(),
            dh_dp: 0.0,
            dg_dy,
            dg_dp,
            before: flight::flight_field(self.params(), &y),
            after,
        };
        join(&y_after, &jump.apply(&m))
    }
}

impl HybridModel<DIM> for LinearisedValve {
    fn flight_field(&self, s: &Extended) -> Extended {
        let (y, m) = split(s);
        let p = self.params();
        let mut dm = jacobian::flight_field_jacobian(p, &y).wrt_state * m;
        let mut last = dm.column_mut(3);
        last += self.flight_dp(&y);
        join(&flight::flight_field(p, &y), &dm)
    }

    fn stick_field(&self, _s: &Extended) -> Extended {
        let mut dm = Sensitivity::zeros();
        dm.set_column(3, &self.stick_dp());
        join(&stick::stick_field(self.params()), &dm)
    }

    fn acceleration(&self, s: &Extended) -> f64 {
        flight::acceleration(self.params(), &split(s).0)
    }

    fn impact(&self, s: &Extended) -> Extended {
        let y = split(s).0;
        let r = self.params().r;
        let y_after = impact::impact(r, &y);
        let dg_dy = SMatrix::<f64, 3, 3>::from_diagonal(&State::<3>::new(1.0, -r, 1.0));
        let dg_dp = match self.param {
            Param::R => State::<3>::new(0.0, -y[1], 0.0),
            Param::Q | Param::Delta | Param::Kappa => State::<3>::zeros(),
        };
        let after = flight::flight_field(self.params(), &y_after);
        self.seat_event(s, y_after, dg_dy, dg_dp, after)
    }

    fn bypass(&self, s: &Extended) -> BypassVerdict<DIM> {
        // The decision is the valve's; the simulator then enters stick via `stick_state`.
        match self.valve.bypass(&split(s).0) {
            BypassVerdict::Apply(b) => BypassVerdict::Apply(crate::model::bypass::Bypass {
                chatter_time: b.chatter_time,
                end_state: join(&b.end_state, &Sensitivity::zeros()),
            }),
            BypassVerdict::NotAccumulating => BypassVerdict::NotAccumulating,
            BypassVerdict::WouldLeave => BypassVerdict::WouldLeave,
            BypassVerdict::NotConverged { difference } => {
                BypassVerdict::NotConverged { difference }
            }
        }
    }

    fn stick_state(&self, s: &Extended) -> Extended {
        let y = split(s).0;
        let dg_dy = SMatrix::<f64, 3, 3>::from_diagonal(&State::<3>::new(0.0, 0.0, 1.0));
        let after = stick::stick_field(self.params());
        self.seat_event(s, stick::stick_state(&y), dg_dy, State::<3>::zeros(), after)
    }

    fn release_indicator(&self, s: &Extended) -> f64 {
        stick::release_indicator(self.params(), &split(s).0)
    }

    fn release_state(&self, s: &Extended) -> Extended {
        let (_, m) = split(s);
        let p = self.params();
        let y_after = stick::release_state(p);
        let is_delta = if self.param == Param::Delta { 1.0 } else { 0.0 };
        let jump = Saltation {
            // The indicator is the free acceleration y3 − δ of the plug at rest.
            dh_dy: SMatrix::<f64, 1, 3>::new(0.0, 0.0, 1.0),
            dh_dp: -is_delta,
            dg_dy: SMatrix::<f64, 3, 3>::zeros(),
            dg_dp: State::<3>::new(0.0, 0.0, is_delta),
            before: stick::stick_field(p),
            after: flight::flight_field(p, &y_after),
        };
        join(&y_after, &jump.apply(&m))
    }

    fn check_state(&self, s: &Extended) -> Result<(), DomainError> {
        let (y, m) = split(s);
        self.valve.check_state(&y)?;
        DomainError::require_finite(
            m.iter(),
            "sensitivity",
            "finite (a grazing impact makes it infinite)",
        )
    }
}

/// The flow of the valve from `y0` at time 0 to `t_end`, with its sensitivity to `y0` and the
/// parameter (every event on the way included): the flow-map Jacobian that the Poincaré map's
/// is a projection of.
pub fn flow(
    params: &ValveParams,
    param: Param,
    y0: &State<3>,
    t_end: f64,
    options: &crate::sim::SimOptions,
) -> Result<(State<3>, Sensitivity), crate::sim::SimError> {
    let model = LinearisedValve::new(*params, param)
        .map_err(|source| crate::sim::SimError::Domain { time: 0.0, source })?;
    let mut sim = crate::sim::Simulator::new(model, 0.0, start(y0), *options)?;
    sim.advance_to(t_end, &mut ())?;
    Ok(split(sim.state()))
}
