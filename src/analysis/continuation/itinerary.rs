//! The Poincaré map restricted to a fixed impact itinerary, smooth on both sides of a grazing
//! (the thesis's toolbox holds the number of segments fixed along a piece of branch).
//!
//! One flight of the orbit is special, the one after the `before`-th ordinary impact of the
//! run (the 0-th: the start on the section). It is integrated ignoring the seat up to an
//! unknown time `τ` (since the start on the section), with one more equation `h(y(τ)) = 0`:
//! - [`Touch`](FeatureKind::Touch): the flight ends in an impact at `τ`, `h = y1`; the test
//!   function is the incoming velocity `g = y2(τ)`, admissible while `g ≤ 0` (past the grazing
//!   the flight first dips below the seat and is reset on its way up: a virtual orbit);
//! - [`Skip`](FeatureKind::Skip): the seat is ignored through the flight's lowest point at `τ`,
//!   `h = y2`; the test function is the lowest lift `g = y1(τ)`, admissible while `g ≥ 0`.
//!
//! At a grazing `y1 = y2 = 0` at `τ`: both itineraries hold at the same unknowns, and the
//! switch from one to the other exchanges `h` and `g`. After `τ` the flight goes on ignoring
//! the seat for a fixed `hold` (past a virtual dip), then the simulator takes over. With
//! [`Plain`](FeatureKind::Plain) the map is the simulator's, `τ` a dummy held at 0.
//!
//! The seat is ignored by running the same linearised valve with its lift shifted by
//! [`SHIFT`]: the simulator, which knows only `lift = 0`, then sees no seat there. The physics
//! learns nothing of this.

use nalgebra::{Matrix2, Matrix3x4, RowVector4, SMatrix, Vector2, Vector3};
use serde::Serialize;

use super::section_map::MapSetup;
use super::variational::{DIM, Extended, LinearisedValve, Sensitivity, join, split, start};
use crate::analysis::bifurcation::Param;
use crate::analysis::poincare::{AnalysisError, with_section};
use crate::model::{DomainError, LIFT, PRESSURE, State, VELOCITY, bypass::BypassVerdict};
use crate::sim::{Event, EventKind, HybridModel, Mode, Observer, SimOptions, Simulator};

/// How far below the seat a virtual flight may dip (lift units): far deeper than the dips
/// near a grazing (`v²/2a`, below 1e-10 here), and small enough that the shifted lift keeps
/// the integrator's error control as it was (`rtol·SHIFT` below `atol`).
pub const SHIFT: f64 = 1e-3;

/// What the special flight does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FeatureKind {
    Plain,
    Touch,
    Skip,
}

/// The itinerary: which flight is special and how.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Feature {
    pub kind: FeatureKind,
    /// Ordinary impacts of the run before the special flight.
    pub before: usize,
    /// Time the seat stays ignored after `τ`.
    pub hold: f64,
}

impl Feature {
    pub const PLAIN: Feature = Feature {
        kind: FeatureKind::Plain,
        before: 0,
        hold: 0.0,
    };

    /// The other itinerary through the same grazing orbit.
    pub fn switched(&self) -> Feature {
        let kind = match self.kind {
            FeatureKind::Touch => FeatureKind::Skip,
            FeatureKind::Skip => FeatureKind::Touch,
            FeatureKind::Plain => FeatureKind::Plain,
        };
        Feature { kind, ..*self }
    }

    /// Whether the test value `g` is on the admissible side.
    pub fn admissible(&self, g: f64) -> bool {
        match self.kind {
            FeatureKind::Plain => true,
            FeatureKind::Touch => g <= 0.0,
            FeatureKind::Skip => g >= 0.0,
        }
    }
}

/// One evaluation at `u = (x1, x2, τ, p)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ItineraryValue {
    /// `P(u)`: the section point after the returns.
    pub point: Vector2<f64>,
    /// `F(u) = (P − x, h)`.
    pub residual: Vector3<f64>,
    /// `∂F/∂u`.
    #[serde(skip)]
    pub jac: Matrix3x4<f64>,
    /// The test function and its gradient in `u`.
    pub test: f64,
    #[serde(skip)]
    pub test_gradient: RowVector4<f64>,
    /// The Poincaré map's Jacobian at the orbit (τ eliminated through `h = 0`).
    #[serde(skip)]
    pub jac_x: Matrix2<f64>,
    /// The time of the returns.
    pub time: f64,
    /// Ordinary impacts in each return, at the seat and the stop (the feature's own impact
    /// included).
    pub impacts: Vec<u64>,
    /// Of those, the impacts at the stop in each return.
    pub stop_impacts: Vec<u64>,
    /// Every ordinary impact in order: its time and signed incoming velocity.
    pub impact_log: Vec<(f64, f64)>,
    /// Chatter sequences completed (bypass or settle).
    pub complete_chatters: u64,
    /// The slowest ordinary impact outside the feature.
    pub min_impact_speed: f64,
}

/// The linearised valve with its lift shifted up by [`SHIFT`]: a flight that ignores the seat.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SeatIgnored(LinearisedValve);

fn unshift(s: &Extended) -> Extended {
    let mut y = *s;
    y[LIFT] -= SHIFT;
    y
}

fn shifted(s: &Extended) -> Extended {
    let mut y = *s;
    y[LIFT] += SHIFT;
    y
}

impl HybridModel<DIM> for SeatIgnored {
    fn flight_field(&self, s: &Extended) -> Extended {
        self.0.flight_field(&unshift(s))
    }
    fn stick_field(&self, s: &Extended) -> Extended {
        self.0.stick_field(&unshift(s))
    }
    fn acceleration(&self, s: &Extended) -> f64 {
        self.0.acceleration(&unshift(s))
    }
    // A contact of the shifted lift is a dip of SHIFT below the seat: reported by the run as an
    // error, the state left as it was.
    fn impact(&self, s: &Extended) -> Extended {
        *s
    }
    fn bypass(&self, _s: &Extended) -> BypassVerdict<DIM> {
        BypassVerdict::NotAccumulating
    }
    fn stick_state(&self, s: &Extended) -> Extended {
        *s
    }
    fn release_indicator(&self, _s: &Extended) -> f64 {
        -1.0
    }
    fn release_state(&self, s: &Extended) -> Extended {
        *s
    }
    fn check_state(&self, s: &Extended) -> Result<(), DomainError> {
        DomainError::require_finite(s.iter(), "state of a virtual flight", "finite")
    }
}

/// What a run saw.
#[derive(Default)]
struct Log {
    /// Section crossings wanted: later events are not part of the map.
    wanted: usize,
    crossings: Vec<(f64, Extended)>,
    impacts_per_return: Vec<u64>,
    current: u64,
    stop_impacts_per_return: Vec<u64>,
    current_stop: u64,
    impacts: Vec<(f64, f64)>,
    chatters: u64,
    other_events: usize,
}

impl Observer<DIM> for Log {
    fn on_event(&mut self, event: &Event<DIM>) {
        if self.crossings.len() >= self.wanted {
            return;
        }
        match event.kind {
            EventKind::Impact => {
                self.current += 1;
                self.current_stop +=
                    u64::from(event.side == crate::model::hybrid_model::Side::Upper);
                self.impacts.push((event.time, event.before[VELOCITY]));
            }
            EventKind::Bypass | EventKind::Settle => self.chatters += 1,
            EventKind::Release => {}
        }
        self.other_events += usize::from(event.kind != EventKind::Impact);
    }

    fn on_section(&mut self, time: f64, s: &Extended, _mode: Mode) {
        if self.crossings.len() >= self.wanted {
            return;
        }
        self.crossings.push((time, *s));
        self.impacts_per_return.push(self.current);
        self.current = 0;
        self.stop_impacts_per_return.push(self.current_stop);
        self.current_stop = 0;
    }
}

/// `[A_y·B_y | A_y·B_p + A_p]`: the sensitivity of two runs one after the other.
fn compose(a: &Sensitivity, b: &Sensitivity) -> Sensitivity {
    let ay = a.fixed_view::<3, 3>(0, 0);
    let mut out = ay * b;
    out[(0, 3)] += a[(0, 3)];
    out[(1, 3)] += a[(1, 3)];
    out[(2, 3)] += a[(2, 3)];
    out
}

/// The flight ignoring the seat from `s` (unshifted, at time `t0`) for `duration`.
fn virtual_flight(
    model: LinearisedValve,
    options: &SimOptions,
    t0: f64,
    s: &Extended,
    duration: f64,
) -> Result<Extended, AnalysisError> {
    if !(duration.is_finite() && duration > 0.0) {
        return Err(AnalysisError::Invalid(format!(
            "a flight of the itinerary must last a positive time, not {duration:e}"
        )));
    }
    let plain = SimOptions {
        section: None,
        ..*options
    };
    let mut sim = Simulator::new(SeatIgnored(model), t0, shifted(s), plain)?;
    let mut events: Vec<Event<DIM>> = Vec::new();
    sim.advance_to(t0 + duration, &mut events)?;
    if !events.is_empty() {
        return Err(AnalysisError::Invalid(format!(
            "a virtual flight dipped {SHIFT:e} below the seat: far from the grazing the \
             itinerary is meaningless"
        )));
    }
    Ok(unshift(sim.state()))
}

impl MapSetup {
    /// The map restricted to `feature` at `u = (x1, x2, τ, p)`.
    pub fn eval_itinerary(
        &self,
        feature: &Feature,
        u: &nalgebra::Vector4<f64>,
    ) -> Result<ItineraryValue, AnalysisError> {
        let setup = self.at(u[3]);
        setup.validate()?;
        if !u.iter().all(|v| v.is_finite()) {
            return Err(AnalysisError::Invalid(format!(
                "itinerary unknowns {u:?} are not finite"
            )));
        }
        let model = setup.linearised()?;
        let y0 = State::<3>::new(u[0], u[1], setup.section);
        let options = with_section(&setup.sim, setup.section);
        let mut log = Log {
            wanted: setup.returns,
            ..Log::default()
        };
        const SLICE: f64 = 0.25;
        // Runs `sim` until `done` or the returns are complete, guarding against no return.
        let run = |sim: &mut Simulator<LinearisedValve, DIM>,
                   log: &mut Log,
                   stop_at_impacts: Option<usize>|
         -> Result<(), AnalysisError> {
            let mut last = log.crossings.last().map_or(0.0, |c| c.0);
            loop {
                if let Some(k) = stop_at_impacts
                    && log.impacts.len() >= k
                {
                    return Ok(());
                }
                if log.crossings.len() >= log.wanted {
                    return Ok(());
                }
                if sim.time() - last > setup.max_return_time {
                    return Err(AnalysisError::NoReturn {
                        time: last,
                        max_time: setup.max_return_time,
                    });
                }
                let seen = log.crossings.len();
                if stop_at_impacts.is_some() {
                    sim.advance_to_event(sim.time() + SLICE, log)?;
                } else {
                    sim.advance_to(sim.time() + SLICE, log)?;
                }
                if log.crossings.len() > seen {
                    last = log.crossings[log.crossings.len() - 1].0;
                }
            }
        };
        let mut sim = Simulator::new(model, 0.0, start(&y0), options)?;
        let (tau_col, h_row, g_row, h, g, feature_impact) = if feature.kind == FeatureKind::Plain {
            run(&mut sim, &mut log, None)?;
            (
                Vector3::zeros(),
                RowVector4::new(0.0, 0.0, 1.0, 0.0),
                RowVector4::zeros(),
                u[2],
                0.0,
                None,
            )
        } else {
            if feature.before > 0 {
                run(&mut sim, &mut log, Some(feature.before))?;
                if log.impacts.len() != feature.before || log.other_events > 0 {
                    return Err(AnalysisError::Invalid(format!(
                        "the itinerary's flight after impact {} is not reached: {} impacts, {} \
                         other events before the returns end",
                        feature.before,
                        log.impacts.len(),
                        log.other_events
                    )));
                }
            }
            // τ is the time since the start on the section, not since the impact before: the
            // sensitivity carried is at fixed times, and that impact's time depends on x.
            let t_a = sim.time();
            let s_b = virtual_flight(model, &options, t_a, sim.state(), u[2] - t_a)?;
            let (w, m_b) = split(&s_b);
            let f_w = model.valve.flight_field(&w);
            let row =
                |i: usize, dt: f64| RowVector4::new(m_b[(i, 0)], m_b[(i, 1)], dt, m_b[(i, 3)]);
            let (h_row, g_row, h, g) = match feature.kind {
                FeatureKind::Touch => (
                    row(LIFT, f_w[LIFT]),
                    row(VELOCITY, f_w[VELOCITY]),
                    w[LIFT],
                    w[VELOCITY],
                ),
                _ => (
                    row(VELOCITY, f_w[VELOCITY]),
                    row(LIFT, f_w[LIFT]),
                    w[VELOCITY],
                    w[LIFT],
                ),
            };
            let t_feature = u[2];
            // The impact at a fixed time: the reset alone, no saltation (τ carries the timing).
            let (y_plus, m_plus, tau_plus) = if feature.kind == FeatureKind::Touch {
                let r = setup.params.r;
                let gy = SMatrix::<f64, 3, 3>::from_diagonal(&State::<3>::new(1.0, -r, 1.0));
                let mut m = gy * m_b;
                if setup.param == Param::R {
                    m[(VELOCITY, 3)] -= w[VELOCITY];
                }
                (crate::model::impact::impact(r, &w), m, gy * f_w)
            } else {
                (w, m_b, f_w)
            };
            // The hold: on ignoring the seat past a virtual dip, from a fresh sensitivity.
            let s_c = virtual_flight(model, &options, t_feature, &start(&y_plus), feature.hold)?;
            let y_c = split(&s_c).0;
            if y_c[LIFT] < 0.0 {
                return Err(AnalysisError::Invalid(format!(
                    "the itinerary's flight is still below the seat ({:e}) after its hold of {:e}",
                    y_c[LIFT], feature.hold
                )));
            }
            let mut rest_log = Log {
                wanted: setup.returns - log.crossings.len(),
                ..Log::default()
            };
            let mut rest = Simulator::new(model, t_feature + feature.hold, s_c, options)?;
            run(&mut rest, &mut rest_log, None)?;
            // Join the logs: the feature's impact (if any) counts in the return it lies in.
            if feature.kind == FeatureKind::Touch {
                log.impacts.push((t_feature, w[VELOCITY]));
                log.current += 1;
            }
            let carried = log.current;
            log.impacts.extend(rest_log.impacts.iter().copied());
            log.chatters += rest_log.chatters;
            for (i, (t, s)) in rest_log.crossings.iter().enumerate() {
                // The rest started from the hold's sensitivity (to the state after τ): composed
                // with the one up to τ, the whole.
                let (y, m_c) = split(s);
                let m = compose(&m_c, &m_plus);
                log.crossings.push((*t, join(&y, &m)));
                let n = rest_log.impacts_per_return[i] + if i == 0 { carried } else { 0 };
                log.impacts_per_return.push(n);
                let at_stop = if i == 0 { log.current_stop } else { 0 };
                log.stop_impacts_per_return
                    .push(rest_log.stop_impacts_per_return[i] + at_stop);
            }
            let m_c_total = {
                let last = rest_log
                    .crossings
                    .last()
                    .ok_or_else(|| AnalysisError::Invalid("no return after the feature".into()))?;
                split(&last.1).1
            };
            let m_c_y = m_c_total.fixed_view::<3, 3>(0, 0);
            let impact_index = (feature.kind == FeatureKind::Touch).then_some(feature.before);
            (m_c_y * tau_plus, h_row, g_row, h, g, impact_index)
        };
        if log.crossings.len() < setup.returns {
            return Err(AnalysisError::Invalid(format!(
                "{} of {} returns before the run ended",
                log.crossings.len(),
                setup.returns
            )));
        }
        let (time, s) = log.crossings[setup.returns - 1];
        let (y, m) = split(&s);
        // Onto the section: the end varies along the field by the change of the return time.
        let f = model.valve.flight_field(&y);
        let dt = m.row(PRESSURE) * (-1.0 / f[PRESSURE]);
        let ms = m + f * dt;
        let dt_tau = -tau_col[PRESSURE] / f[PRESSURE];
        let ps = tau_col + f * dt_tau;
        let point = Vector2::new(y[LIFT], y[VELOCITY]);
        let mut jac = Matrix3x4::zeros();
        for i in 0..2 {
            jac[(i, 0)] = ms[(i, 0)] - if i == 0 { 1.0 } else { 0.0 };
            jac[(i, 1)] = ms[(i, 1)] - if i == 1 { 1.0 } else { 0.0 };
            jac[(i, 2)] = ps[i];
            jac[(i, 3)] = ms[(i, 3)];
        }
        jac.set_row(2, &h_row);
        let residual = Vector3::new(point[0] - u[0], point[1] - u[1], h);
        // The Poincaré map: τ(x) from h = 0, so ∂P/∂x = P_x − P_τ·h_x / h_τ.
        let px = Matrix2::new(ms[(0, 0)], ms[(0, 1)], ms[(1, 0)], ms[(1, 1)]);
        let jac_x = if feature.kind == FeatureKind::Plain {
            px
        } else {
            let pt = Vector2::new(ps[0], ps[1]);
            let hx = nalgebra::RowVector2::new(h_row[0], h_row[1]);
            px - pt * hx / h_row[2]
        };
        let min_impact_speed = log
            .impacts
            .iter()
            .enumerate()
            .filter(|(i, _)| Some(*i) != feature_impact)
            .map(|(_, v)| v.1.abs())
            .fold(f64::INFINITY, f64::min);
        Ok(ItineraryValue {
            point,
            residual,
            jac,
            test: g,
            test_gradient: g_row,
            jac_x,
            time,
            impacts: log.impacts_per_return,
            stop_impacts: log.stop_impacts_per_return,
            impact_log: log.impacts,
            complete_chatters: log.chatters,
            min_impact_speed,
        })
    }
}
