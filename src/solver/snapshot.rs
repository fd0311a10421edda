//! The serialized form of an [`Integrator`]: every f64 as its IEEE bit pattern (u64), so that
//! a snapshot restores bit-identically whatever the serde format (serde_json's default float
//! parser is not exactly round-tripping, and NaN/inf would not survive JSON at all).

use super::series::MAX_TERMS;
use super::{Integrator, Method, N_CONT, N_STAGES, SolverStats, State};

/// Bumped when the layout changes.
const VERSION: u32 = 2;

#[derive(serde::Serialize, serde::Deserialize)]
pub(super) struct Snapshot {
    version: u32,
    method: Method,
    n: usize,
    rtol: u64,
    atol: u64,
    w: Vec<u64>,
    started: bool,
    t: u64,
    y: Vec<u64>,
    dy: Vec<u64>,
    dy_valid: bool,
    t_prev: u64,
    y_prev: Vec<u64>,
    dy_prev: Vec<u64>,
    h_step: u64,
    y_end: Vec<u64>,
    h_next: Option<u64>,
    facold: u64,
    /// N_STAGES vectors of N, concatenated.
    k: Vec<u64>,
    dense_ready: bool,
    /// N_CONT vectors of N, concatenated.
    cont: Vec<u64>,
    /// The Taylor coefficients, MAX_TERMS vectors of N, concatenated, and their order.
    series: Vec<u64>,
    order: usize,
    stats: SolverStats,
}

fn bits<const N: usize>(v: &State<N>) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn bits_all<const N: usize>(vs: &[State<N>]) -> Vec<u64> {
    vs.iter()
        .flat_map(|v| v.iter().map(|x| x.to_bits()))
        .collect()
}

fn state<const N: usize>(name: &str, b: &[u64]) -> Result<State<N>, String> {
    if b.len() != N {
        return Err(format!(
            "snapshot field {name}: {} values, expected {N}",
            b.len()
        ));
    }
    Ok(State::<N>::from_fn(|i, _| f64::from_bits(b[i])))
}

fn states<const N: usize, const K: usize>(name: &str, b: &[u64]) -> Result<[State<N>; K], String> {
    if b.len() != N * K {
        return Err(format!(
            "snapshot field {name}: {} values, expected {}",
            b.len(),
            N * K
        ));
    }
    let mut out = [State::<N>::zeros(); K];
    for (s, v) in out.iter_mut().enumerate() {
        *v = State::<N>::from_fn(|i, _| f64::from_bits(b[s * N + i]));
    }
    Ok(out)
}

impl<const N: usize> From<Integrator<N>> for Snapshot {
    fn from(s: Integrator<N>) -> Self {
        Snapshot {
            version: VERSION,
            method: s.method,
            n: N,
            rtol: s.tol.rtol.to_bits(),
            atol: s.tol.atol.to_bits(),
            w: bits(&s.w),
            started: s.started,
            t: s.t.to_bits(),
            y: bits(&s.y),
            dy: bits(&s.dy),
            dy_valid: s.dy_valid,
            t_prev: s.t_prev.to_bits(),
            y_prev: bits(&s.y_prev),
            dy_prev: bits(&s.dy_prev),
            h_step: s.h_step.to_bits(),
            y_end: bits(&s.y_end),
            h_next: s.h_next.map(f64::to_bits),
            facold: s.facold.to_bits(),
            k: bits_all(&s.k),
            dense_ready: s.dense_ready,
            cont: bits_all(&s.cont),
            series: bits_all(s.coefficients()),
            order: s.order,
            stats: s.stats,
        }
    }
}

impl<const N: usize> TryFrom<Snapshot> for Integrator<N> {
    type Error = String;
    fn try_from(s: Snapshot) -> Result<Self, String> {
        if s.version != VERSION {
            return Err(format!(
                "integrator snapshot version {} (expected {VERSION})",
                s.version
            ));
        }
        if s.n != N {
            return Err(format!(
                "integrator snapshot of dimension {} (expected {N})",
                s.n
            ));
        }
        Ok(Integrator {
            method: s.method,
            tol: super::Tolerances {
                rtol: f64::from_bits(s.rtol),
                atol: f64::from_bits(s.atol),
            },
            w: state("w", &s.w)?,
            started: s.started,
            t: f64::from_bits(s.t),
            y: state("y", &s.y)?,
            dy: state("dy", &s.dy)?,
            dy_valid: s.dy_valid,
            t_prev: f64::from_bits(s.t_prev),
            y_prev: state("y_prev", &s.y_prev)?,
            dy_prev: state("dy_prev", &s.dy_prev)?,
            h_step: f64::from_bits(s.h_step),
            y_end: state("y_end", &s.y_end)?,
            h_next: s.h_next.map(f64::from_bits),
            facold: f64::from_bits(s.facold),
            k: states::<N, N_STAGES>("k", &s.k)?,
            dense_ready: s.dense_ready,
            cont: states::<N, N_CONT>("cont", &s.cont)?,
            series: [
                states::<N, MAX_TERMS>("series", &s.series)?,
                [State::<N>::zeros(); MAX_TERMS],
            ],
            active: 0,
            orders: None,
            order: if s.order < MAX_TERMS {
                s.order
            } else {
                return Err(format!("snapshot field order: {} too large", s.order));
            },
            stats: s.stats,
        })
    }
}
