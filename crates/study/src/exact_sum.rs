//! Exact sums of `f64` values, so that Monte Carlo statistics do not depend
//! on the order the launches are added in: one run, K shards merged, any
//! thread count, an interrupted run resumed — all give the same bits.
//!
//! Every finite double is an integer times a power of two between 2⁻¹⁰⁷⁴
//! and 2¹⁰²³; [`ExactSum`] keeps the sum as a fixed-point number of 68
//! 32-bit digits (carry-save in `i64`, a superaccumulator in the manner of
//! Kulisch and of Neal, "Fast exact summation using small and large
//! superaccumulators", 2015), so every addition is exact. It is read out
//! through double-double arithmetic (Dekker 1971), which keeps ≈ 106 bits.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Bits below 2⁰ covered: the smallest subnormal is 2⁻¹⁰⁷⁴.
const OFFSET: i32 = 1074;
/// Digits of 32 bits: 2098 bits of doubles plus 64 of headroom for sums.
const LIMBS: usize = 68;
/// Additions between carry propagations: each adds less than 2³² to a
/// digit, so 2³⁰ of them stay far inside an `i64`.
const ADDS_BEFORE_CARRY: u32 = 1 << 30;

/// An exact sum of finite doubles (non-finite values are not added; see
/// [`ExactSum::add`]).
#[derive(Clone, Copy)]
pub struct ExactSum {
    digits: [i64; LIMBS],
    pending: u32,
}

impl Default for ExactSum {
    fn default() -> Self {
        Self {
            digits: [0; LIMBS],
            pending: 0,
        }
    }
}

/// Equal when the sums are equal (compared in canonical form).
impl PartialEq for ExactSum {
    fn eq(&self, other: &Self) -> bool {
        let (mut a, mut b) = (*self, *other);
        a.carry();
        b.carry();
        a.digits == b.digits
    }
}

impl Eq for ExactSum {}

impl std::fmt::Debug for ExactSum {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ExactSum({:e})", self.value())
    }
}

impl ExactSum {
    /// Adds `x` exactly; returns false (and adds nothing) when `x` is not
    /// finite.
    pub fn add(&mut self, x: f64) -> bool {
        if !x.is_finite() {
            return false;
        }
        if x == 0.0 {
            return true;
        }
        let bits = x.to_bits();
        let exponent = ((bits >> 52) & 0x7ff) as i32;
        let fraction = bits & ((1 << 52) - 1);
        // x = ± mantissa · 2^(lsb − OFFSET), lsb ≥ 0.
        let (mantissa, lsb) = match exponent {
            0 => (fraction, 0),
            e => (fraction | (1 << 52), e - 1),
        };
        let shifted = (mantissa as u128) << (lsb % 32);
        let first = (lsb / 32) as usize;
        let sign = if x < 0.0 { -1 } else { 1 };
        for (k, digit) in (first..LIMBS).zip([shifted, shifted >> 32, shifted >> 64]) {
            self.digits[k] += sign * (digit & 0xffff_ffff) as i64;
        }
        self.pending += 1;
        if self.pending >= ADDS_BEFORE_CARRY {
            self.carry();
        }
        true
    }

    /// Adds another exact sum.
    pub fn merge(&mut self, other: &ExactSum) {
        // Both in canonical form first: digits below 2³², no overflow.
        self.carry();
        let mut o = *other;
        o.carry();
        for (a, b) in self.digits.iter_mut().zip(&o.digits) {
            *a += b;
        }
        self.carry();
    }

    /// Propagates carries: every digit in [0, 2³²) but the top one, which
    /// holds the sign. The form is canonical: equal sums, equal digits.
    fn carry(&mut self) {
        for k in 0..LIMBS - 1 {
            let c = self.digits[k] >> 32;
            self.digits[k] -= c << 32;
            self.digits[k + 1] += c;
        }
        self.pending = 0;
    }

    /// The sum as a double-double (hi, lo), hi the nearest double (to
    /// within an ulp) and hi + lo good to ≈ 106 bits.
    pub fn value_dd(&self) -> (f64, f64) {
        let mut s = *self;
        s.carry();
        // Canonical form is two's complement over the digits: read a
        // negative sum as minus its magnitude.
        let negative = s.digits[LIMBS - 1] < 0;
        if negative {
            for d in &mut s.digits {
                *d = -*d;
            }
            s.carry();
        }
        let mut acc = (0.0, 0.0);
        for k in (0..LIMBS).rev() {
            let d = s.digits[k];
            if d != 0 {
                acc = dd_add(acc, (d as f64 * pow2(32 * k as i32 - OFFSET), 0.0));
            }
        }
        match negative {
            true => (-acc.0, -acc.1),
            false => acc,
        }
    }

    /// The sum, rounded to a double.
    pub fn value(&self) -> f64 {
        let (hi, lo) = self.value_dd();
        hi + lo
    }
}

/// 2^e exactly (0 below the subnormals, ∞ above the largest double).
fn pow2(e: i32) -> f64 {
    match e {
        ..=-1075 => 0.0,
        -1074..=-1023 => f64::from_bits(1u64 << (e + OFFSET)),
        -1022..=1023 => f64::from_bits(((e + 1023) as u64) << 52),
        _ => f64::INFINITY,
    }
}

/// (a, b) → (s, e) with s = fl(a + b) and a + b = s + e exactly.
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let v = s - a;
    (s, (a - (s - v)) + (b - v))
}

/// Double-double addition.
pub(crate) fn dd_add(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let (s, e) = two_sum(a.0, b.0);
    let (hi, lo) = two_sum(s, e + a.1 + b.1);
    (hi, lo)
}

/// Double-double product.
pub(crate) fn dd_mul(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let p = a.0 * b.0;
    let e = a.0.mul_add(b.0, -p) + (a.0 * b.1 + a.1 * b.0);
    two_sum(p, e)
}

/// Double-double divided by a double.
pub(crate) fn dd_div(a: (f64, f64), d: f64) -> (f64, f64) {
    let q1 = a.0 / d;
    let r = dd_add(a, dd_mul((q1, 0.0), (-d, 0.0)));
    let q2 = r.0 / d;
    two_sum(q1, q2)
}

/// Serialised as its non-zero digits, `[[index, digit], …]`, after carries.
impl Serialize for ExactSum {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = *self;
        s.carry();
        let digits: Vec<(usize, i64)> = s
            .digits
            .iter()
            .enumerate()
            .filter(|(_, d)| **d != 0)
            .map(|(k, d)| (k, *d))
            .collect();
        digits.serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for ExactSum {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let digits: Vec<(usize, i64)> = Vec::deserialize(deserializer)?;
        let mut s = ExactSum::default();
        for (k, d) in digits {
            let slot = s
                .digits
                .get_mut(k)
                .ok_or_else(|| serde::de::Error::custom(format!("digit {k} out of range")))?;
            *slot = d;
        }
        s.carry();
        Ok(s)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn sum_of(values: &[f64]) -> ExactSum {
        let mut s = ExactSum::default();
        for v in values {
            s.add(*v);
        }
        s
    }

    #[test]
    fn sums_that_floating_point_gets_wrong_are_exact() {
        // 1e16 + 1 − 1e16 is 0 in doubles; 0.1 + 0.2 is not 0.3.
        assert_eq!(sum_of(&[1e16, 1.0, -1e16]).value(), 1.0);
        assert_eq!(sum_of(&[1e300, 1e-300, -1e300]).value(), 1e-300);
        // Ten times the double nearest 0.1 is 1 + 5.6e-17, which rounds
        // to 1; adding in doubles gives 0.9999999999999999.
        assert_eq!(sum_of(&[0.1; 10]).value(), 1.0);
        assert_ne!([0.1f64; 10].iter().sum::<f64>(), 1.0);
        assert_eq!(
            sum_of(&[f64::MIN_POSITIVE / 4.0, -f64::MIN_POSITIVE / 4.0]).value(),
            0.0
        );
        assert_eq!(sum_of(&[-3.5, 1.25]).value(), -2.25);
    }

    #[test]
    fn order_and_grouping_do_not_change_a_bit() {
        let values: Vec<f64> = (0..1000)
            .map(|i| ((i as f64) * 0.7315).sin() * 10f64.powi(i % 17 - 8))
            .collect();
        let forward = sum_of(&values);
        let mut reversed: Vec<f64> = values.clone();
        reversed.reverse();
        let backward = sum_of(&reversed);
        let mut halves = sum_of(&values[..333]);
        halves.merge(&sum_of(&values[333..]));
        assert_eq!(forward, backward);
        assert_eq!(forward, halves);
        assert_eq!(forward.value().to_bits(), halves.value().to_bits());
        let json = serde_json::to_string(&forward).unwrap();
        let back: ExactSum = serde_json::from_str(&json).unwrap();
        assert_eq!(back, forward);
    }

    #[test]
    fn non_finite_values_are_not_added() {
        let mut s = ExactSum::default();
        assert!(!s.add(f64::NAN) && !s.add(f64::INFINITY));
        assert!(s.add(2.0));
        assert_eq!(s.value(), 2.0);
    }
}
