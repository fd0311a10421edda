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
//!
//! A real valve (hydraulics.md §6) carries its shape: the flight Jacobian gains f'(y1)·y3 in
//! the force and g'(y1) in the flow, and the stop is a second surface with the same events
//! mirrored: the impact (`h = y1 − y1_max`, `G = (y1, −r_s·y2, y3)`), the end of chatter
//! against it (`G = (y1_max, 0, y3)`, into the stop's stick field
//! `(0, 0, β·(q − g(y1_max)·y1_max·√y3))`, which depends on y3), and the release when the
//! force into the stop falls through zero (`h = (y1_max + δ) − f(y1_max)·y3`). The cap of f
//! is a kink of a continuous field: no jump.

use nalgebra::{SMatrix, SVector};

use crate::analysis::bifurcation::Param;
use crate::model::hybrid_model::{Constraints, Switching};
use crate::model::{
    DomainError, ReliefValve, State, ValveParams, ValveShape, bypass::BypassVerdict, impact,
    jacobian, stick,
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

/// The flight field's Jacobian of a shaped valve at `y`:
/// `[[0, 1, 0], [f'·y3 − 1, −κ, f], [−β·(g'·y1 + g)·√y3, 0, −β·g·y1/(2·√y3)]]`
/// (the last entry 0 at `y3 = 0`, where the flow's root has no derivative and the thesis's
/// Jacobian takes the same limit).
pub fn shaped_flight_jacobian(
    p: &ValveParams,
    shape: &ValveShape,
    y: &State<3>,
) -> SMatrix<f64, 3, 3> {
    let (y1, y3) = (y[0], y[2].max(0.0));
    let (f, g) = (shape.area_factor(y1), shape.discharge_factor(y1));
    let root = y3.sqrt();
    let dflow_dy3 = if root > 0.0 {
        g * y1 / (2.0 * root)
    } else {
        0.0
    };
    SMatrix::<f64, 3, 3>::new(
        0.0,
        1.0,
        0.0,
        shape.area_slope(y1) * y[2] - 1.0,
        -p.kappa,
        f,
        -p.beta * (shape.discharge_slope(y1) * y1 + g) * root,
        0.0,
        -p.beta * dflow_dy3,
    )
}

impl LinearisedValve {
    pub fn new(params: ValveParams, param: Param) -> Result<Self, DomainError> {
        Ok(Self {
            valve: ReliefValve::new(params)?,
            param,
        })
    }

    /// A real valve (its shape validated; the thesis shape is the thesis valve).
    pub fn with_shape(
        params: ValveParams,
        shape: Option<ValveShape>,
        param: Param,
    ) -> Result<Self, DomainError> {
        Ok(Self {
            valve: ReliefValve::with_shape(params, shape.unwrap_or(ValveShape::THESIS))?,
            param,
        })
    }

    fn params(&self) -> &ValveParams {
        &self.valve.params
    }

    /// The flight field's Jacobian at `y`.
    fn flight_jacobian(&self, y: &State<3>) -> SMatrix<f64, 3, 3> {
        match &self.valve.shape {
            None => jacobian::flight_field_jacobian(self.params(), y).wrt_state,
            Some(shape) => shaped_flight_jacobian(self.params(), shape, y),
        }
    }

    /// The stop's stick field `(0, 0, β·(q − g_m·y_m·√y3))` and its Jacobian (y3 alone).
    fn stop_stick(&self, y: &State<3>) -> (State<3>, SMatrix<f64, 3, 3>) {
        let field = self.valve.upper_stick_field(y);
        let mut j = SMatrix::<f64, 3, 3>::zeros();
        if let Some(shape) = &self.valve.shape {
            let y_m = shape.max_lift;
            let root = y[2].max(0.0).sqrt();
            if root > 0.0 {
                j[(2, 2)] = -self.params().beta * shape.discharge_factor(y_m) * y_m / (2.0 * root);
            }
        }
        (field, j)
    }

    /// `∂f/∂p` of the flight field.
    fn flight_dp(&self, y: &State<3>) -> State<3> {
        let p = self.params();
        match self.param {
            // q enters only y3' = β·(q − flow), with or without a shape.
            Param::Q if self.valve.shape.is_some() => State::<3>::new(0.0, 0.0, p.beta),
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
            before: self.valve.flight_field(&y),
            after,
        };
        join(&y_after, &jump.apply(&m))
    }
}

impl HybridModel<DIM> for LinearisedValve {
    fn flight_field(&self, s: &Extended) -> Extended {
        let (y, m) = split(s);
        let mut dm = self.flight_jacobian(&y) * m;
        let mut last = dm.column_mut(3);
        last += self.flight_dp(&y);
        join(&self.valve.flight_field(&y), &dm)
    }

    fn constraints(&self) -> Constraints {
        self.valve.constraints()
    }

    fn switching(&self) -> Switching {
        self.valve.switching()
    }

    fn stick_field(&self, _s: &Extended) -> Extended {
        let mut dm = Sensitivity::zeros();
        dm.set_column(3, &self.stick_dp());
        join(&stick::stick_field(self.params()), &dm)
    }

    fn acceleration(&self, s: &Extended) -> f64 {
        self.valve.acceleration(&split(s).0)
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
        let after = self.valve.flight_field(&y_after);
        self.seat_event(s, y_after, dg_dy, dg_dp, after)
    }

    fn upper_impact(&self, s: &Extended) -> Extended {
        let y = split(s).0;
        let y_after = self.valve.upper_impact(&y);
        let r_s = self.valve.shape().stop_restitution;
        let dg_dy = SMatrix::<f64, 3, 3>::from_diagonal(&State::<3>::new(1.0, -r_s, 1.0));
        // The continuation parameters (q, δ, κ, the seat's r) do not enter the stop's reset;
        // h = y1 − y1_max has the seat's gradient.
        let after = self.valve.flight_field(&y_after);
        self.seat_event(s, y_after, dg_dy, State::<3>::zeros(), after)
    }

    fn upper_bypass(&self, s: &Extended) -> BypassVerdict<DIM> {
        match self.valve.upper_bypass(&split(s).0) {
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

    fn upper_stick_state(&self, s: &Extended) -> Extended {
        let y = split(s).0;
        let y_after = self.valve.upper_stick_state(&y);
        let dg_dy = SMatrix::<f64, 3, 3>::from_diagonal(&State::<3>::new(0.0, 0.0, 1.0));
        let after = self.stop_stick(&y_after).0;
        self.seat_event(s, y_after, dg_dy, State::<3>::zeros(), after)
    }

    fn upper_stick_field(&self, s: &Extended) -> Extended {
        let (y, m) = split(s);
        let (field, j) = self.stop_stick(&y);
        let mut dm = j * m;
        if self.param == Param::Q {
            dm[(2, 3)] += self.params().beta;
        }
        join(&field, &dm)
    }

    fn upper_release_indicator(&self, s: &Extended) -> f64 {
        self.valve.upper_release_indicator(&split(s).0)
    }

    fn upper_release_state(&self, s: &Extended) -> Extended {
        let (y, m) = split(s);
        let y_after = self.valve.upper_release_state(&y);
        let f_m = self.valve.shape().area_factor(self.valve.shape().max_lift);
        let is_delta = if self.param == Param::Delta { 1.0 } else { 0.0 };
        let jump = Saltation {
            // h = (y1_max + δ) − f(y1_max)·y3, the force into the stop with its sign turned.
            dh_dy: SMatrix::<f64, 1, 3>::new(0.0, 0.0, -f_m),
            dh_dp: is_delta,
            dg_dy: SMatrix::<f64, 3, 3>::from_diagonal(&State::<3>::new(0.0, 0.0, 1.0)),
            dg_dp: State::<3>::zeros(),
            before: self.stop_stick(&y).0,
            after: self.valve.flight_field(&y_after),
        };
        join(&y_after, &jump.apply(&m))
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
            after: self.valve.flight_field(&y_after),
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
