//! Automatic differentiation by Taylor-coefficient recurrences: the k-th coefficient of a
//! product, a square root and a derivative from the lower coefficients of their operands.
//!
//! A field built from these is expanded order by order: the coefficients `0..=k` of the
//! state give those of every intermediate, and the field at order `k` gives the state's
//! coefficient `k + 1` (`x[k+1] = f[k] / (k + 1)`). The cost of order `p` is `O(p²)`.

/// The most Taylor coefficients a series may have (order + 1): Jorba–Zou's order rule
/// `⌈−½·ln ε + 1⌉` gives 20 at the machine epsilon, the smallest tolerance it is given.
pub const MAX_TERMS: usize = 21;

/// Coefficient `k` of the product `a·b`: `Σ_{j=0..k} a[j]·b[k−j]`.
#[inline]
pub fn product(a: &[f64], b: &[f64], k: usize) -> f64 {
    a[..=k]
        .iter()
        .zip(b[..=k].iter().rev())
        .fold(0.0, |s, (x, y)| s + x * y)
}

/// Coefficient `k` of `s = √x` given `s[0..k]` and `x[0..=k]`:
/// `s[0] = √x[0]`, `s[k] = (x[k] − Σ_{j=1..k−1} s[j]·s[k−j]) / (2·s[0])` (from `s² = x`).
/// NaN when `x[0] < 0`; infinite for `k ≥ 1` when `x[0] = 0` (the root is not analytic there).
#[inline]
pub fn sqrt(s: &[f64], x: &[f64], k: usize) -> f64 {
    if k == 0 {
        return x[0].sqrt();
    }
    let square: f64 = (1..k).map(|j| s[j] * s[k - j]).sum();
    (x[k] - square) * 0.5 / s[0]
}

/// Coefficient `k ≥ 1` of `s = √x` ([`sqrt`], given `x[k]` and `1 / (2·s[0])`) and of the
/// product `a·s` ([`product`], given `a[0..=k]`), in one pass over the lower coefficients.
/// The square's sum is symmetric (`s[j]·s[k−j]` twice), so only its first half is summed.
///
/// Both sums run from the oldest terms to the newest: `s[k−1]`, the last order's, enters at
/// `j = 1`, last, so their chains of additions wait for it only at their ends (each order
/// waits for the last; this is the recurrences' latency, not their instruction count).
#[inline]
pub fn sqrt_and_product(
    s: &[f64],
    a: &[f64],
    x_k: f64,
    k: usize,
    inverse_twice_s0: f64,
) -> (f64, f64) {
    let (s, a) = (&s[..k], &a[..=k]);
    let half = (k - 1) / 2;
    // j = k − 1 down to half + 1: the product alone; s[k − j] runs from 1 up.
    let mut times = 0.0;
    for (&aj, &s_kj) in a[half + 1..k].iter().rev().zip(&s[1..k - half]) {
        times += aj * s_kj;
    }
    // The middle term of an even order counts once.
    let mut square = if k.is_multiple_of(2) {
        s[k / 2] * s[k / 2]
    } else {
        0.0
    };
    // j = half down to 1: both sums (the square's terms doubled, exactly); s[k − j] runs up to
    // s[k − 1].
    for ((&sj, &aj), &s_kj) in s[1..=half]
        .iter()
        .rev()
        .zip(a[1..=half].iter().rev())
        .zip(&s[k - half..])
    {
        times += aj * s_kj;
        square += (sj + sj) * s_kj;
    }
    let s_k = (x_k - square) * inverse_twice_s0;
    (s_k, (times + a[k] * s[0]) + a[0] * s_k)
}

/// Coefficient `k` of a constant: the constant at order 0, zero above. A field written with it
/// serves as its own recurrence: at `k = 0` it is the field, at `k > 0` its coefficient `k`.
#[inline]
pub fn constant(value: f64, k: usize) -> f64 {
    if k == 0 { value } else { 0.0 }
}

/// `1 / (k + 1)` for every order, so the recurrences multiply instead of divide.
const RECIPROCALS: [f64; MAX_TERMS] = {
    let mut r = [0.0; MAX_TERMS];
    let mut k = 0;
    while k < MAX_TERMS {
        r[k] = 1.0 / (k + 1) as f64;
        k += 1;
    }
    r
};

/// `1 / (k + 1)`, the factor taking coefficient `k` of `x'` to coefficient `k + 1` of `x`.
#[inline]
pub fn reciprocal(k: usize) -> f64 {
    RECIPROCALS.get(k).copied().unwrap_or(1.0 / (k + 1) as f64)
}

/// Coefficient `k + 1` of `x` from coefficient `k` of `x' = f`: `f[k] / (k + 1)`.
#[inline]
pub fn integrate(f_k: f64, k: usize) -> f64 {
    f_k * reciprocal(k)
}

/// Evaluates `Σ c[k]·τ^k` (Horner).
#[inline]
pub fn horner(c: &[f64], tau: f64) -> f64 {
    let mut v = 0.0;
    for &a in c.iter().rev() {
        v = v * tau + a;
    }
    v
}

/// Evaluates `Σ c[k]·τ^k` as `E(τ²) + τ·O(τ²)`, its even and odd parts: two Horner chains of
/// half the length, which the processor runs side by side. The value of [`horner`] up to
/// rounding in about half the latency, for a search whose evaluations follow one another.
#[inline]
pub fn horner_even_odd(c: &[f64], tau: f64) -> f64 {
    horner_even_odd_by(c, 0.0, |&a| a, tau)
}

/// [`horner_even_odd`] of every component of a polynomial with vector coefficients (the same
/// operations on each, so the same values as on its components).
#[inline]
pub fn horner_even_odd_vector<const N: usize>(c: &[super::State<N>], tau: f64) -> super::State<N> {
    horner_even_odd_by(c, super::State::<N>::zeros(), |&a| a, tau)
}

/// The even-and-odd Horner scheme of [`horner_even_odd`] over the coefficients `project(c[k])`,
/// for scalars, vectors or one component of vectors alike.
#[inline]
pub fn horner_even_odd_by<C, T>(c: &[C], zero: T, project: impl Fn(&C) -> T, tau: f64) -> T
where
    T: Copy + std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
{
    let tau2 = tau * tau;
    let pairs = c.chunks_exact(2);
    // An odd number of coefficients leaves the highest, of even degree, to start with.
    let (mut even, mut odd) = match pairs.remainder() {
        [top] => (project(top), zero),
        _ => (zero, zero),
    };
    for pair in pairs.rev() {
        even = even * tau2 + project(&pair[0]);
        odd = odd * tau2 + project(&pair[1]);
    }
    even + odd * tau
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coefficients of a function with known expansion, through the recurrences.
    #[test]
    fn sqrt_of_one_plus_t_matches_the_binomial_series() {
        // x = 1 + 2t + t² = (1 + t)²: √x = 1 + t exactly.
        let x = [1.0, 2.0, 1.0, 0.0, 0.0, 0.0, 0.0];
        let mut s = [0.0; 7];
        for k in 0..7 {
            s[k] = sqrt(&s, &x, k);
        }
        assert_eq!(&s, &[1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        // x = 1 + t: binomial coefficients of 1/2.
        let x = [1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let mut s = [0.0; 7];
        let mut binom = 1.0;
        for k in 0..7 {
            s[k] = sqrt(&s, &x, k);
            assert!((s[k] - binom).abs() < 1e-15, "k = {k}: {} vs {binom}", s[k]);
            binom *= (0.5 - k as f64) / (k + 1) as f64;
        }
    }

    #[test]
    fn product_is_the_cauchy_product() {
        // (1 + t)·(1 − t) = 1 − t².
        let a = [1.0, 1.0, 0.0];
        let b = [1.0, -1.0, 0.0];
        let c: Vec<f64> = (0..3).map(|k| product(&a, &b, k)).collect();
        assert_eq!(c, vec![1.0, 0.0, -1.0]);
        assert_eq!(horner(&[1.0, 2.0, 3.0], 2.0), 17.0);
        // Both parities of length, against Horner.
        assert_eq!(horner_even_odd(&[1.0, 2.0, 3.0], 2.0), 17.0);
        assert_eq!(horner_even_odd(&[1.0, 2.0, 3.0, -1.0], 2.0), 9.0);
        assert_eq!(horner_even_odd(&[], 2.0), 0.0);
        let c = [0.3, -1.2, 0.7, 0.05, -0.01, 2e-3, -4e-4, 1e-5, 3e-6];
        for tau in [-0.9, 0.01, 0.37, 1.5] {
            let (a, b) = (horner(&c, tau), horner_even_odd(&c, tau));
            assert!(
                (a - b).abs() <= 1e-15 * c.iter().map(|v| v.abs()).sum::<f64>(),
                "{a} {b}"
            );
        }
        assert_eq!(integrate(6.0, 2), 2.0);
    }

    /// The joint pass against the separate recurrences, order by order.
    #[test]
    fn sqrt_and_product_matches_sqrt_and_product_apart() {
        let x = [4.0, 1.0, -0.5, 0.25, 0.1, -0.3, 0.05, 0.0];
        let a = [0.3, -1.0, 0.2, 0.7, -0.05, 0.01, 0.4, -0.2];
        let mut s = [0.0; 8];
        s[0] = sqrt(&s, &x, 0);
        for k in 1..8 {
            let (s_k, times) = sqrt_and_product(&s, &a, x[k], k, 0.5 / s[0]);
            s[k] = sqrt(&s, &x, k);
            assert!((s_k - s[k]).abs() <= 1e-15, "k = {k}: {s_k} vs {}", s[k]);
            let expected = product(&a, &s, k);
            assert!(
                (times - expected).abs() <= 1e-15,
                "k = {k}: {times} vs {expected}"
            );
        }
    }
}
