//! The direct fixed-point evaluator: the whole predictor step of one module
//! in the arithmetic of `docs/dsp.md`, written as plain integer code with
//! the primitives of [`super::arith`], without instructions. The
//! instruction-level model must give the same bits and the same counters.

use super::arith::{self, Overflow, Rounding};
use super::plan::{FixedPlan, LayerPlan, ModulePlan};
use crate::hardware::cost::CounterSet;
use crate::predict::Quantity;

/// What one module computed, for golden vectors and tests.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ModuleTrace {
    /// The three 16-bit differences (after the shift).
    pub differences: [i16; 3],
    /// The three network inputs.
    pub inputs: [i16; 3],
    /// Each layer's outputs (Q15).
    pub layers: Vec<Vec<i16>>,
    /// The module's 32-bit output.
    pub output: i32,
}

/// A sample in the 32-bit format: `round(v * 2^frac)`, saturated (and
/// counted as clipped) when it does not fit.
pub fn sample_to_fixed(v: f64, frac: u32, c: &mut CounterSet) -> i32 {
    let q = (v * (frac as f64).exp2()).round();
    if q > i32::MAX as f64 {
        c.clipped += 1;
        i32::MAX
    } else if q < i32::MIN as f64 {
        c.clipped += 1;
        i32::MIN
    } else {
        q as i32
    }
}

/// The bipolar sigmoid of a sum in Q`layer.acc_frac`, by the table with
/// linear interpolation and odd symmetry; counts into `c`. The fraction is
/// the 16 bits of `|sum|` below the index (`(|sum| >> (index_shift - 16)) &
/// 0xFFFF`), multiplied unsigned by the rising table's difference and
/// rounded at bit 16 (docs/dsp.md, "The sigmoid"): what the inlined `MPYU`
/// interpolation of the program computes.
pub fn sigmoid(plan: &FixedPlan, layer: &LayerPlan, sum: i32, c: &mut CounterSet) -> i16 {
    let mode = plan.overflow;
    let negative = sum < 0;
    let a = arith::abs(sum, mode, c);
    let index = a >> layer.index_shift;
    let n = plan.table_entries() as i32;
    let y_abs: i32 = if index < 0 || index >= n {
        if !plan.table_saturated {
            c.clipped += 1;
        }
        plan.table[n as usize] as i32
    } else {
        let sh = layer.index_shift;
        let frac = if sh >= 16 {
            (a >> (sh - 16)) & 0xFFFF
        } else {
            (a << (16 - sh)) & 0xFFFF
        };
        let t0 = plan.table[index as usize] as i32;
        let t1 = plan.table[index as usize + 1] as i32;
        let diff = arith::narrow(t1 - t0, 0, true, c) as i32;
        let term = arith::store16(frac * diff, 16, plan.rounding, mode, c) as i32;
        arith::add(t0, term, mode, c)
    };
    let y = if negative {
        arith::neg(y_abs, mode, c)
    } else {
        y_abs
    };
    arith::narrow(y, 0, true, c)
}

/// One layer: `out[i] = f(b_i << bias_shift + sum_j shift(w_ij x_j))`.
pub fn layer(
    plan: &FixedPlan,
    l: &LayerPlan,
    input: &[i16],
    out: &mut Vec<i16>,
    c: &mut CounterSet,
) {
    out.clear();
    let mode = plan.overflow;
    for i in 0..l.outputs {
        let mut acc = (l.biases[i] as i32) << l.bias_shift;
        for (j, &x) in input.iter().enumerate().take(l.inputs) {
            let p = l.weight(i, j) as i32 * x as i32;
            acc = arith::add(acc, arith::shift_product(p, l.product_shift, c), mode, c);
        }
        out.push(sigmoid(plan, l, acc, c));
    }
}

/// The three un-normalised 32-bit differences of `quantity` from the samples
/// (latest first), as the double-word sequence computes them.
pub fn differences(
    q: Quantity,
    s: &[i32; 6],
    mode: Overflow,
    c: &mut CounterSet,
) -> ([i32; 3], [i32; 2]) {
    // Only the first differences the quantity needs (3, 4 or 5), in order.
    let needed = q.samples_needed() - 1;
    let mut d = [0i32; 5];
    for k in 0..needed {
        d[k] = arith::sub_double(s[k], s[k + 1], mode, c);
    }
    let inputs = match q {
        Quantity::Position => [d[0], d[1], d[2]],
        Quantity::Velocity => std::array::from_fn(|j| arith::sub_double(d[j], d[j + 1], mode, c)),
        Quantity::Acceleration => std::array::from_fn(|j| {
            let a = arith::sub_double(d[j], d[j + 1], mode, c);
            let a = arith::sub_double(a, d[j + 1], mode, c);
            arith::add_double(a, d[j + 2], mode, c)
        }),
    };
    (inputs, [d[0], d[1]])
}

/// `(n * r) >> 16` for a positive 16-bit `r`, as `MPYU` on the low word and
/// `MPY` on the high word compute it.
pub fn reciprocal_multiply(n: i32, r: i16, mode: Overflow, c: &mut CounterSet) -> i32 {
    let low = (n & 0xFFFF) as u32 * (r as u16 as u32);
    let tmp = arith::narrow(low as i32, 16, false, c) as i32;
    let high = (n >> 16) * r as i32;
    arith::add(tmp, high, mode, c)
}

/// `N / D` for the positive 16-bit divisor `d` by three 16-step SUBC passes
/// over the 48-bit dividend `|N| << 16`: the low 32 bits of the quotient,
/// negated back when `N < 0`. A quotient that does not fit 31 bits is
/// counted as a wrap (the program checks it).
pub fn subc_divide(n: i32, d: i16, mode: Overflow, c: &mut CounterSet) -> i32 {
    let negative = n < 0;
    let a = arith::abs(n, mode, c) as u32;
    let d = d as u32;
    let (hi, lo) = (a >> 16, a & 0xFFFF);
    let q2 = hi / d;
    let x1 = ((hi % d) << 16) | lo;
    let q1 = x1 / d;
    let x0 = (x1 % d) << 16;
    let q0 = x0 / d;
    let q = ((q1 & 0xFFFF) << 16) | (q0 & 0xFFFF);
    if q2 != 0 || q > i32::MAX as u32 {
        c.wraps += 1;
    }
    let q = q as i32;
    if negative { arith::neg(q, mode, c) } else { q }
}

/// Divides the postconditioning numerator as the plan says.
pub fn divide(plan: &FixedPlan, n: i32, m: &ModulePlan, c: &mut CounterSet) -> i32 {
    match plan.division {
        super::Division::Reciprocal => reciprocal_multiply(n, m.recip, plan.overflow, c),
        super::Division::Subc => subc_divide(n, m.recip, plan.overflow, c),
    }
}

/// Stage counters of one evaluation: `[precondition, layer 1.., postcondition]`.
pub type StageCounters = Vec<CounterSet>;

/// Runs module `m` of the plan on the 32-bit samples `s` (latest first),
/// counting into `counters` (one set per stage) and filling `trace`.
pub fn run_module(
    plan: &FixedPlan,
    m: &ModulePlan,
    s: &[i32; 6],
    counters: &mut [CounterSet],
    trace: &mut ModuleTrace,
) -> i32 {
    let mode = plan.overflow;
    let rounding: Rounding = plan.rounding;
    let pre = &mut counters[0];
    let (d, firsts) = differences(m.quantity, s, mode, pre);
    for (j, &dj) in d.iter().enumerate() {
        let d16 = arith::store_input(dj, m.diff_shift, rounding, mode, pre);
        let p = d16 as i32 * m.scale as i32;
        let x = arith::store_input(p, m.scale_frac, rounding, mode, pre);
        trace.differences[j] = d16;
        trace.inputs[j] = x;
    }
    trace.layers.resize(plan.layers.len(), Vec::new());
    let mut input: Vec<i16> = trace.inputs.to_vec();
    for (k, l) in plan.layers.iter().enumerate() {
        let mut out = std::mem::take(&mut trace.layers[k]);
        layer(plan, l, &input, &mut out, &mut counters[k + 1]);
        input.clear();
        input.extend_from_slice(&out);
        trace.layers[k] = out;
    }
    let y = input[0];
    let post = &mut counters[plan.layers.len() + 1];
    let p = y as i32 * m.rho as i32;
    let mapped = arith::shift_right(p, m.post_shift, rounding, mode, post);
    let out = match m.quantity {
        Quantity::Position => arith::add_double(mapped, s[0], mode, post),
        Quantity::Velocity => {
            let n = arith::add_double(mapped, firsts[0], mode, post);
            divide(plan, n, m, post)
        }
        Quantity::Acceleration => {
            let n = arith::add_double(mapped, firsts[0], mode, post);
            let n = arith::sub_double(n, firsts[1], mode, post);
            divide(plan, n, m, post)
        }
    };
    trace.output = out;
    out
}
