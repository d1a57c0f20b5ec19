//! The bipolar sigmoid `f(x) = (1 - e^-x) / (1 + e^-x) = tanh(x / 2)`, range
//! `(-1, 1)`, and its derivative `f'(x) = (1 - f(x)^2) / 2`.
//!
//! It is evaluated as `f(x) = sign(x) (-m / (2 + m))` with `m = expm1(-|x|)`, and `expm1`
//! is computed here with plain multiplies and adds (range reduction by
//! `ln 2`, a degree-13 Taylor polynomial) rather than by the C library:
//! that is about five times faster than `tanh` from libm, vectorises over a
//! layer, and gives the same bits on every x86-64 machine, since it uses no
//! fused multiply-add and no table. Its error is within a few units in the
//! last place of `tanh(x / 2)` (a test checks 4e-16 absolute).

/// Inputs are clamped to this magnitude: beyond it `f` is `+-1` to the last bit.
const CLAMP: f64 = 40.0;
const LOG2_E: f64 = std::f64::consts::LOG2_E;
/// `ln 2` split (fdlibm's constants) so that `k * LN2_HI` is exact for `|k| < 2^11`.
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
/// `1.5 * 2^52`: adding it rounds to an integer held in the low mantissa bits.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// `e^x - 1` for `-40 <= x <= 0`, branch-free.
#[inline(always)]
fn expm1_clamped(x: f64) -> f64 {
    let t = x * LOG2_E + ROUND_MAGIC;
    let k = t - ROUND_MAGIC;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    // expm1(r) for |r| <= 0.347: r + r^2 (1/2! + r/3! + ... + r^11/13!),
    // the bracket by Estrin's scheme (depth 4 instead of Horner's 12: the
    // forward pass is bound by this latency).
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let a = 1.0 / 2.0 + r * (1.0 / 6.0);
    let b = 1.0 / 24.0 + r * (1.0 / 120.0);
    let c = 1.0 / 720.0 + r * (1.0 / 5_040.0);
    let d = 1.0 / 40_320.0 + r * (1.0 / 362_880.0);
    let e = 1.0 / 3_628_800.0 + r * (1.0 / 39_916_800.0);
    let f = 1.0 / 479_001_600.0 + r * (1.0 / 6_227_020_800.0);
    let ab = a + r2 * b;
    let cd = c + r2 * d;
    let ef = e + r2 * f;
    let p = (ab + r4 * cd) + r8 * ef;
    let em_r = r + r2 * p;
    // 2^k from the integer held in t's mantissa: bits(t) = bits(1.5*2^52) + k.
    let k_bits = t.to_bits().wrapping_sub(ROUND_MAGIC.to_bits());
    let scale = f64::from_bits(k_bits.wrapping_add(1023) << 52);
    // e^x - 1 = 2^k (expm1(r) + 1) - 1 = 2^k expm1(r) + (2^k - 1)
    scale * em_r + (scale - 1.0)
}

/// The bipolar sigmoid `(1 - e^-x) / (1 + e^-x)`.
#[inline(always)]
pub fn bipolar_sigmoid(x: f64) -> f64 {
    // Evaluated on |x| and given x's sign, so that f is exactly odd, as the
    // training set is, and e^-|x| never overflows.
    let a = x.abs().min(CLAMP);
    let m = expm1_clamped(-a);
    (-m / (2.0 + m)).copysign(x)
}

/// `f'(x)` from the output `y = f(x)`: `(1 - y^2) / 2`.
#[inline(always)]
pub fn bipolar_sigmoid_derivative_from_output(y: f64) -> f64 {
    0.5 * (1.0 - y * y)
}

/// Applies the bipolar sigmoid to every element (vectorises).
#[inline]
pub fn bipolar_sigmoid_in_place(values: &mut [f64]) {
    for v in values {
        *v = bipolar_sigmoid(*v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_tanh_of_half_x() {
        let mut worst: f64 = 0.0;
        let mut x = -45.0;
        while x <= 45.0 {
            let e = (bipolar_sigmoid(x) - (0.5 * x).tanh()).abs();
            worst = worst.max(e);
            x += 0.000_731;
        }
        assert!(worst < 4e-16, "worst absolute error {worst:e}");
    }

    #[test]
    fn is_odd_and_saturates() {
        for x in [0.0, 1e-300, 0.3, 2.0, 17.0, 39.9, 1e300] {
            assert_eq!(bipolar_sigmoid(-x), -bipolar_sigmoid(x));
        }
        assert_eq!(bipolar_sigmoid(1e300), 1.0);
        assert_eq!(bipolar_sigmoid(f64::INFINITY), 1.0);
        assert_eq!(bipolar_sigmoid(0.0), 0.0);
    }

    #[test]
    fn small_inputs_keep_relative_precision() {
        let x = 1e-9;
        assert!(((bipolar_sigmoid(x) - x / 2.0) / (x / 2.0)).abs() < 1e-12);
    }
}
