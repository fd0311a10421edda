//! Pipe friction (hydraulics.md §7): the Darcy–Weisbach pressure gradient of a fully developed
//! flow and the frequency-dependent (unsteady) laminar wall shear, for the method-of-
//! characteristics line ([`super::moc_line`]).
//!
//! - **Steady**: `∂p/∂x = f·ρ·u·|u|/(2d)`, `u = Q/Ap`, `Re = |u|·d/ν`; `f = 64/Re` below
//!   Re 2300, Colebrook–White above (iterated to the last bit), with the wall roughness ε.
//! - **Unsteady**: Zielke's laminar weighting function in dimensionless time `τ = 4νt/d²`,
//!   `∂p/∂x|ᵤ = ρ·(16ν/d²)·∫ W(τ − τ')·∂u/∂t' dt'`, approximated by a sum of exponentials
//!   `W ≈ Σ m_k·exp(−n_k·τ)` whose coefficients come from Zielke's exact series itself
//!   ([`Weighting::zielke`]), on top of the steady gradient.

use serde::{Deserialize, Serialize};

use crate::model::DomainError;

/// Below this Reynolds number the flow is laminar.
pub const LAMINAR_LIMIT: f64 = 2300.0;

/// Kinematic viscosity of water at 20 °C (m²/s): μ = 1.0016 mPa·s over ρ = 998.2 kg/m³.
pub const WATER_VISCOSITY: f64 = 1.004e-6;

/// Which wall friction the line carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FrictionModel {
    /// A lossless line.
    #[default]
    None,
    /// Quasi-steady Darcy–Weisbach at the instantaneous flow.
    Steady,
    /// Quasi-steady plus Zielke's laminar frequency-dependent term.
    Unsteady,
}

/// The Darcy friction factor at Reynolds number `re` (≥ 0) and relative roughness `ε/d`:
/// `64/Re` below [`LAMINAR_LIMIT`], Colebrook–White above.
pub fn darcy_factor(re: f64, relative_roughness: f64) -> f64 {
    if re < LAMINAR_LIMIT {
        64.0 / re
    } else {
        colebrook(re, relative_roughness)
    }
}

/// Colebrook–White, `1/√f = −2·log10(ε/(3.7d) + 2.51/(Re·√f))`, by Newton's method in
/// `x = 1/√f` on `g(x) = x + 2·log10(A + B·x)` (`A = ε/(3.7d)`, `B = 2.51/Re`; g is increasing
/// and concave, so Newton from Haaland's value converges in three or four passes); see
/// [`colebrook_from`] for when it stops.
pub fn colebrook(re: f64, relative_roughness: f64) -> f64 {
    let guess = 1.0 / haaland(re, relative_roughness).sqrt();
    colebrook_from(re, relative_roughness, guess).0
}

/// [`colebrook`] from a guess `x = 1/√f` (a section's last value: the friction factor changes
/// little from one step to the next, so one or two passes do); returns `f` and its `x`. Newton
/// converges quadratically here, so once a correction is below 1e-8 of x, what it leaves is
/// of the order of its square, below the last bit: it stops after applying that correction
/// (or after 50, which it never needs).
pub fn colebrook_from(re: f64, relative_roughness: f64, guess: f64) -> (f64, f64) {
    let mut x = guess;
    for _ in 0..50 {
        let step = newton_step(re, relative_roughness, x);
        x -= step;
        if step.abs() <= 1e-8 * x {
            break;
        }
    }
    (1.0 / (x * x), x)
}

/// One Newton pass of Colebrook–White from `x = 1/√f`: `f` and `x` after it.
pub fn colebrook_pass(re: f64, relative_roughness: f64, x: f64) -> (f64, f64) {
    let x = x - newton_step(re, relative_roughness, x);
    (1.0 / (x * x), x)
}

/// Newton's correction `g(x)/g'(x)` for Colebrook–White in `x = 1/√f`.
fn newton_step(re: f64, relative_roughness: f64, x: f64) -> f64 {
    let a = relative_roughness / 3.7;
    let b = 2.51 / re;
    let k = 2.0 / std::f64::consts::LN_10;
    let inner = a + b * x;
    (x + 2.0 * inner.log10()) / (1.0 + k * b / inner)
}

/// Haaland's explicit approximation of Colebrook–White (within about 2 %).
pub fn haaland(re: f64, relative_roughness: f64) -> f64 {
    let x = -1.8 * ((relative_roughness / 3.7).powf(1.11) + 6.9 / re).log10();
    1.0 / (x * x)
}

/// The wall of a pipe and the fluid's viscosity: what friction needs besides `LineParams`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrictionParams {
    pub model: FrictionModel,
    /// Kinematic viscosity ν (m²/s).
    pub viscosity: f64,
    /// Wall roughness ε (m), 0 for a smooth pipe.
    pub roughness: f64,
}

impl FrictionParams {
    /// A lossless line (water's viscosity, a drawn-steel wall, for when friction is switched on).
    pub const DEFAULT: FrictionParams = FrictionParams {
        model: FrictionModel::None,
        viscosity: WATER_VISCOSITY,
        roughness: 1.5e-6,
    };

    /// Checks the values against the pipe's inner diameter (m).
    pub fn validate(&self, diameter: f64) -> Result<(), DomainError> {
        let d = |name, value, domain| {
            Err(DomainError {
                name,
                value,
                domain,
            })
        };
        if !(self.viscosity.is_finite() && self.viscosity > 0.0) {
            return d("viscosity", self.viscosity, "a finite number > 0 (m²/s)");
        }
        if !(self.roughness.is_finite() && self.roughness >= 0.0) {
            return d("roughness", self.roughness, "a finite number >= 0 (m)");
        }
        if self.roughness >= diameter / 2.0 {
            return d(
                "roughness",
                self.roughness,
                "below half the inner diameter (m)",
            );
        }
        Ok(())
    }
}

impl Default for FrictionParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The steady friction of one pipe, ready to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SteadyFriction {
    density: f64,
    diameter: f64,
    area: f64,
    viscosity: f64,
    relative_roughness: f64,
    /// What every step would recompute, once: `32ρν/(d²·Ap)`, `ρ/(2·d·Ap²)` (so that
    /// `R = f·gain·|q|`) and `d/(Ap·ν)` (so that `Re = |q|·that`).
    laminar: f64,
    turbulent_gain: f64,
    reynolds_per_flow: f64,
}

impl SteadyFriction {
    pub fn new(density: f64, diameter: f64, friction: &FrictionParams) -> Self {
        let area = std::f64::consts::PI * diameter * diameter / 4.0;
        let viscosity = friction.viscosity;
        Self {
            density,
            diameter,
            area,
            viscosity,
            relative_roughness: friction.roughness / diameter,
            laminar: 32.0 * density * viscosity / (diameter * diameter * area),
            turbulent_gain: density / (2.0 * diameter * area * area),
            reynolds_per_flow: diameter / (area * viscosity),
        }
    }

    /// The Reynolds number at flow `q` (m³/s).
    pub fn reynolds(&self, q: f64) -> f64 {
        (q / self.area).abs() * self.diameter / self.viscosity
    }

    /// `R(q)` with `∂p/∂x = R(q)·q` (Pa·s/m⁴): `f·ρ·|u|/(2·d·Ap)`, finite at q = 0, where the
    /// flow is laminar and `R = 32·ρ·ν/(d²·Ap)`.
    pub fn resistance(&self, q: f64) -> f64 {
        self.resistance_from(q, &mut 0.0)
    }

    /// [`SteadyFriction::resistance`] for a section that evaluates it every step, keeping the
    /// turbulent `x = 1/√f` of its last call in `guess` (0: none yet). From a last value it
    /// takes **one** Newton pass of Colebrook–White: its error is of the order of the square of
    /// the change of `x` since, while the MOC line's linearisation at the last flow already errs
    /// by the first power of the flow's change; in a steady flow the passes converge to the
    /// root itself (Darcy–Weisbach exactly). Without one, Colebrook is solved in full.
    pub fn resistance_from(&self, q: f64, guess: &mut f64) -> f64 {
        let re = q.abs() * self.reynolds_per_flow;
        if re < LAMINAR_LIMIT {
            self.laminar
        } else {
            let (f, x) = if *guess > 0.0 {
                colebrook_pass(re, self.relative_roughness, *guess)
            } else {
                colebrook_from(
                    re,
                    self.relative_roughness,
                    1.0 / haaland(re, self.relative_roughness).sqrt(),
                )
            };
            *guess = x;
            f * self.turbulent_gain * q.abs()
        }
    }

    /// The pressure gradient `∂p/∂x` of a fully developed flow `q` (Pa/m), `f·ρ·u·|u|/(2d)`.
    pub fn gradient(&self, q: f64) -> f64 {
        self.resistance(q) * q
    }
}

/// A sum of exponentials `W(τ) ≈ Σ m_k·exp(−n_k·τ)` standing for a weighting function.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Weighting {
    pub m: Vec<f64>,
    pub n: Vec<f64>,
}

/// Exact terms kept one by one before they are lumped.
const SINGLE_TERMS: usize = 10;
/// Zeros of J₂ used: up to λ ≈ π²·20000² ≈ 4·10⁹, far beyond `1/Δτ` of any line step here.
const LAST_ZERO: usize = 20_000;
/// A lumped group runs from zero i to zero ⌈GROUP_SPAN·i⌉ (its λ span 1.69): 39 terms in all,
/// within 0.3 % of W from τ = 1e-6 to 1 (1.5 gives 29 terms and 0.7 %, 1.2 gives 52 and 0.14 %).
const GROUP_SPAN: f64 = 1.3;

impl Weighting {
    /// Zielke's weighting function is exactly `W(τ) = Σᵢ exp(−λᵢ·τ)`, `λᵢ = j²₂,ᵢ` (the zeros of
    /// the Bessel function J₂; Zielke's own large-τ formula is its first five terms, 26.3744,
    /// 70.8493, …). Its first [`SINGLE_TERMS`] terms are kept as they are; the rest, up to the
    /// zero [`LAST_ZERO`], are lumped into groups spanning a fixed ratio of zeros, each group
    /// `G` one term with `m = |G|` and `n = |G|/Σ_G 1/λᵢ`: it has the group's value at τ = 0
    /// (its count) and its integral over τ (`Σ 1/λ`), so the Laplace transform `Σ m/(s + n)`
    /// is exact at s → 0 and s → ∞ group by group; in τ it follows W within 0.3 %
    /// (tests/pipe_friction.rs checks it against Zielke's expansion and tests/pipe_laminar.rs
    /// its transform against the Bessel-function expression).
    pub fn zielke() -> Self {
        let lambda = |i: usize| {
            let j = j2_zero(i);
            j * j
        };
        let mut m = Vec::new();
        let mut n = Vec::new();
        for i in 1..=SINGLE_TERMS {
            m.push(1.0);
            n.push(lambda(i));
        }
        let mut start = SINGLE_TERMS + 1;
        while start <= LAST_ZERO {
            let end = ((start as f64 * GROUP_SPAN).round() as usize)
                .max(start + 1)
                .min(LAST_ZERO + 1);
            let inverse: f64 = (start..end).map(|i| 1.0 / lambda(i)).sum();
            let count = (end - start) as f64;
            m.push(count);
            n.push(count / inverse);
            start = end;
        }
        Self { m, n }
    }

    /// `W(τ)` of the approximation.
    pub fn value(&self, tau: f64) -> f64 {
        self.m
            .iter()
            .zip(&self.n)
            .map(|(m, n)| m * (-n * tau).exp())
            .sum()
    }
}

/// The `s`-th positive zero of J₂ (s ≥ 1) by McMahon's asymptotic expansion to the fourth
/// correction: `β = (s + 3/4)·π`, `μ = 16`. Its error is 3e-5 at the first zero and falls as
/// `β⁻⁹` (below 1e-8 from the third zero on).
pub fn j2_zero(s: usize) -> f64 {
    let mu = 16.0;
    let beta = (s as f64 + 0.75) * std::f64::consts::PI;
    let e = 8.0 * beta;
    beta - (mu - 1.0) / e
        - 4.0 * (mu - 1.0) * (7.0 * mu - 31.0) / (3.0 * e.powi(3))
        - 32.0 * (mu - 1.0) * (83.0 * mu * mu - 982.0 * mu + 3779.0) / (15.0 * e.powi(5))
        - 64.0
            * (mu - 1.0)
            * (6949.0 * mu.powi(3) - 153_855.0 * mu * mu + 1_585_743.0 * mu - 6_277_237.0)
            / (105.0 * e.powi(7))
}
