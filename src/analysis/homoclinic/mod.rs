//! The Shilnikov homoclinic orbit (thesis ch. 5) to the free-flight equilibrium `E`, a
//! saddle-focus with a 1-D stable and a 2-D unstable manifold (`equilibrium.rs`).
//!
//! Two views of the same condition, `W^s(E) ⊂ W^u(E)`:
//! - [`gap`]: the stable manifold's branches run backwards through the seat (inverse impact
//!   law); the side of the unstable manifold on which a branch passes E flips at a homoclinic
//!   parameter. This locates it (bisection to 1e-10).
//! - here: on a sphere `|y − E| = ρ` (ρ below the lift, so the sphere clears the seat), the
//!   stable manifold's points `s±` and the curve where trajectories of the unstable manifold,
//!   started on a circle of its eigenplane and run forwards through impacts, bypass and stick,
//!   come back into the sphere. The orbit is homoclinic where that curve passes through `s±`:
//!   the signed distance of `s±` from the curve changes sign ([`curve`]).

pub mod curve;
pub mod eigen;
pub mod gap;
pub mod lifted;

use serde::Serialize;

use super::poincare::AnalysisError;
use crate::model::{ReliefValve, State, ValveParams};
use crate::sim::{Crossing, ImpactPolicy, Mode, Observer, Section, SimOptions, Simulator};
use curve::{Chart, Nearest, nearest, winding_number};
use eigen::Eigenbasis;
use lifted::{Form, Forward, Reversed};

/// The first crossing of the section.
#[derive(Default)]
struct FirstCrossing(Option<State<4>>);

impl Observer<4> for FirstCrossing {
    fn on_section(&mut self, _time: f64, s: &State<4>, _mode: Mode) {
        if self.0.is_none() {
            self.0 = Some(*s);
        }
    }
}

/// A trajectory of the unstable manifold counts as returning only after it has been this many
/// radii away from E (the distance oscillates along the spiral, whose eigenbasis is not
/// orthogonal, so a trajectory just out of the sphere may dip back into it).
pub const FAR: f64 = 10.0;

/// How the manifolds meet the sphere; lengths in units of the equilibrium's lift.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SphereSetup {
    /// The radius ρ / lift of the sphere (below 1: the sphere must clear the seat).
    pub radius: f64,
    /// The start ε / lift on the stable eigenvector (ε ≪ ρ).
    pub start: f64,
    /// The radius / lift of the circle in the unstable eigenplane (≪ ρ). Larger than `start`:
    /// the returning curve is stretched by about ρ / circle, and the flow is so nearly linear
    /// near E (its one nonlinearity is `y1·√y3` with `y3` within 1e-3 of δ) that the
    /// eigenplane is the unstable manifold there to far better than that.
    pub circle: f64,
    /// Give up on a trajectory that has not returned by then.
    pub max_time: f64,
    pub sim: SimOptions,
}

impl Default for SphereSetup {
    fn default() -> Self {
        Self {
            radius: 0.05,
            start: 1e-6,
            circle: 1e-3,
            max_time: 30.0,
            sim: SimOptions::default(),
        }
    }
}

/// The manifolds of E on the sphere at one parameter set.
pub struct Sphere {
    pub basis: Eigenbasis,
    /// ρ in the state's units.
    pub radius: f64,
    /// `s−` (the branch `E − ε·v_s`, towards the seat) and `s+`.
    pub stable: [State<3>; 2],
    forward: Forward,
    setup: SphereSetup,
}

/// Where the trajectory of `model` from `start` first crosses the level `value` of its form
/// in `direction`, within `max_time`.
fn form_crossing<M: crate::sim::HybridModel<4> + Copy>(
    model: M,
    start: State<4>,
    value: f64,
    direction: Crossing,
    max_time: f64,
    sim: SimOptions,
) -> Result<Option<State<4>>, AnalysisError> {
    let options = SimOptions {
        section: Some(Section {
            component: 3,
            value,
            direction,
        }),
        ..sim
    };
    let mut sim = Simulator::new(model, 0.0, start, options)?;
    let mut seen = FirstCrossing::default();
    while seen.0.is_none() && sim.time() < max_time {
        let target = (sim.time() + 0.25).min(max_time);
        sim.advance_to(target, &mut seen)?;
    }
    Ok(seen.0)
}

impl Sphere {
    /// The stable points at `params`, integrated backwards from `E ± ε·v_s` to the sphere.
    pub fn new(params: &ValveParams, setup: &SphereSetup) -> Result<Self, AnalysisError> {
        let ordered = setup.start > 0.0 && setup.circle > 0.0;
        if !(ordered && setup.start.max(setup.circle) < setup.radius && setup.radius < 1.0) {
            return Err(AnalysisError::Invalid(format!(
                "need 0 < start, circle < radius < 1 (in units of the equilibrium's lift; a \
                 sphere of radius 1 reaches the seat): {setup:?}"
            )));
        }
        let basis = Eigenbasis::new(params)?;
        let lift = basis.centre[0];
        let radius = setup.radius * lift;
        let valve = ReliefValve::new(*params)?;
        let form = Form::sphere(basis.centre);
        let backward = Reversed { valve, form };
        let mut stable = [basis.centre; 2];
        for (k, sign) in [-1.0, 1.0].into_iter().enumerate() {
            let start = basis.centre + basis.stable * (sign * setup.start * lift);
            let hit = form_crossing(
                backward,
                backward.lift(start),
                radius * radius,
                Crossing::Rising,
                setup.max_time,
                SimOptions {
                    impacts: ImpactPolicy {
                        bypass: false,
                        settle_speed: 0.0,
                    },
                    ..setup.sim
                },
            )?
            .ok_or_else(|| {
                AnalysisError::Invalid(
                    "the backward stable manifold did not reach the sphere".into(),
                )
            })?;
            stable[k] = Reversed::physical(&hit);
        }
        Ok(Self {
            basis,
            radius,
            stable,
            forward: Forward { valve, form },
            setup: *setup,
        })
    }

    /// Where the trajectory from angle `theta` of the unstable circle comes back into the
    /// sphere, if it does within `max_time`.
    pub fn returning(&self, theta: f64) -> Result<Option<State<3>>, AnalysisError> {
        let start = self
            .basis
            .unstable_point(theta, self.setup.circle * self.basis.centre[0]);
        let far = FAR * self.radius;
        let run = |from: State<4>, value: f64, direction| {
            form_crossing(
                self.forward,
                from,
                value,
                direction,
                self.setup.max_time,
                self.setup.sim,
            )
        };
        let Some(out) = run(self.forward.lift(start), far * far, Crossing::Rising)? else {
            return Ok(None);
        };
        let back = run(out, self.radius * self.radius, Crossing::Falling)?;
        Ok(back.map(|s| State::<3>::new(s[0], s[1], s[2])))
    }
}

/// The returning curve near a stable point over a window of angles, in the chart about it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Returns {
    /// 0 for `s−`, 1 for `s+`.
    pub stable_point: usize,
    /// `(angle, chart x, chart y)` of the trajectories that came back, by angle; chart
    /// coordinates in units of ρ about the stable point.
    pub points: Vec<(f64, f64, f64)>,
    /// Angles whose trajectories did not come back.
    pub lost: usize,
    /// The stable point's signed distance from the nearest unbroken piece of the curve (None:
    /// fewer than two returns).
    pub nearest: Option<Nearest>,
    /// When the window is the whole circle and every trajectory came back, the curve is closed
    /// and this is its winding number about the stable point (in the chart), which changes by
    /// one where the curve passes through it.
    pub winding: Option<i32>,
}

/// Chords further than this (in ρ) from the stable point are never refined.
const NEAR: f64 = 2.0;
/// The smallest angle interval split.
const MIN_ANGLE: f64 = 1e-13;

/// The returning curve for angles `theta ± width` (`samples` evenly, then refined near the
/// stable point `which`, by halving angle intervals, until chords passing within
/// `min(100·chord, NEAR)` ρ of it are below `chord` ρ).
pub fn returns_near(
    sphere: &Sphere,
    which: usize,
    theta: f64,
    width: f64,
    samples: usize,
    chord: f64,
) -> Result<Returns, AnalysisError> {
    let chart = Chart::new(sphere.basis.centre, sphere.stable[which]);
    let at = |t: f64| -> Result<Option<(f64, f64)>, AnalysisError> {
        Ok(sphere.returning(t)?.map(|y| chart.coordinates(&y)))
    };
    let mut points: Vec<(f64, Option<(f64, f64)>)> = Vec::with_capacity(samples);
    for k in 0..samples.max(2) {
        let t = theta - width + 2.0 * width * k as f64 / (samples.max(2) - 1) as f64;
        points.push((t, at(t)?));
    }
    // Split chords near the stable point (and gaps next to it) until resolved.
    let mut k = 0;
    while k + 1 < points.len() && points.len() < 20 * samples.max(2) {
        let ((ta, ya), (tb, yb)) = (points[k], points[k + 1]);
        let split = match (ya, yb) {
            (Some(a), Some(b)) => {
                let length = (a.0 - b.0).hypot(a.1 - b.1);
                let pass = nearest(&[a, b], (0.0, 0.0)).map_or(f64::INFINITY, |n| n.distance);
                length > chord && pass < (100.0 * chord).min(NEAR).max(length)
            }
            (Some(a), None) | (None, Some(a)) => a.0.hypot(a.1) < NEAR,
            (None, None) => false,
        };
        if split && tb - ta > MIN_ANGLE {
            let t = 0.5 * (ta + tb);
            let y = at(t)?;
            points.insert(k + 1, (t, y));
        } else {
            k += 1;
        }
    }
    let lost = points.iter().filter(|p| p.1.is_none()).count();
    let kept: Vec<(f64, f64, f64)> = points
        .iter()
        .filter_map(|(t, y)| y.map(|(a, b)| (*t, a, b)))
        .collect();
    // The piece of curve (unbroken run of returns) nearest to the stable point.
    let mut best: Option<Nearest> = None;
    let mut run: Vec<(f64, f64)> = Vec::new();
    let finish = |run: &mut Vec<(f64, f64)>, best: &mut Option<Nearest>| {
        if let Some(n) = nearest(run, (0.0, 0.0))
            && best.is_none_or(|b| n.distance < b.distance)
        {
            *best = Some(n);
        }
        run.clear();
    };
    for (_, y) in &points {
        match y {
            Some(p) => run.push(*p),
            None => finish(&mut run, &mut best),
        }
    }
    finish(&mut run, &mut best);
    let closed = lost == 0 && 2.0 * width >= std::f64::consts::TAU;
    let winding = if closed {
        let curve: Vec<(f64, f64)> = kept.iter().map(|p| (p.1, p.2)).collect();
        winding_number(&curve, (0.0, 0.0))
    } else {
        None
    };
    Ok(Returns {
        stable_point: which,
        points: kept,
        lost,
        nearest: best,
        winding,
    })
}
