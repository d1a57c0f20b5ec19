//! The inner loops of one layer (the sums, the transfer curve, the read
//! noise), with AVX2 versions chosen at run time. Every version does the
//! scalar code's IEEE operations in the scalar code's order, with no fused
//! multiply-add, so it gives the same bits (tested below on random and
//! edge-case inputs, against the scalar loops).

use super::SplitMix64;
use super::physics::gaussian;

/// Whether the AVX2 loops can run here.
#[inline]
pub(super) fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `out[i] = bias[i] + sum_j w[j n + i] m[j]` for the `n = out.len()` units
/// of a layer, with the weights by input; each unit's sum in the order bias,
/// input 0, 1, ... (the scalar loop is the definition).
pub(super) fn layer_sums(bias: &[f64], w: &[f64], m: &[f64], out: &mut [f64]) {
    let n = out.len();
    assert!(bias.len() >= n && w.len() >= n * m.len(), "layer shapes");
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU has AVX2; `bias` and `out` hold `n` values and
        // `w` `n` for every input (asserted above).
        done = unsafe { avx2::sums(bias.as_ptr(), w.as_ptr(), m, n, out.as_mut_ptr()) };
    }
    sums_scalar(done, bias, w, m, out);
}

/// The scalar sums of units `from..`.
pub(super) fn sums_scalar(from: usize, bias: &[f64], w: &[f64], m: &[f64], out: &mut [f64]) {
    let n = out.len();
    for (i, o) in out.iter_mut().enumerate().skip(from) {
        let mut acc = bias[i];
        for (j, &mj) in m.iter().enumerate() {
            acc += w[j * n + i] * mj;
        }
        *o = acc;
    }
}

/// The parts of a tabulated transfer curve the loops need (see
/// [`super::Curve`]): `u(x)` is `first` for `p = (x - x0) inv_h` at most 0
/// or NaN, `last` for `p` at least `cubics.len()`, else the cubic of
/// interval `floor(p)` at `p - floor(p)`, by Horner.
pub(super) struct Table<'a> {
    pub x0: f64,
    pub inv_h: f64,
    pub first: f64,
    pub last: f64,
    pub cubics: &'a [[f64; 4]],
}

impl Table<'_> {
    /// The curve at `x`: the scalar definition.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        let p = (x - self.x0) * self.inv_h;
        if p.is_nan() || p <= 0.0 {
            return self.first; // below the table, or NaN
        }
        if p >= self.cubics.len() as f64 {
            return self.last;
        }
        // 0 < p < intervals (at most a few thousand): the i32 truncation
        // is the floor, one instruction each way where a u64 conversion
        // takes a dozen on x86-64.
        let k = p as i32;
        let s = p - f64::from(k);
        let c = &self.cubics[k as usize];
        c[0] + s * (c[1] + s * (c[2] + s * c[3]))
    }

    /// `out[i] = eval(gain[i] (out[i] + offset[i]))` for every unit.
    pub fn eval_layer(&self, gain: &[f64], offset: &[f64], out: &mut [f64]) {
        let n = out.len();
        assert!(gain.len() >= n && offset.len() >= n, "layer shapes");
        let mut done = 0;
        #[cfg(target_arch = "x86_64")]
        if has_avx2() && self.cubics.len() < i32::MAX as usize {
            // SAFETY: the CPU has AVX2.
            done = unsafe { avx2::curve(self, gain, offset, out) };
        }
        for ((o, &g), &off) in out.iter_mut().zip(gain).zip(offset).skip(done) {
            *o = self.eval(g * (*o + off));
        }
    }
}

/// Draws `z.len()` standard normals from `rng`, in order, each times
/// `sigma` (0 without drawing when `sigma` is not positive): the draws of
/// one layer's read noise, in one tight loop.
pub(super) fn fill_noise(rng: &mut SplitMix64, sigma: f64, z: &mut [f64]) {
    if sigma > 0.0 {
        let mut r = rng.clone();
        for z in z.iter_mut() {
            *z = sigma * gaussian(&mut r);
        }
        *rng = r;
    } else {
        z.fill(0.0);
    }
}

/// The synapse multiplier `m(v) = v (1 - k (v / range)^2)`, with the
/// division a product where `1 / range` is exact (a power of two: the same
/// bits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Multiplier {
    pub range: f64,
    pub inv_range: f64,
    pub exact_inverse: bool,
    pub nonlinearity: f64,
}

impl Multiplier {
    pub fn new(range: f64, nonlinearity: f64) -> Self {
        let inv_range = 1.0 / range;
        // 1 / range is exact when range is a normal power of two: its
        // mantissa is zero and so is the inverse's.
        let exact_inverse =
            range.is_normal() && inv_range.is_normal() && range.to_bits() & ((1u64 << 52) - 1) == 0;
        Multiplier {
            range,
            inv_range,
            exact_inverse,
            nonlinearity,
        }
    }

    /// `m(v)`: the scalar definition.
    #[inline]
    pub fn eval(&self, v: f64) -> f64 {
        let r = if self.exact_inverse {
            v * self.inv_range
        } else {
            v / self.range
        };
        v * (1.0 - self.nonlinearity * r * r)
    }
}

/// `m[j] = mul.eval(v[j])` for every input.
pub(super) fn multipliers(v: &[f64], m: &mut [f64], mul: &Multiplier) {
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU has AVX2.
        done = unsafe { avx2::multipliers(v, m, mul) };
    }
    for (m, &v) in m.iter_mut().zip(v).skip(done) {
        *m = mul.eval(v);
    }
}

/// The neuron outputs in volts: `u = lo + (hi - lo) (out + z)` clamped to
/// `lo..=hi` (NaN passes), into `out`; how many were clamped.
pub(super) fn read_out(lo: f64, hi: f64, z: &[f64], out: &mut [f64]) -> u64 {
    let mut done = 0;
    let mut saturated = 0u64;
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU has AVX2.
        (done, saturated) = unsafe { avx2::read_out(lo, hi, z, out) };
    }
    for (o, &z) in out.iter_mut().zip(z).skip(done) {
        let u = lo + (hi - lo) * (*o + z);
        let over = u > hi;
        let under = u < lo;
        let a = if over { hi } else { u };
        *o = if under { lo } else { a };
        saturated += (over | under) as u64;
    }
    saturated
}

#[cfg(target_arch = "x86_64")]
pub(super) mod avx2 {
    use std::arch::x86_64::*;

    use super::Table;

    /// Four f64 from `s[i..i + 4]`.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn load4(s: &[f64], i: usize) -> __m256d {
        let s = &s[i..i + 4];
        // SAFETY: four f64 in bounds (the slice above); unaligned load.
        unsafe { _mm256_loadu_pd(s.as_ptr()) }
    }

    /// Stores four f64 into `s[i..i + 4]`.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn store4(s: &mut [f64], i: usize, v: __m256d) {
        let s = &mut s[i..i + 4];
        // SAFETY: four f64 in bounds (the slice above); unaligned store.
        unsafe { _mm256_storeu_pd(s.as_mut_ptr(), v) }
    }

    /// The sums of [`super::layer_sums`] for units in blocks of 16 and 4,
    /// each lane one unit; the units done (the rest are left to the scalar
    /// loop).
    ///
    /// # Safety
    /// AVX2 is present; `bias` and `out` point to `n` values, `w` to
    /// `n * m.len()`.
    #[target_feature(enable = "avx2")]
    pub unsafe fn sums(
        bias: *const f64,
        w: *const f64,
        m: &[f64],
        n: usize,
        out: *mut f64,
    ) -> usize {
        let mut i0 = 0;
        // SAFETY (every access below): offsets `i0 + 15 < n` into `bias`
        // and `out`, `j n + i0 + 15 < (j + 1) n` into `w` for input `j`.
        unsafe {
            while i0 + 16 <= n {
                let mut a0 = _mm256_loadu_pd(bias.add(i0));
                let mut a1 = _mm256_loadu_pd(bias.add(i0 + 4));
                let mut a2 = _mm256_loadu_pd(bias.add(i0 + 8));
                let mut a3 = _mm256_loadu_pd(bias.add(i0 + 12));
                let mut p = w.add(i0);
                for &mj in m {
                    let v = _mm256_set1_pd(mj);
                    a0 = _mm256_add_pd(a0, _mm256_mul_pd(_mm256_loadu_pd(p), v));
                    a1 = _mm256_add_pd(a1, _mm256_mul_pd(_mm256_loadu_pd(p.add(4)), v));
                    a2 = _mm256_add_pd(a2, _mm256_mul_pd(_mm256_loadu_pd(p.add(8)), v));
                    a3 = _mm256_add_pd(a3, _mm256_mul_pd(_mm256_loadu_pd(p.add(12)), v));
                    p = p.wrapping_add(n);
                }
                _mm256_storeu_pd(out.add(i0), a0);
                _mm256_storeu_pd(out.add(i0 + 4), a1);
                _mm256_storeu_pd(out.add(i0 + 8), a2);
                _mm256_storeu_pd(out.add(i0 + 12), a3);
                i0 += 16;
            }
            while i0 + 4 <= n {
                let mut a = _mm256_loadu_pd(bias.add(i0));
                let mut p = w.add(i0);
                for &mj in m {
                    a = _mm256_add_pd(a, _mm256_mul_pd(_mm256_loadu_pd(p), _mm256_set1_pd(mj)));
                    p = p.wrapping_add(n);
                }
                _mm256_storeu_pd(out.add(i0), a);
                i0 += 4;
            }
        }
        i0
    }

    /// [`super::multipliers`] four inputs at a time: the inputs done.
    #[target_feature(enable = "avx2")]
    pub fn multipliers(v: &[f64], m: &mut [f64], mul: &super::Multiplier) -> usize {
        let n = v.len().min(m.len());
        let k = _mm256_set1_pd(mul.nonlinearity);
        let one = _mm256_set1_pd(1.0);
        let range = _mm256_set1_pd(mul.range);
        let inv = _mm256_set1_pd(mul.inv_range);
        let mut i = 0;
        while i + 4 <= n {
            let x = load4(v, i);
            let r = if mul.exact_inverse {
                _mm256_mul_pd(x, inv)
            } else {
                _mm256_div_pd(x, range)
            };
            let y = _mm256_mul_pd(x, _mm256_sub_pd(one, _mm256_mul_pd(_mm256_mul_pd(k, r), r)));
            store4(m, i, y);
            i += 4;
        }
        i
    }

    /// [`super::read_out`] four units at a time: the units done and how
    /// many were clamped.
    #[target_feature(enable = "avx2")]
    pub fn read_out(lo: f64, hi: f64, z: &[f64], out: &mut [f64]) -> (usize, u64) {
        let n = z.len().min(out.len());
        let (lov, hiv) = (_mm256_set1_pd(lo), _mm256_set1_pd(hi));
        let swing = _mm256_set1_pd(hi - lo);
        let mut saturated = 0u64;
        let mut i = 0;
        while i + 4 <= n {
            let u = _mm256_add_pd(
                lov,
                _mm256_mul_pd(swing, _mm256_add_pd(load4(out, i), load4(z, i))),
            );
            let over = _mm256_cmp_pd::<_CMP_GT_OQ>(u, hiv);
            let under = _mm256_cmp_pd::<_CMP_LT_OQ>(u, lov);
            let a = _mm256_blendv_pd(u, hiv, over);
            store4(out, i, _mm256_blendv_pd(a, lov, under));
            saturated += _mm256_movemask_pd(_mm256_or_pd(over, under)).count_ones() as u64;
            i += 4;
        }
        (i, saturated)
    }

    /// [`Table::eval_layer`] four units at a time: the units done.
    #[target_feature(enable = "avx2")]
    pub fn curve(t: &Table<'_>, gain: &[f64], offset: &[f64], out: &mut [f64]) -> usize {
        let n = out.len();
        let x0 = _mm256_set1_pd(t.x0);
        let inv_h = _mm256_set1_pd(t.inv_h);
        let len = _mm256_set1_pd(t.cubics.len() as f64);
        let zero = _mm256_setzero_pd();
        let first = _mm256_set1_pd(t.first);
        let last = _mm256_set1_pd(t.last);
        if t.cubics.is_empty() {
            return 0;
        }
        let base = t.cubics.as_ptr();
        let mut i = 0;
        while i + 4 <= n {
            let x = _mm256_mul_pd(
                load4(gain, i),
                _mm256_add_pd(load4(out, i), load4(offset, i)),
            );
            let p = _mm256_mul_pd(_mm256_sub_pd(x, x0), inv_h);
            // In the table: 0 < p < intervals (false for NaN).
            let inside = _mm256_and_pd(
                _mm256_cmp_pd::<_CMP_GT_OQ>(p, zero),
                _mm256_cmp_pd::<_CMP_LT_OQ>(p, len),
            );
            let above = _mm256_cmp_pd::<_CMP_GE_OQ>(p, len);
            // Lanes outside evaluate interval 0 at 0 and are replaced.
            let pc = _mm256_and_pd(p, inside);
            let k = _mm256_cvttpd_epi32(pc);
            let s = _mm256_sub_pd(pc, _mm256_cvtepi32_pd(k));
            // SAFETY: each lane's index is in 0..cubics.len(): 0 outside
            // the table, trunc(p) for 0 < p < cubics.len() inside; one
            // cubic is four f64.
            let row =
                |l: i32| unsafe { _mm256_loadu_pd(base.add(l as u32 as usize).cast::<f64>()) };
            let (r0, r1, r2, r3) = (
                row(_mm_cvtsi128_si32(k)),
                row(_mm_extract_epi32::<1>(k)),
                row(_mm_extract_epi32::<2>(k)),
                row(_mm_extract_epi32::<3>(k)),
            );
            // Transpose: c_m holds coefficient m of the four lanes.
            let t0 = _mm256_unpacklo_pd(r0, r1);
            let t1 = _mm256_unpackhi_pd(r0, r1);
            let t2 = _mm256_unpacklo_pd(r2, r3);
            let t3 = _mm256_unpackhi_pd(r2, r3);
            let c0 = _mm256_permute2f128_pd::<0x20>(t0, t2);
            let c1 = _mm256_permute2f128_pd::<0x20>(t1, t3);
            let c2 = _mm256_permute2f128_pd::<0x31>(t0, t2);
            let c3 = _mm256_permute2f128_pd::<0x31>(t1, t3);
            let inner = _mm256_add_pd(c2, _mm256_mul_pd(s, c3));
            let mid = _mm256_add_pd(c1, _mm256_mul_pd(s, inner));
            let u = _mm256_add_pd(c0, _mm256_mul_pd(s, mid));
            let outside = _mm256_blendv_pd(first, last, above);
            store4(out, i, _mm256_blendv_pd(outside, u, inside));
            i += 4;
        }
        i
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values around and beyond a table of 32 intervals over -8..8, NaN
    /// and infinities included.
    fn inputs(n: usize, seed: u64) -> Vec<f64> {
        let mut r = SplitMix64::new(seed);
        let mut v: Vec<f64> = (0..n).map(|_| r.next_symmetric(10.0)).collect();
        let edges = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -8.0,
            8.0,
            0.0,
            -0.0,
            7.999_999_999,
            -7.999_999_999,
            0.5,
        ];
        v[..edges.len()].copy_from_slice(&edges);
        v
    }

    fn table(cubics: &[[f64; 4]]) -> Table<'_> {
        Table {
            x0: -8.0,
            inv_h: 2.0,
            first: 0.001,
            last: 0.999,
            cubics,
        }
    }

    fn cubics() -> Vec<[f64; 4]> {
        let mut r = SplitMix64::new(3);
        (0..32)
            .map(|_| [0.0; 4].map(|_: f64| r.next_symmetric(1.0)))
            .collect()
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn the_layer_curve_gives_the_scalar_bits() {
        let c = cubics();
        let t = table(&c);
        for n in [1, 3, 4, 20, 23, 64] {
            let x = inputs(n.max(10), n as u64);
            let gain = inputs(x.len(), 100 + n as u64);
            let gain: Vec<f64> = gain.iter().map(|g| 1.0 + 0.01 * g.abs().min(1.0)).collect();
            let offset: Vec<f64> = inputs(x.len(), 200 + n as u64)
                .iter()
                .map(|o| if o.is_finite() { 0.01 * o } else { 0.0 })
                .collect();
            let expected: Vec<f64> = x
                .iter()
                .zip(&gain)
                .zip(&offset)
                .map(|((&x, &g), &o)| t.eval(g * (x + o)))
                .collect();
            let mut out = x.clone();
            t.eval_layer(&gain, &offset, &mut out);
            assert_eq!(bits(&out), bits(&expected), "n {n}");
        }
        // The comparison is sharp: the table's last interval read one
        // place off changes the bits.
        let mut shifted = c.clone();
        shifted[31][0] += 1e-12;
        let mut out = vec![7.9];
        table(&shifted).eval_layer(&[1.0], &[0.0], &mut out);
        assert_ne!(out[0].to_bits(), t.eval(7.9).to_bits());
    }

    #[test]
    fn the_layer_sums_give_the_scalar_bits() {
        for (n, inputs_n) in [(1, 20), (20, 3), (20, 20), (23, 7), (4, 1), (16, 5)] {
            let mut r = SplitMix64::new(n as u64 * 31 + inputs_n as u64);
            let bias: Vec<f64> = (0..n).map(|_| r.next_symmetric(1.0)).collect();
            let w: Vec<f64> = (0..n * inputs_n).map(|_| r.next_symmetric(1.0)).collect();
            let m: Vec<f64> = (0..inputs_n).map(|_| r.next_symmetric(1.0)).collect();
            let mut expected = vec![0.0; n];
            sums_scalar(0, &bias, &w, &m, &mut expected);
            let mut out = vec![0.0; n];
            layer_sums(&bias, &w, &m, &mut out);
            assert_eq!(bits(&out), bits(&expected), "{n} x {inputs_n}");
            // Sharp: the same sums in another order differ somewhere.
            let reversed: Vec<f64> = (0..n)
                .map(|i| {
                    let mut acc = 0.0;
                    for j in (0..inputs_n).rev() {
                        acc += w[j * n + i] * m[j];
                    }
                    acc + bias[i]
                })
                .collect();
            if n * inputs_n >= 60 {
                assert_ne!(bits(&reversed), bits(&expected), "{n} x {inputs_n}");
            }
        }
    }

    #[test]
    fn the_multipliers_give_the_bits_of_the_division() {
        for range in [1.0, 0.5, 2.0, 0.75, 3.0] {
            let mul = Multiplier::new(range, 0.005);
            assert_eq!(mul.exact_inverse, range != 0.75 && range != 3.0, "{range}");
            let mut v = inputs(23, 5);
            v.push(1e-310); // subnormal
            v.push(-3e-308);
            let mut m = vec![0.0; v.len()];
            multipliers(&v, &mut m, &mul);
            let expected: Vec<f64> = v
                .iter()
                .map(|&v| {
                    let r = v / range;
                    v * (1.0 - 0.005 * r * r)
                })
                .collect();
            assert_eq!(bits(&m), bits(&expected), "{range}");
        }
        // Sharp: a product by the rounded inverse of 3 is not the division.
        let inv = 1.0 / 3.0;
        let v = inputs(200, 6);
        assert!(
            v.iter()
                .any(|&x| x.is_finite() && (x * inv).to_bits() != (x / 3.0).to_bits())
        );
    }

    #[test]
    fn read_out_clamps_and_counts_like_the_branches() {
        let (lo, hi) = (0.0, 1.0);
        let o = [0.5, 1.2, -0.3, f64::NAN, 1.0, 0.0, 0.999];
        let z = [0.0, 0.0, 0.0, 0.0, 0.001, -0.001, 0.002];
        let mut out = o;
        let n = read_out(lo, hi, &z, &mut out);
        let mut count = 0;
        for (k, (&o, &z)) in o.iter().zip(&z).enumerate() {
            let u = lo + (hi - lo) * (o + z);
            let e = if u > hi {
                count += 1;
                hi
            } else if u < lo {
                count += 1;
                lo
            } else {
                u
            };
            assert_eq!(out[k].to_bits(), e.to_bits(), "{k}");
        }
        assert_eq!(n, count);
        assert_eq!(n, 5);
    }

    #[test]
    fn filled_noise_is_the_sequence_of_single_draws() {
        let mut a = SplitMix64::new(11);
        let mut b = a.clone();
        let mut z = vec![0.0; 41];
        fill_noise(&mut a, 0.25, &mut z);
        let single: Vec<f64> = (0..41).map(|_| 0.25 * gaussian(&mut b)).collect();
        assert_eq!(bits(&z), bits(&single));
        assert_eq!(a.next_u64(), b.next_u64(), "the stream continues in step");
        let mut c = SplitMix64::new(11);
        fill_noise(&mut c, 0.0, &mut z);
        assert!(z.iter().all(|&x| x == 0.0));
        assert_eq!(c, SplitMix64::new(11), "no draw without noise");
    }
}
