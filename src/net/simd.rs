//! Hand-vectorised x86-64 forward pass of the paper's 3-20-20-1 network: one
//! pass with each layer computed across its units, four units to an AVX
//! vector, and the layer's sigmoids in the vector lanes.
//!
//! Weights are stored by input, so a layer is, for every input `j` in the
//! order `j = 0, 1, ...`, five vector multiplies and adds
//! `s_i = s_i + w_ij x_j` over its 20 units: each unit's sum is still
//! `b_i + w_i0 x_0 + w_i1 x_1 + ...` in that order, one rounding per multiply
//! and per add. The sigmoid of four units gives the bits of
//! [`bipolar_sigmoid`](super::activation::bipolar_sigmoid) in the four lanes
//! of a vector (its operations, with the two exact rewrites below); the
//! output unit's sum adds the 20 products in order and takes the same
//! sigmoid in lane 0. No fused multiply-add is used, so
//! every kernel here gives the bits of the portable pass
//! (`network::paper::Weights::forward`), which a unit test checks over many
//! random networks and inputs.
//!
//! Two builds of the same kernel, chosen at run time by
//! [`Network::forward`](super::Network::forward):
//!
//! - [`avx512vl`]: 256-bit vectors with the AVX-512VL forms of two steps,
//!   `vscalefpd` for `2^k` and a single `vpternlogq` for the sign; 32 vector
//!   registers. Only 256-bit vectors: on this project's machine the same
//!   kernel on 512-bit vectors (8 + 8 + 4 lanes) measured about 20 % slower
//!   than on 256-bit ones (119 ns against 99 ns a pass, back to back), and
//!   512-bit code also slows the 256-bit code around it.
//! - [`avx2`]: the same with integer shifts for `2^k` and `and`/`andnot`/`or`
//!   for the sign.
//!
//! Both are exact rewrites of the scalar steps: `2^k` is a power of two in
//! the normal range (`-58 <= k <= 0`) either way; `-a * log2(e)` is
//! `a * -log2(e)` and `-a - k ln2_hi` is `k (-ln2_hi) - a` (negation is
//! exact); and the sigmoid's `(-m / (2 + m)).copysign(x)` is
//! `(m / (2 + m)).copysign(x)`, since `copysign` keeps only the magnitude,
//! which a sign does not change under round-to-nearest.
//!
//! Two more exact rewrites shorten the sigmoid's dependent chain (a pass is
//! three sigmoids and two 20-long chains of adds, one after the other):
//!
//! - The clamp `min(|x|, 40)` is off the chain: the lanes are computed from
//!   `|x|` itself and, at the end, those with `|x| > 40` or NaN (a mask
//!   computed in parallel) take `+-1` with the sign of `x`, which is what the
//!   clamp gives them (`f(40)` is 1 to the last bit; `min` turns NaN into 40).
//!   The other lanes do the clamped lanes' operations on the same values.
//! - `m = 2^k expm1(r) + (2^k - 1)` with `expm1(r) = r + r^2 p` is
//!   computed as `(2^k r + (2^k r^2) p) + (2^k - 1)`: multiplying by a power
//!   of two that keeps the result normal is exact and commutes with
//!   rounding, so `2^k fl(r + fl(r^2 p)) = fl(2^k r + fl((2^k r^2) p))`, and
//!   the two products by `2^k` run beside the polynomial instead of after it
//!   (two more operations, four cycles less on the chain).
//!
//! A unit test compares every build with an independent plain pass, bit for
//! bit, on inputs that reach the clamp, infinities and NaN included.

use super::paper_shape::{H, Weights};

/// `ln 2` split as in `activation.rs` (fdlibm's constants).
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
/// `1.5 * 2^52`, as in `activation.rs`.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
/// Inputs are clamped to this magnitude, as in `activation.rs`.
const CLAMP: f64 = 40.0;

/// Four lanes of `v`.
macro_rules! c {
    ($v:expr) => {
        _mm256_set1_pd($v)
    };
}

/// `c0 + r c1` in four lanes.
macro_rules! lin {
    ($r:ident, $c0:expr, $c1:expr) => {
        _mm256_add_pd(c!($c0), _mm256_mul_pd($r, c!($c1)))
    };
}

/// The kernel, written once and compiled per instruction set: `$scale`
/// turns `t` (the rounded `-a log2 e + 1.5 * 2^52`) and `k` (the integer, as
/// a double) into `2^k`, `$sign` gives `q` the sign of `x`.
macro_rules! kernel {
    (
        $(#[$doc:meta])*
        $name:ident, $features:literal,
        scale($t:ident, $k:ident) = $scale:expr,
        finish($q:ident, $x:ident, $a:ident) = $finish:expr $(,)?
    ) => {
        $(#[$doc])*
        pub mod $name {
            use std::arch::x86_64::*;

            use super::{CLAMP, H, LN2_HI, LN2_LO, ROUND_MAGIC, Weights};

            /// [`bipolar_sigmoid`](crate::net::bipolar_sigmoid) of four
            /// lanes, the same bits, rewritten
            /// for a shorter dependent chain (see the module docs): no clamp
            /// on the way in (lanes beyond it are replaced at the end), and
            /// `2^k` applied to `r` and `r^2` before the polynomial's last
            /// product instead of after its last add.
            #[target_feature(enable = $features)]
            #[inline]
            fn sigmoid4($x: __m256d) -> __m256d {
                let abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
                let $a = _mm256_and_pd($x, abs_mask);
                let a = $a;
                // expm1(-a): t = -a log2 e + magic, k = t - magic,
                // r = (-a - k ln2_hi) - k ln2_lo.
                let $t = _mm256_add_pd(
                    _mm256_mul_pd(a, c!(-std::f64::consts::LOG2_E)),
                    c!(ROUND_MAGIC),
                );
                let $k = _mm256_sub_pd($t, c!(ROUND_MAGIC));
                let r0 = _mm256_sub_pd(_mm256_mul_pd($k, c!(-LN2_HI)), a);
                let r = _mm256_sub_pd(r0, _mm256_mul_pd($k, c!(LN2_LO)));
                let r2 = _mm256_mul_pd(r, r);
                let r4 = _mm256_mul_pd(r2, r2);
                let r8 = _mm256_mul_pd(r4, r4);
                let pa = lin!(r, 1.0 / 2.0, 1.0 / 6.0);
                let pb = lin!(r, 1.0 / 24.0, 1.0 / 120.0);
                let pc = lin!(r, 1.0 / 720.0, 1.0 / 5_040.0);
                let pd = lin!(r, 1.0 / 40_320.0, 1.0 / 362_880.0);
                let pe = lin!(r, 1.0 / 3_628_800.0, 1.0 / 39_916_800.0);
                let pf = lin!(r, 1.0 / 479_001_600.0, 1.0 / 6_227_020_800.0);
                let ab = _mm256_add_pd(pa, _mm256_mul_pd(r2, pb));
                let cd = _mm256_add_pd(pc, _mm256_mul_pd(r2, pd));
                let ef = _mm256_add_pd(pe, _mm256_mul_pd(r2, pf));
                let p = _mm256_add_pd(
                    _mm256_add_pd(ab, _mm256_mul_pd(r4, cd)),
                    _mm256_mul_pd(r8, ef),
                );
                let scale: __m256d = $scale;
                // scale (r + r2 p) as scale r + (scale r2) p: the same bits,
                // since a product by a power of two in the normal range is
                // exact and commutes with every rounding.
                let sr = _mm256_mul_pd(scale, r);
                let sr2 = _mm256_mul_pd(scale, r2);
                let scaled_em_r = _mm256_add_pd(sr, _mm256_mul_pd(sr2, p));
                let m = _mm256_add_pd(scaled_em_r, _mm256_sub_pd(scale, c!(1.0)));
                let $q = _mm256_div_pd(m, _mm256_add_pd(c!(2.0), m));
                $finish
            }

            /// [`sigmoid4`] of four values, for the tests.
            #[cfg(test)]
            #[target_feature(enable = $features)]
            pub fn sigmoid_lanes(x: [f64; 4]) -> [f64; 4] {
                let mut out = [0.0; 4];
                // SAFETY: four f64 in and out of [f64; 4] arrays.
                unsafe { _mm256_storeu_pd(out.as_mut_ptr(), sigmoid4(_mm256_loadu_pd(x.as_ptr()))) };
                out
            }

            /// Four f64 from `p[4 v..4 v + 4]`, for `v` in `0..5`.
            #[target_feature(enable = $features)]
            #[inline]
            fn load(p: &[f64; H]) -> [__m256d; 5] {
                let p = p.as_ptr();
                // SAFETY: offsets 0, 4, ..., 16 of a [f64; 20]: four f64 each,
                // in bounds; unaligned loads.
                unsafe {
                    [
                        _mm256_loadu_pd(p),
                        _mm256_loadu_pd(p.add(4)),
                        _mm256_loadu_pd(p.add(8)),
                        _mm256_loadu_pd(p.add(12)),
                        _mm256_loadu_pd(p.add(16)),
                    ]
                }
            }

            /// Stores five vectors into `p` (the inverse of `load`).
            #[target_feature(enable = $features)]
            #[inline]
            fn store(p: &mut [f64; H], v: [__m256d; 5]) {
                let p = p.as_mut_ptr();
                for (n, v) in v.into_iter().enumerate() {
                    // SAFETY: offsets 0, 4, ..., 16 of a [f64; 20], in bounds.
                    unsafe { _mm256_storeu_pd(p.add(4 * n), v) };
                }
            }

            /// One pass of the 3-20-20-1 network: the bits of
            /// `Weights::forward`.
            #[target_feature(enable = $features)]
            pub fn forward(w: &Weights<'_>, x: &[f64; 3]) -> f64 {
                // Layer 1: units across lanes, inputs in order.
                let mut s = load(w.b1);
                for (column, &xj) in w.w1.iter().zip(x) {
                    let xj = _mm256_set1_pd(xj);
                    let c = load(column);
                    for (sv, cv) in s.iter_mut().zip(c) {
                        *sv = _mm256_add_pd(*sv, _mm256_mul_pd(cv, xj));
                    }
                }
                let mut h1 = [0.0; H];
                store(&mut h1, [
                    sigmoid4(s[0]),
                    sigmoid4(s[1]),
                    sigmoid4(s[2]),
                    sigmoid4(s[3]),
                    sigmoid4(s[4]),
                ]);
                // Layer 2: the same, input j broadcast from memory.
                let mut s = load(w.b2);
                for (column, &xj) in w.w2.iter().zip(&h1) {
                    let xj = _mm256_set1_pd(xj);
                    let c = load(column);
                    for (sv, cv) in s.iter_mut().zip(c) {
                        *sv = _mm256_add_pd(*sv, _mm256_mul_pd(cv, xj));
                    }
                }
                // Output: the 20 products w3_j h2_j in vectors, then added
                // to b3 one by one in the order j = 0, 1, ..., the first
                // straight from its register; its sigmoid in lane 0.
                let c = load(w.w3);
                let products = [
                    _mm256_mul_pd(c[0], sigmoid4(s[0])),
                    _mm256_mul_pd(c[1], sigmoid4(s[1])),
                    _mm256_mul_pd(c[2], sigmoid4(s[2])),
                    _mm256_mul_pd(c[3], sigmoid4(s[3])),
                    _mm256_mul_pd(c[4], sigmoid4(s[4])),
                ];
                let mut stored = [0.0; H];
                store(&mut stored, products);
                let mut o = w.b3 + _mm256_cvtsd_f64(products[0]);
                for &p in &stored[1..] {
                    o += p;
                }
                _mm256_cvtsd_f64(sigmoid4(_mm256_set1_pd(o)))
            }
        }
    };
}

kernel!(
    /// The kernel on 256-bit vectors with AVX-512VL's `vscalefpd` and
    /// `vpternlogq` (needs AVX2, AVX-512F and AVX-512VL).
    avx512vl,
    "avx2,avx512f,avx512vl",
    scale(t, k) = _mm256_scalef_pd(_mm256_set1_pd(1.0), k),
    // Lanes with |x| <= 40: the sign bit from x, the rest from q (one
    // masked bit select); the others (|x| > 40 or NaN) keep +-1 with x's
    // sign, what the clamp at 40 gives them.
    finish(q, x, a) = {
        let sign = _mm256_castpd_si256(_mm256_set1_pd(-0.0));
        let small = _mm256_cmp_pd_mask::<_CMP_LE_OQ>(a, _mm256_set1_pd(CLAMP));
        let one = _mm256_ternarylogic_epi64::<0xCA>(
            sign,
            _mm256_castpd_si256(x),
            _mm256_castpd_si256(_mm256_set1_pd(1.0)),
        );
        _mm256_castsi256_pd(_mm256_mask_ternarylogic_epi64::<0xE4>(
            one,
            small,
            _mm256_castpd_si256(q),
            sign,
        ))
    },
);

kernel!(
    /// The kernel on AVX2 alone (integer shifts and bit operations).
    avx2,
    "avx2",
    // bits(2^k) = (bits(t) - bits(magic) + 1023) << 52, as in activation.rs.
    scale(t, k) = {
        _mm256_castsi256_pd(_mm256_slli_epi64::<52>(_mm256_add_epi64(
            _mm256_castpd_si256(t),
            _mm256_set1_epi64x(1023_i64.wrapping_sub(ROUND_MAGIC.to_bits() as i64)),
        )))
    },
    // As above with a compare mask: q's magnitude in the lanes with
    // |x| <= 40, 1 in the others, and x's sign.
    finish(q, x, a) = {
        let sign = _mm256_set1_pd(-0.0);
        let big = _mm256_cmp_pd::<_CMP_NLE_UQ>(a, _mm256_set1_pd(CLAMP));
        let one = _mm256_or_pd(
            _mm256_and_pd(sign, x),
            _mm256_and_pd(big, _mm256_set1_pd(1.0)),
        );
        _mm256_or_pd(_mm256_andnot_pd(_mm256_or_pd(big, sign), q), one)
    },
);

#[cfg(test)]
mod tests {
    use crate::net::activation::bipolar_sigmoid;

    /// Values around every branch of the rewrite: both sides of the clamp at
    /// 40, the range where `2^k` would leave the normal range if it were not
    /// clamped (about 708 to 745), zeros, subnormals, infinities and NaN of
    /// both signs, and a fine scan of -50..50.
    fn values() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            5e-324,
            -1e-310,
            1e-20,
            39.999_999_999_999_99,
            40.0,
            40.000_000_000_000_01,
            41.0,
            700.0,
            708.5,
            720.0,
            745.2,
            1e300,
            f64::MAX,
            f64::INFINITY,
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7FF0_0000_0000_0001),
        ];
        let negatives: Vec<f64> = v.iter().map(|x| -x).collect();
        v.extend(negatives);
        let mut x = -50.0;
        while x < 50.0 {
            v.push(x);
            x += 0.000_913;
        }
        v
    }

    #[test]
    fn the_vector_sigmoid_gives_the_scalar_bits_beyond_the_clamp_and_on_nan() {
        let v = values();
        let mut checked = 0;
        for chunk in v.chunks_exact(4) {
            let x: [f64; 4] = chunk.try_into().unwrap();
            let expected = x.map(|x| bipolar_sigmoid(x).to_bits());
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2.
                let y = unsafe { super::avx2::sigmoid_lanes(x) };
                assert_eq!(y.map(f64::to_bits), expected, "avx2 {x:?}");
                checked += 1;
            }
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
            {
                // SAFETY: the CPU has AVX2 and AVX-512F/VL.
                let y = unsafe { super::avx512vl::sigmoid_lanes(x) };
                assert_eq!(y.map(f64::to_bits), expected, "avx512vl {x:?}");
            }
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            assert_eq!(checked, v.len() / 4);
        }
        // The comparison is sharp: the sigmoid without its clamp (straight
        // from libm's expm1) gives NaN, not +-1, on the NaN lanes.
        let unclamped = |x: f64| {
            let m = (-x.abs()).exp_m1();
            (-m / (2.0 + m)).copysign(x)
        };
        let differs = v
            .iter()
            .filter(|&&x| unclamped(x).to_bits() != bipolar_sigmoid(x).to_bits())
            .count();
        assert!(differs >= 4, "{differs}");
    }
}
