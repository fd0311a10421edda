//! Plane geometry of the signed homoclinic test on the sphere: a chart about a point of the
//! sphere, the winding number of a closed curve about a point, and the signed distance of a
//! point from an open polyline.

use crate::model::State;

/// Stereographic coordinates on the sphere `|y − centre| = |s − centre|` about its point `s`
/// (projected from the antipode of `s`, in units of the radius): `s` maps to the origin, and
/// near it the chart is the tangent plane. Defined on the whole sphere but the antipode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chart {
    centre: State<3>,
    radius: f64,
    n: State<3>,
    u: State<3>,
    v: State<3>,
}

impl Chart {
    pub fn new(centre: State<3>, s: State<3>) -> Self {
        let radius = (s - centre).norm();
        let n = (s - centre) / radius;
        // Any unit vector not along n, then an orthonormal pair in the tangent plane.
        let helper = if n[0].abs() < 0.9 {
            State::<3>::new(1.0, 0.0, 0.0)
        } else {
            State::<3>::new(0.0, 1.0, 0.0)
        };
        let u = n.cross(&helper).normalize();
        let v = n.cross(&u);
        Self {
            centre,
            radius,
            n,
            u,
            v,
        }
    }

    /// The chart coordinates of a point of the sphere (its direction from the centre).
    pub fn coordinates(&self, y: &State<3>) -> (f64, f64) {
        let w = (y - self.centre).normalize();
        let k = 2.0 / (1.0 + w.dot(&self.n));
        (k * w.dot(&self.u), k * w.dot(&self.v))
    }
}

/// The winding number of the closed polygon `curve` about `p` (the sum of the turning angles
/// seen from `p`, over 2π); None if `p` lies on the polygon.
pub fn winding_number(curve: &[(f64, f64)], p: (f64, f64)) -> Option<i32> {
    let n = curve.len();
    let mut total = 0.0;
    for k in 0..n {
        let a = (curve[k].0 - p.0, curve[k].1 - p.1);
        let b = (curve[(k + 1) % n].0 - p.0, curve[(k + 1) % n].1 - p.1);
        let cross = a.0 * b.1 - a.1 * b.0;
        let dot = a.0 * b.0 + a.1 * b.1;
        if cross == 0.0 && dot <= 0.0 {
            return None;
        }
        total += cross.atan2(dot);
    }
    Some((total / std::f64::consts::TAU).round() as i32)
}

/// The point of an open polyline nearest to `p`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Nearest {
    /// Its segment and the fraction along it.
    pub segment: usize,
    pub fraction: f64,
    pub distance: f64,
    /// `±distance`: positive with `p` on the left of the polyline's direction. At a vertex the
    /// side is taken from the mean of the two segments' directions, so the sign is that of the
    /// polyline's side everywhere but at its two ends.
    pub signed: f64,
    /// The nearest point is an end of the polyline: `p` is beyond it, and the sign says
    /// nothing about a crossing.
    pub at_end: bool,
}

fn cross(a: (f64, f64), b: (f64, f64)) -> f64 {
    a.0 * b.1 - a.1 * b.0
}

fn unit(a: (f64, f64)) -> (f64, f64) {
    let n = a.0.hypot(a.1);
    if n > 0.0 { (a.0 / n, a.1 / n) } else { a }
}

/// The nearest point of the open polyline `arc` (at least two points) to `p`.
pub fn nearest(arc: &[(f64, f64)], p: (f64, f64)) -> Option<Nearest> {
    if arc.len() < 2 {
        return None;
    }
    let mut best: Option<Nearest> = None;
    for k in 0..arc.len() - 1 {
        let (a, b) = (arc[k], arc[k + 1]);
        let d = (b.0 - a.0, b.1 - a.1);
        let len2 = d.0 * d.0 + d.1 * d.1;
        let t = if len2 > 0.0 {
            (((p.0 - a.0) * d.0 + (p.1 - a.1) * d.1) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = (a.0 + t * d.0, a.1 + t * d.1);
        let distance = (p.0 - q.0).hypot(p.1 - q.1);
        if best.is_none_or(|n| distance < n.distance) {
            best = Some(Nearest {
                segment: k,
                fraction: t,
                distance,
                signed: f64::NAN,
                at_end: false,
            });
        }
    }
    let mut n = best?;
    let last = arc.len() - 2;
    let dir = |k: usize| unit((arc[k + 1].0 - arc[k].0, arc[k + 1].1 - arc[k].1));
    let (k, t) = (n.segment, n.fraction);
    let (q, direction) = if t == 0.0 && k > 0 {
        let (d0, d1) = (dir(k - 1), dir(k));
        (arc[k], (d0.0 + d1.0, d0.1 + d1.1))
    } else if t == 1.0 && k < last {
        let (d0, d1) = (dir(k), dir(k + 1));
        (arc[k + 1], (d0.0 + d1.0, d0.1 + d1.1))
    } else {
        let a = arc[k];
        let d = dir(k);
        (
            (
                a.0 + t * (arc[k + 1].0 - a.0),
                a.1 + t * (arc[k + 1].1 - a.1),
            ),
            d,
        )
    };
    n.at_end = (k == 0 && t == 0.0) || (k == last && t == 1.0);
    n.signed = n.distance * cross(direction, (p.0 - q.0, p.1 - q.1)).signum();
    Some(n)
}
