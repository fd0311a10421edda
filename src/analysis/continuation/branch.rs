//! Pseudo-arclength continuation of a periodic orbit `P^k(x; p) = x` in one parameter, as AUTO
//! or MatCont do it for maps: the unknowns `u = (x1, x2, p)`, a tangent predictor, a Newton
//! corrector on the hyperplane orthogonal to the tangent, and step-size control. Between two
//! accepted points the special points are detected and located on the branch by bisection in
//! arclength to a parameter bracket of `locate_tolerance`:
//! - saddle-node (a multiplier through +1, `det(A − I)` changes sign),
//! - period doubling (a multiplier through −1, `det(A + I)` changes sign),
//! - grazing (the number of impacts per return changes: a contact appears or disappears),
//! - border (the orbit gains or loses complete chatter and stick: stick time → 0).
//!
//! A sign change that the bisection pins to the same place as a change in the impacts is a jump
//! of the multiplier across ±1 at a grazing (the map is nonsmooth there), and is reported so.
//! Every failure stops the branch with its reason, the last good point kept.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use serde::Serialize;

use super::ContinuationError;
use super::floquet::{flip_direction, multipliers, period_doubling_test, saddle_node_test};
use super::section_map::{MapSetup, MapValue};
use super::shooting::{FixedPoint, NewtonOptions};
use crate::analysis::poincare::ReturnOptions;

/// The kinds of special point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpecialKind {
    SaddleNode,
    PeriodDoubling,
    Grazing,
    Border,
}

impl SpecialKind {
    pub fn name(self) -> &'static str {
        match self {
            SpecialKind::SaddleNode => "saddle-node",
            SpecialKind::PeriodDoubling => "period-doubling",
            SpecialKind::Grazing => "grazing",
            SpecialKind::Border => "border",
        }
    }

    /// The short label of the branch file (AUTO's LP and PD; GR and BO for the nonsmooth ones).
    pub fn label(self) -> &'static str {
        match self {
            SpecialKind::SaddleNode => "LP",
            SpecialKind::PeriodDoubling => "PD",
            SpecialKind::Grazing => "GR",
            SpecialKind::Border => "BO",
        }
    }
}

/// One point of a branch, as written to the branch file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchPoint {
    /// Point number along the branch (special points carry the number of the point before).
    pub index: usize,
    /// The continuation parameter.
    pub value: f64,
    pub lift: f64,
    pub velocity: f64,
    /// The time of the `returns` returns (the period of the orbit).
    pub period: f64,
    pub returns: usize,
    /// The Euclidean norm of the section point (AUTO's L2-NORM column).
    pub norm: f64,
    /// The Floquet multipliers `[re, im]`, the larger modulus first.
    pub multipliers: [[f64; 2]; 2],
    /// All multipliers inside the unit circle.
    pub stable: bool,
    /// Ordinary impacts in each return, at the seat and the stop (the itinerary's signature).
    pub impacts: Vec<u64>,
    /// Of those, the impacts at a real valve's lift stop in each return.
    pub stop_impacts: Vec<u64>,
    /// Whether the orbit ends a chatter sequence in stick (complete chatter) in some return.
    pub complete_chatter: bool,
    /// The shortest stick time over the returns (NaN without stick).
    pub stick_time: f64,
    /// The slowest ordinary impact: near zero close to a grazing.
    pub min_impact_speed: f64,
    pub newton_iterations: usize,
    /// The arclength step that led to the point.
    pub step: f64,
    #[serde(skip)]
    pub jac_x: Matrix2<f64>,
}

/// The branch lost at a grazing of a lift stop: the stop impact's speed at the last point is
/// below 1 % of the branch start's. The map's Jacobian grows like 1/speed there and the
/// itineraries across a grazing (`grazing`) are the seat's only, so the plain branch ends
/// here; reported as an unlocated grazing at the last point.
fn stop_grazing(
    start: f64,
    last: &Node,
    parameter: &'static str,
    index: usize,
) -> Option<SpecialPoint> {
    let end = last.map.min_stop_impact_speed;
    if !(start.is_finite() && end < 0.01 * start) {
        return None;
    }
    let point = point_of(last, index, 0.0);
    Some(SpecialPoint {
        kind: SpecialKind::Grazing,
        parameter,
        value: last.u[2],
        multipliers: point.multipliers,
        bracket: [last.u[2], last.u[2]],
        located: false,
        smooth: false,
        detail: format!(
            "the orbit grazes the lift stop: its stop impact slows to {end:e} (from {start:e} at \
             the branch's start) and the branch is lost here; crossing a stop grazing on fixed \
             itineraries is not implemented"
        ),
        impacts: None,
        point,
    })
}

/// A located special point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpecialPoint {
    pub kind: SpecialKind,
    /// The name of the continuation parameter.
    pub parameter: &'static str,
    /// Its value at the special point (the middle of the final bracket).
    pub value: f64,
    /// The multipliers at the point of the bracket nearer the start of the branch.
    pub multipliers: [[f64; 2]; 2],
    /// The parameter values at the ends of the final bracket.
    pub bracket: [f64; 2],
    /// Whether the bracket reached `locate_tolerance` (if not, `detail` says why).
    pub located: bool,
    /// False for a multiplier that jumps across ±1 at a grazing instead of passing through it.
    pub smooth: bool,
    pub detail: String,
    /// For a grazing crossed on fixed itineraries: the impacts per period before and after.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impacts: Option<[u64; 2]>,
    /// The branch point at the end of the bracket nearer the start of the branch.
    pub point: BranchPoint,
}

/// How a branch ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum Stop {
    /// The parameter reached the end of the interval.
    ReachedEnd,
    /// The branch turned back (a fold) and left the interval through its start.
    LeftInterval,
    MaxPoints,
    /// The corrector failed at the smallest step: the reason, the last good point kept.
    Failed {
        reason: String,
    },
    /// Past the border, at the first change in the impacts per return, where the branch
    /// across grazings took over from its last point (`grazing::continue_from`).
    HandedOver {
        reason: String,
    },
}

impl Stop {
    /// The branch is lost after point `index` at `value`: every step down to the smallest
    /// allowed was refused, the last for `reason`.
    pub(super) fn step_underflow(
        index: usize,
        parameter: &str,
        value: f64,
        reason: &str,
        settings: &Settings,
    ) -> Stop {
        Stop::Failed {
            reason: format!(
                "lost the branch after point {index} ({parameter} = {value}): {reason}; the step \
                 fell below {:e}",
                settings.step_min
            ),
        }
    }
}

/// Step control, the interval, and the tolerances of a continuation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Settings {
    /// The interval of the parameter: the branch stops when it leaves it.
    pub from: f64,
    pub to: f64,
    /// The first arclength step, and its bounds.
    pub step: f64,
    pub step_min: f64,
    pub step_max: f64,
    pub max_points: usize,
    pub newton: NewtonOptions,
    /// The width of the bracket to which special points are located: in the parameter, and
    /// (for the smooth ones, where the parameter may be stationary at a fold) in `x` too.
    pub locate_tolerance: f64,
    /// The smallest cosine between successive tangents: a sharper turn is refused and the step
    /// halved (the corrector would otherwise be free to jump to another branch).
    pub min_turn_cosine: f64,
}

impl Settings {
    /// Defaults for the interval `[from, to]`: about 200 steps across it.
    pub fn for_interval(from: f64, to: f64) -> Self {
        let width = (to - from).abs();
        Self {
            from,
            to,
            step: width / 200.0,
            step_min: width * 1e-9,
            step_max: width / 20.0,
            max_points: 2000,
            newton: NewtonOptions::default(),
            locate_tolerance: 1e-10,
            min_turn_cosine: 0.8,
        }
    }

    /// +1 if the interval runs up in the parameter, −1 if down.
    pub(super) fn sense(&self) -> f64 {
        (self.to - self.from).signum()
    }

    /// Why a branch at the parameter `value` stops for the interval: at or past its end, or
    /// back before its start; `None` inside it.
    pub(super) fn interval_stop(&self, value: f64) -> Option<Stop> {
        if (value - self.to) * self.sense() >= 0.0 {
            Some(Stop::ReachedEnd)
        } else if (value - self.from) * self.sense() < 0.0 {
            Some(Stop::LeftInterval)
        } else {
            None
        }
    }

    /// Why a corrected step is refused for its direction, if it is: it went backwards along
    /// the last tangent (`advance`, the step's component along it, not positive), or the new
    /// tangent turned from it more sharply than `min_turn_cosine` allows (where
    /// `sharp_turns_refused`).
    pub(super) fn refused_turn(
        &self,
        advance: f64,
        cosine: f64,
        sharp_turns_refused: bool,
    ) -> Option<String> {
        if advance <= 0.0 {
            Some("the corrector went backwards along the branch".to_owned())
        } else if cosine < self.min_turn_cosine && sharp_turns_refused {
            Some(format!(
                "the tangent turned too sharply (cosine {cosine:.3})"
            ))
        } else {
            None
        }
    }

    fn validate(&self) -> Result<(), ContinuationError> {
        let ok = [self.from, self.to, self.step, self.step_min, self.step_max]
            .iter()
            .all(|v| v.is_finite())
            && self.from != self.to
            && self.step_min > 0.0
            && self.step_min <= self.step
            && self.step <= self.step_max
            && self.locate_tolerance > 0.0
            && self.max_points >= 1;
        if ok {
            Ok(())
        } else {
            Err(ContinuationError::Invalid(format!(
                "continuation settings: need from != to, 0 < step-min <= step <= step-max, \
                 a positive locate tolerance and at least one point: {self:?}"
            )))
        }
    }
}

/// A computed branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Branch {
    pub parameter: &'static str,
    pub returns: usize,
    pub points: Vec<BranchPoint>,
    pub special: Vec<SpecialPoint>,
    /// Things the user should know that did not stop the branch (named, with where).
    pub warnings: Vec<String>,
    pub stop: Stop,
    /// Map evaluations (each one integration of the orbit with its variational equations).
    pub evaluations: usize,
}

/// A corrected point with its map value and tangent.
#[derive(Debug, Clone)]
struct Node {
    u: Vector3<f64>,
    map: MapValue,
    tangent: Vector3<f64>,
    iterations: usize,
}

fn x_of(u: &Vector3<f64>) -> Vector2<f64> {
    Vector2::new(u[0], u[1])
}

/// The unit null vector of `[A − I | b]`, oriented along `hint`.
fn tangent(map: &MapValue, hint: &Vector3<f64>) -> Vector3<f64> {
    let a = map.jac_x - Matrix2::identity();
    let r1 = Vector3::new(a[(0, 0)], a[(0, 1)], map.jac_p[0]);
    let r2 = Vector3::new(a[(1, 0)], a[(1, 1)], map.jac_p[1]);
    let t = r1.cross(&r2);
    let n = t.norm();
    if !(n.is_finite() && n > 0.0) {
        return *hint;
    }
    let t = t / n;
    if t.dot(hint) < 0.0 { -t } else { t }
}

struct Runner<'a> {
    setup: &'a MapSetup,
    settings: &'a Settings,
    evaluations: usize,
}

impl Runner<'_> {
    fn eval(&mut self, u: &Vector3<f64>) -> Result<MapValue, ContinuationError> {
        self.evaluations += 1;
        Ok(self.setup.at(u[2]).eval(&x_of(u))?)
    }

    /// Newton on `P(x; p) − x = 0`, `d·(u − through) = 0` from `through`, the step halved
    /// (up to four times) while it does not reduce the residual: near a grazing the map has a
    /// square-root singularity and a full step overshoots.
    fn correct(
        &mut self,
        through: &Vector3<f64>,
        d: &Vector3<f64>,
    ) -> Result<(Vector3<f64>, MapValue, usize), ContinuationError> {
        let newton = self.settings.newton;
        let residual_of = |u: &Vector3<f64>, map: &MapValue| {
            (map.point - x_of(u))
                .amax()
                .max(d.dot(&(u - through)).abs())
        };
        let mut u = *through;
        let mut map = self.eval(&u)?;
        let mut residual = residual_of(&u, &map);
        let mut classes = vec![(map.impacts.clone(), map.complete_chatters > 0)];
        for iterations in 0..newton.max_iterations {
            if residual < newton.tolerance {
                return Ok((u, map, iterations));
            }
            let f = map.point - x_of(&u);
            let a = map.jac_x;
            let j = Matrix3::new(
                a[(0, 0)] - 1.0,
                a[(0, 1)],
                map.jac_p[0],
                a[(1, 0)],
                a[(1, 1)] - 1.0,
                map.jac_p[1],
                d[0],
                d[1],
                d[2],
            );
            let du = j
                .lu()
                .solve(&Vector3::new(f[0], f[1], d.dot(&(u - through))))
                .ok_or(ContinuationError::Singular {
                    value: u[2],
                    x: [u[0], u[1]],
                })?;
            let mut lambda = 1.0;
            loop {
                let trial = u - du * lambda;
                let trial_map = self.eval(&trial)?;
                let r = residual_of(&trial, &trial_map);
                if r < residual || lambda < 0.1 {
                    (u, map, residual) = (trial, trial_map, r);
                    break;
                }
                lambda *= 0.5;
            }
            classes.push((map.impacts.clone(), map.complete_chatters > 0));
        }
        if residual < newton.tolerance {
            return Ok((u, map, newton.max_iterations));
        }
        if classes.iter().any(|c| c.1 != classes[0].1) {
            return Err(ContinuationError::Discontinuous {
                value: u[2],
                residual,
                detail: "the bypass applies on one side and not on the other (complete chatter \
                         switches on and off between the iterates): the map jumps there"
                    .into(),
            });
        }
        Err(ContinuationError::NewtonFailed {
            value: u[2],
            x: [u[0], u[1]],
            iterations: newton.max_iterations,
            residual,
        })
    }

    /// The branch point between `a` and `b` at the fraction `theta` of their chord.
    fn between(&mut self, a: &Node, b: &Node, theta: f64) -> Result<Node, ContinuationError> {
        let chord = b.u - a.u;
        let d = chord / chord.norm();
        let through = a.u + chord * theta;
        let (u, map, iterations) = self.correct(&through, &d)?;
        Ok(Node {
            tangent: tangent(&map, &d),
            u,
            map,
            iterations,
        })
    }
}

/// What is tested between two points.
#[derive(Clone, Copy)]
enum Test {
    Smooth(SpecialKind),
    Impacts,
    Chatter,
}

impl Test {
    /// The sign or class of a point: equal at both ends means nothing to locate.
    fn class(self, n: &Node) -> Vec<i64> {
        match self {
            Test::Smooth(kind) => {
                let psi = match kind {
                    SpecialKind::SaddleNode => saddle_node_test(&n.map.jac_x),
                    _ => period_doubling_test(&n.map.jac_x),
                };
                vec![i64::from(psi > 0.0)]
            }
            // With complete chatter the impacts before the bypass are not geometry: their number
            // says at which impact the bypass tests first passed (it depends on ε).
            Test::Impacts if n.map.complete_chatters > 0 => vec![-1],
            Test::Impacts => n.map.impacts.iter().map(|&i| i as i64).collect(),
            Test::Chatter => vec![i64::from(n.map.complete_chatters > 0)],
        }
    }
}

fn point_of(n: &Node, index: usize, step: f64) -> BranchPoint {
    let mu = multipliers(&n.map.jac_x);
    BranchPoint {
        index,
        value: n.u[2],
        lift: n.u[0],
        velocity: n.u[1],
        period: n.map.time,
        returns: n.map.impacts.len(),
        norm: x_of(&n.u).norm(),
        multipliers: [[mu[0].re, mu[0].im], [mu[1].re, mu[1].im]],
        stable: mu[0].norm() < 1.0,
        impacts: n.map.impacts.clone(),
        stop_impacts: n.map.stop_impacts.clone(),
        complete_chatter: n.map.complete_chatters > 0,
        stick_time: n.map.min_stick_time,
        min_impact_speed: n.map.min_impact_speed,
        newton_iterations: n.iterations,
        step,
        jac_x: n.map.jac_x,
    }
}

/// The final bracket of a located special point: its two ends, and why the location stopped
/// early if it did.
struct Bracket {
    lo: Node,
    hi: Node,
    failure: Option<String>,
}

impl Bracket {
    fn stopped(lo: Node, hi: Node, why: String) -> Self {
        Self {
            lo,
            hi,
            failure: Some(why),
        }
    }
}

/// Bisection in arclength between `a` and `b` (whose classes differ under `test`) until the
/// parameter bracket is below the tolerance. Returns the two ends of the final bracket and
/// why it stopped early, if it did.
fn bisect(runner: &mut Runner, test: Test, a: &Node, b: &Node) -> Bracket {
    let (mut lo, mut hi) = (a.clone(), b.clone());
    let class_lo = test.class(&lo);
    for _ in 0..80 {
        // The whole of u, not only the parameter: at a fold the parameter is stationary.
        if (hi.u - lo.u).amax() < runner.settings.locate_tolerance {
            return Bracket {
                lo,
                hi,
                failure: None,
            };
        }
        let mid = match runner.between(&lo, &hi, 0.5) {
            Ok(m) => m,
            Err(e) => return Bracket::stopped(lo, hi, format!("the location stopped: {e}")),
        };
        if (mid.u - lo.u).norm() == 0.0 || (hi.u - mid.u).norm() == 0.0 {
            return Bracket::stopped(lo, hi, "the bracket reached rounding level".into());
        }
        if test.class(&mid) == class_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Bracket::stopped(
        lo,
        hi,
        "80 bisections without reaching the tolerance".into(),
    )
}

/// The first falling crossing of the section by the orbit from release at parameter `p`.
fn release_crossing(setup: &MapSetup, p: f64) -> Result<Vector2<f64>, ContinuationError> {
    let returns = ReturnOptions {
        transient: 0,
        samples: 1,
        max_return_time: setup.max_return_time,
    };
    let at = setup.at(p);
    let points = at.release_points(&returns)?;
    let first = points
        .first()
        .ok_or_else(|| ContinuationError::Invalid("no section crossing from release".into()))?;
    Ok(Vector2::new(first.lift, first.velocity))
}

/// The border between `a` and `b` (one with complete chatter and stick, the other without), by
/// bisection in the parameter. On the stick side the map forgets its start (the release state
/// is `(0, 0, δ)` whatever came before), so `P(x)` from any point that reaches stick is the
/// fixed point itself: the stick side of the branch is exact after two evaluations, and the
/// other side needs only the predicate. Returns (stick end, other end, why it stopped early).
fn locate_border(runner: &mut Runner, a: &Node, b: &Node) -> Bracket {
    let sticks = |n: &Node| n.map.complete_chatters > 0;
    let (mut stick, mut other) = if sticks(a) {
        (a.clone(), b.clone())
    } else {
        (b.clone(), a.clone())
    };
    for _ in 0..80 {
        if (stick.u[2] - other.u[2]).abs() < runner.settings.locate_tolerance {
            return Bracket {
                lo: stick,
                hi: other,
                failure: None,
            };
        }
        let p = 0.5 * (stick.u[2] + other.u[2]);
        if p == stick.u[2] || p == other.u[2] {
            return Bracket::stopped(stick, other, "the bracket reached rounding level".into());
        }
        // The probe starts where the orbit from release crosses the section: on the stick
        // side that orbit is the periodic one, and the chatter at the end of one return from a
        // nearby point may not complete when it is marginal (measured: from the fixed point
        // 4e-6 away in q it ends with 37 impacts and no stick, where the orbit sticks).
        let probe = match release_crossing(runner.setup, p) {
            Ok(x) => Vector3::new(x[0], x[1], p),
            Err(e) => return Bracket::stopped(stick, other, format!("the location stopped: {e}")),
        };
        let first = match runner.eval(&probe) {
            Ok(m) => m,
            Err(e) => return Bracket::stopped(stick, other, format!("the location stopped: {e}")),
        };
        let node = if first.complete_chatters > 0 {
            let u = Vector3::new(first.point[0], first.point[1], p);
            match runner.eval(&u) {
                Ok(map) => Node {
                    tangent: tangent(&map, &stick.tangent),
                    u,
                    map,
                    iterations: 1,
                },
                Err(e) => {
                    return Bracket::stopped(stick, other, format!("the location stopped: {e}"));
                }
            }
        } else {
            Node {
                tangent: other.tangent,
                u: probe,
                map: first,
                iterations: 0,
            }
        };
        if sticks(&node) {
            stick = node;
        } else {
            other = node;
        }
    }
    Bracket::stopped(
        stick,
        other,
        "80 bisections without reaching the tolerance".into(),
    )
}

fn special(
    kind: SpecialKind,
    parameter: &'static str,
    bracket: &Bracket,
    index: usize,
    smooth: bool,
    detail: String,
) -> SpecialPoint {
    let (lo, hi) = (&bracket.lo, &bracket.hi);
    let point = point_of(lo, index, 0.0);
    SpecialPoint {
        kind,
        parameter,
        value: 0.5 * (lo.u[2] + hi.u[2]),
        multipliers: point.multipliers,
        bracket: [lo.u[2], hi.u[2]],
        located: bracket.failure.is_none(),
        smooth,
        detail: match &bracket.failure {
            Some(f) => format!("{detail}; {f}"),
            None => detail,
        },
        impacts: None,
        point,
    }
}

/// The multiplier test that changes sign between `lo` and `hi`, if any, as a special point.
fn multiplier_jump(
    kind: SpecialKind,
    parameter: &'static str,
    bracket: &Bracket,
    index: usize,
    at: &str,
) -> SpecialPoint {
    let (lo, hi) = (&bracket.lo, &bracket.hi);
    let mu = |n: &Node| multipliers(&n.map.jac_x)[0];
    let detail = format!(
        "the multiplier jumps across {} at {at} (nonsmooth): {:.6} → {:.6}, impacts {:?} → {:?}",
        if kind == SpecialKind::SaddleNode {
            "+1"
        } else {
            "−1"
        },
        mu(lo),
        mu(hi),
        lo.map.impacts,
        hi.map.impacts
    );
    special(kind, parameter, bracket, index, false, detail)
}

const MULTIPLIER_TESTS: [SpecialKind; 2] = [SpecialKind::SaddleNode, SpecialKind::PeriodDoubling];

/// Detects and locates the special points between two accepted points.
fn detect(runner: &mut Runner, a: &Node, b: &Node, index: usize) -> Vec<SpecialPoint> {
    let parameter = runner.setup.param.name();
    let mut found = Vec::new();
    if Test::Chatter.class(a) != Test::Chatter.class(b) {
        // The border: the multipliers jump from 0 (stick forgets the start) to those of the
        // orbit without stick, and the impacts before the bypass are not geometry.
        let bracket = locate_border(runner, a, b);
        let detail = format!(
            "the family leaves complete chatter: stick time {:e} at the end of the bracket with \
             stick ({} impacts before the bypass), none at the other ({} impacts)",
            bracket.lo.map.min_stick_time, bracket.lo.map.impacts[0], bracket.hi.map.impacts[0]
        );
        found.push(special(
            SpecialKind::Border,
            parameter,
            &bracket,
            index,
            true,
            detail,
        ));
        // Beyond the border the bracket's end is not a fixed point: the multipliers compared
        // are those of the two branch points.
        for kind in MULTIPLIER_TESTS {
            if Test::Smooth(kind).class(a) != Test::Smooth(kind).class(b) {
                let mut jump = multiplier_jump(kind, parameter, &bracket, index, "the border");
                let mu = |n: &Node| multipliers(&n.map.jac_x)[0];
                jump.detail = format!(
                    "the multiplier passes {} between points {index} and {} across the border \
                     (nonsmooth): {:.6} → {:.6}",
                    if kind == SpecialKind::SaddleNode {
                        "+1"
                    } else {
                        "−1"
                    },
                    index + 1,
                    mu(a),
                    mu(b)
                );
                found.push(jump);
            }
        }
        return found;
    }
    // The grazings one by one from `a` (several may lie between two points).
    let mut from = a.clone();
    for _ in 0..500 {
        if Test::Impacts.class(&from) == Test::Impacts.class(b) {
            break;
        }
        let bracket = bisect(runner, Test::Impacts, &from, b);
        let (lo, hi) = (&bracket.lo, &bracket.hi);
        let detail = format!(
            "impacts per return {:?} → {:?}; slowest impact {:e} → {:e}",
            lo.map.impacts, hi.map.impacts, lo.map.min_impact_speed, hi.map.min_impact_speed
        );
        found.push(special(
            SpecialKind::Grazing,
            parameter,
            &bracket,
            index,
            true,
            detail,
        ));
        if bracket.failure.is_some() {
            break;
        }
        from = bracket.hi;
    }
    for kind in MULTIPLIER_TESTS {
        let test = Test::Smooth(kind);
        if test.class(a) == test.class(b) {
            continue;
        }
        let bracket = bisect(runner, test, a, b);
        if bracket.lo.map.impacts != bracket.hi.map.impacts {
            found.push(multiplier_jump(
                kind,
                parameter,
                &bracket,
                index,
                "a grazing",
            ));
            continue;
        }
        let mu = |n: &Node| multipliers(&n.map.jac_x)[0];
        let detail = format!("multiplier {:.9} → {:.9}", mu(&bracket.lo), mu(&bracket.hi));
        found.push(special(kind, parameter, &bracket, index, true, detail));
    }
    found.sort_by(|x, y| {
        let key = |s: &SpecialPoint| (s.value - a.u[2]).abs();
        key(x).total_cmp(&key(y))
    });
    found
}

/// What the plain branch does where the impacts per return change between two points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtGrazing {
    /// Locate the grazing by bisection and go on; where it cannot be located the step may
    /// have landed on another piece of the family, and the branch stops with that reason.
    Locate,
    /// Past the border, stop at the first change (`Stop::HandedOver`, the point before it
    /// the last): the branch across grazings takes over from there and locates it.
    HandOver,
}

/// Continues the branch through the fixed point `start` of `setup` (its parameter value the
/// start), first towards `settings.to` or along `direction` when given.
pub fn continue_branch(
    setup: &MapSetup,
    start: &FixedPoint,
    settings: &Settings,
    direction: Option<Vector3<f64>>,
) -> Result<Branch, ContinuationError> {
    continue_branch_with(setup, start, settings, direction, AtGrazing::Locate)
}

/// [`continue_branch`], with the policy at a change in the impacts per return.
pub fn continue_branch_with(
    setup: &MapSetup,
    start: &FixedPoint,
    settings: &Settings,
    direction: Option<Vector3<f64>>,
    at_grazing: AtGrazing,
) -> Result<Branch, ContinuationError> {
    settings.validate()?;
    setup.validate()?;
    let hint = direction.unwrap_or(Vector3::new(0.0, 0.0, settings.sense()));
    let u0 = Vector3::new(start.x[0], start.x[1], setup.value());
    let first = Node {
        tangent: tangent(&start.map, &hint),
        u: u0,
        map: start.map.clone(),
        iterations: start.iterations,
    };
    let mut runner = Runner {
        setup,
        settings,
        evaluations: 0,
    };
    let parameter = setup.param.name();
    let mut points = vec![point_of(&first, 0, 0.0)];
    let mut special = Vec::new();
    let mut warnings = Vec::new();
    let start_stop_speed = first.map.min_stop_impact_speed;
    let mut node = first;
    let mut h = settings.step;
    let stop = loop {
        if points.len() >= settings.max_points {
            break Stop::MaxPoints;
        }
        let predicted = node.u + node.tangent * h;
        let corrected = runner.correct(&predicted, &node.tangent);
        let refused =
            match corrected {
                Ok((u, map, iterations)) => {
                    let t = tangent(&map, &node.tangent);
                    let cosine = t.dot(&node.tangent);
                    if let Some(reason) =
                        settings.refused_turn((u - node.u).dot(&node.tangent), cosine, true)
                    {
                        Some(reason)
                    } else {
                        let next = Node {
                            u,
                            map,
                            tangent: t,
                            iterations,
                        };
                        let index = points.len() - 1;
                        let past_border = special
                            .iter()
                            .any(|s: &SpecialPoint| s.kind == SpecialKind::Border)
                            && node.map.complete_chatters == 0
                            && next.map.complete_chatters == 0;
                        if at_grazing == AtGrazing::HandOver
                            && past_border
                            && node.map.impacts != next.map.impacts
                        {
                            break Stop::HandedOver {
                                reason: format!(
                                    "the impacts per return change {:?} → {:?} between point \
                                 {index} ({parameter} = {}) and the next step ({parameter} = \
                                 {}): the branch across grazings takes over from point {index}",
                                    node.map.impacts, next.map.impacts, node.u[2], next.u[2]
                                ),
                            };
                        }
                        let found = detect(&mut runner, &node, &next, index);
                        // A grazing that cannot be located between two points: the corrector may
                        // have landed on another piece of the family (measured from 0.0195 with
                        // the default steps: past 0.02006 it follows an unstable family the
                        // simulator does not connect to). Stop there, the last good point kept.
                        if let Some(g) = found
                            .iter()
                            .find(|s| s.kind == SpecialKind::Grazing && !s.located)
                        {
                            let g = g.clone();
                            special.extend(found.into_iter().filter(|s| {
                                (s.value - node.u[2]).abs() < (g.value - node.u[2]).abs()
                            }));
                            let [a, b] = g.bracket;
                            special.push(g.clone());
                            break Stop::Failed {
                                reason: format!(
                                    "lost the branch after point {index} ({parameter} = {}): it \
                                 jumped across a grazing at {parameter} ∈ [{}, {}] ({}); \
                                 rerun with --through-grazings",
                                    node.u[2],
                                    a.min(b),
                                    a.max(b),
                                    g.detail
                                ),
                            };
                        }
                        special.extend(found);
                        let folds = node.tangent[2] * next.tangent[2] < 0.0;
                        let has_fold = special.iter().any(|s: &SpecialPoint| {
                            s.point.index == index && s.kind == SpecialKind::SaddleNode
                        });
                        if folds && !has_fold {
                            warnings.push(format!(
                            "the branch turns back in {parameter} between points {index} and {} \
                             ({parameter} ≈ {:.12}) without a multiplier through +1: a nonsmooth \
                             fold or a jump between branches",
                            index + 1,
                            next.u[2]
                        ));
                        }
                        points.push(point_of(&next, index + 1, h));
                        node = next;
                        if iterations <= 3 {
                            h = (h * 1.5).min(settings.step_max);
                        }
                        None
                    }
                }
                Err(e) => Some(e.to_string()),
            };
        if let Some(reason) = refused {
            h *= 0.5;
            if h < settings.step_min {
                if let Some(grazing) =
                    stop_grazing(start_stop_speed, &node, parameter, points.len() - 1)
                {
                    special.push(grazing);
                }
                break Stop::step_underflow(
                    points.len() - 1,
                    parameter,
                    node.u[2],
                    &reason,
                    settings,
                );
            }
            continue;
        }
        if let Some(stop) = settings.interval_stop(node.u[2]) {
            break stop;
        }
    };
    Ok(Branch {
        parameter,
        returns: setup.returns,
        points,
        special,
        warnings,
        stop,
        evaluations: runner.evaluations,
    })
}

/// The start of the doubled branch at a period-doubling point of `setup` (period k): a fixed
/// point of `P^{2k}` near the flip direction, off the period-k orbit, and the direction away
/// from the period-doubling point.
pub fn doubled_start(
    setup: &MapSetup,
    pd: &SpecialPoint,
    amplitude: f64,
    settings: &Settings,
) -> Result<(MapSetup, FixedPoint, Vector3<f64>), ContinuationError> {
    let doubled = MapSetup {
        returns: 2 * setup.returns,
        ..setup.at(pd.value)
    };
    let v = flip_direction(&pd.point.jac_x);
    let centre = Vector3::new(pd.point.lift, pd.point.velocity, pd.value);
    let d = Vector3::new(v[0], v[1], 0.0);
    let mut runner = Runner {
        setup: &doubled,
        settings,
        evaluations: 0,
    };
    let mut last = None;
    // The smallest amplitude first: from too far the corrector may land on another period-2k
    // orbit (measured at the first doubling: from 1e-5 it found one 1.1e-5 below in q).
    for s in [1.0, -1.0, 10.0, -10.0, 100.0, -100.0].map(|f| f * amplitude) {
        match runner.correct(&(centre + d * s), &d) {
            Ok((u, map, iterations)) => {
                // The period-k orbit is a fixed point of P^{2k} too: refuse it.
                let single = setup.at(u[2]).eval(&x_of(&u))?;
                let off = (single.point - x_of(&u)).amax();
                if off > 1e3 * settings.newton.tolerance {
                    let away = u - centre;
                    let fixed = FixedPoint {
                        x: x_of(&u),
                        residual: (map.point - x_of(&u)).amax(),
                        map,
                        iterations,
                    };
                    return Ok((doubled.at(u[2]), fixed, away / away.norm()));
                }
                last = Some(format!(
                    "the corrector returned to the period-{} orbit (P^k(x) − x = {off:e})",
                    setup.returns
                ));
            }
            Err(e) => last = Some(e.to_string()),
        }
    }
    Err(ContinuationError::Invalid(format!(
        "no doubled orbit found at the period doubling {} = {}: {}",
        pd.parameter,
        pd.value,
        last.unwrap_or_default()
    )))
}
