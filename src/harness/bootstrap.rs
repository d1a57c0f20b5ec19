//! The 95 % intervals of a measured file's one-step RMS errors: a moving
//! block bootstrap over the scored steps, seeded.
//!
//! One-step errors along a track are correlated (a bounce or a turn spoils
//! several predictions in a row), so steps are not resampled one by one
//! but in blocks of `ceil(n^(1/3))` consecutive steps (the rate Hall,
//! Horowitz and Jing, Biometrika 1995, give for variance-type estimates),
//! drawn with replacement among every run of that many consecutive steps
//! inside one segment (a segment shorter than a block is one block), until
//! the replicate holds as many steps as the data. Each of [`REPLICATES`]
//! replicates gives an RMS; the interval runs from the 2.5th to the 97.5th
//! percentile of them. Every row of a report draws the same blocks (the
//! same seed), so two rows' intervals are paired: a row whose interval lies
//! wholly below another's beats it on this file at that confidence.

use super::track::{PositionSums, TrackRun};

use crate::net::rng::SplitMix64;

/// Bootstrap replicates per interval.
pub const REPLICATES: usize = 1000;

/// Each scored step of `runs` (the instances of one row) with its squared
/// errors summed over the instances, in sample order.
pub(crate) fn scored_steps(runs: &[&TrackRun]) -> Vec<(usize, PositionSums)> {
    let mut by_step: std::collections::BTreeMap<usize, PositionSums> = Default::default();
    for r in runs {
        for s in &r.next_steps {
            by_step.entry(s.k).or_default().merge(&s.sums);
        }
    }
    by_step.into_iter().collect()
}

/// Draws [`REPLICATES`] resamples of the steps whose sample indices are
/// `ks` (in order; consecutive indices are consecutive steps of a
/// segment) and hands each one's blocks of step positions to `each`.
fn resample(ks: &[usize], seed: u64, mut each: impl FnMut(&[std::ops::Range<usize>])) {
    let n = ks.len();
    if n == 0 {
        return;
    }
    let block = (n as f64).cbrt().ceil() as usize;
    // Runs of consecutive steps (a segment's scored steps are consecutive).
    let mut blocks = Vec::new();
    let mut start = 0;
    for i in 1..=n {
        if i == n || ks[i] != ks[i - 1] + 1 {
            let len = i - start;
            if len <= block {
                blocks.push(start..i);
            } else {
                blocks.extend((start..=i - block).map(|a| a..a + block));
            }
            start = i;
        }
    }
    let mut rng = SplitMix64::new(seed ^ 0xB007_57A9_0000_0095);
    let mut drawn = Vec::new();
    for _ in 0..REPLICATES {
        drawn.clear();
        let mut taken = 0;
        while taken < n {
            let pick = ((rng.next_u64() as u128 * blocks.len() as u128) >> 64) as usize;
            taken += blocks[pick].len();
            drawn.push(blocks[pick].clone());
        }
        each(&drawn);
    }
}

/// The 95 % intervals of the linear RMS (mm) and the angle RMS (degrees)
/// of scored steps `(sample index, squared errors)` in sample order,
/// `None` where a group has no step.
pub(crate) fn intervals_of(
    steps: &[(usize, PositionSums)],
    seed: u64,
) -> (Option<[f64; 2]>, Option<[f64; 2]>) {
    let ks: Vec<usize> = steps.iter().map(|s| s.0).collect();
    let mut linear = Vec::with_capacity(REPLICATES);
    let mut angles = Vec::with_capacity(REPLICATES);
    resample(&ks, seed, |blocks| {
        let mut sums = PositionSums::default();
        for b in blocks {
            for (_, s) in &steps[b.clone()] {
                sums.merge(s);
            }
        }
        if sums.linear_n > 0 {
            linear.push(sums.linear_rms());
        }
        if let Some(a) = sums.angle_rms() {
            angles.push(a);
        }
    });
    (percentiles(linear), percentiles(angles))
}

/// The 95 % intervals of `RMS(a) - RMS(b)` over the steps both rows
/// scored, linear (mm) and angles (degrees), each replicate drawing the
/// same blocks for both: a paired comparison, far sharper than two
/// intervals side by side, since the hard steps (a kick, a bounce) are
/// hard for every predictor. An interval wholly above 0: `b` beats `a`.
pub(crate) fn versus(
    a: &[(usize, PositionSums)],
    b: &[(usize, PositionSums)],
    seed: u64,
) -> (Option<[f64; 2]>, Option<[f64; 2]>) {
    let by_k: std::collections::HashMap<usize, &PositionSums> =
        b.iter().map(|(k, s)| (*k, s)).collect();
    let pairs: Vec<(usize, PositionSums, PositionSums)> = a
        .iter()
        .filter_map(|(k, s)| by_k.get(k).map(|t| (*k, *s, **t)))
        .collect();
    let ks: Vec<usize> = pairs.iter().map(|p| p.0).collect();
    let mut linear = Vec::with_capacity(REPLICATES);
    let mut angles = Vec::with_capacity(REPLICATES);
    resample(&ks, seed, |blocks| {
        let (mut sa, mut sb) = (PositionSums::default(), PositionSums::default());
        for r in blocks {
            for (_, x, y) in &pairs[r.clone()] {
                sa.merge(x);
                sb.merge(y);
            }
        }
        if sa.linear_n > 0 && sb.linear_n > 0 {
            linear.push(sa.linear_rms() - sb.linear_rms());
        }
        if let (Some(x), Some(y)) = (sa.angle_rms(), sb.angle_rms()) {
            angles.push(x - y);
        }
    });
    (percentiles(linear), percentiles(angles))
}

/// The 2.5th and 97.5th percentiles (nearest rank) of `v`.
fn percentiles(mut v: Vec<f64>) -> Option<[f64; 2]> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let at = |p: f64| v[((p * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
    Some([at(0.025), at(0.975)])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Standard normal draws (Box-Muller on SplitMix64's uniforms): the
    /// test's own, not the library's sampler.
    fn normals(n: usize, seed: u64) -> Vec<f64> {
        let mut r = SplitMix64::new(seed);
        let mut u = || ((r.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
        (0..n)
            .map(|_| {
                let (a, b) = (u(), u());
                (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
            })
            .collect()
    }

    fn steps(errors: &[f64]) -> Vec<(usize, PositionSums)> {
        errors
            .iter()
            .enumerate()
            .map(|(k, e)| {
                let sums = PositionSums {
                    steps: 1,
                    linear_n: 1,
                    linear_sq: e * e,
                    ..PositionSums::default()
                };
                (k, sums)
            })
            .collect()
    }

    #[test]
    fn independent_errors_give_the_textbook_width() {
        // n independent N(0, 1) errors: the RMS has a standard deviation of
        // about 1 / sqrt(2 n), so a 95 % interval about 2 x 1.96 / sqrt(2 n)
        // wide (0.062 for n = 2000).
        let n = 2000;
        let (ci, angles) = intervals_of(&steps(&normals(n, 1)), 42);
        let [lo, hi] = ci.unwrap();
        let want = 2.0 * 1.96 / (2.0 * n as f64).sqrt();
        assert!(
            ((hi - lo) / want - 1.0).abs() < 0.25,
            "{lo} {hi} vs width {want}"
        );
        assert!(lo < 1.0 && 1.0 < hi);
        assert!(angles.is_none());
        // The same seed, the same bits.
        assert_eq!(intervals_of(&steps(&normals(n, 1)), 42).0, ci);
    }

    #[test]
    fn a_paired_interval_sees_a_small_steady_difference() {
        // b's errors are a's scaled by 0.97 (plus nothing): its RMS is 3 %
        // lower on every resample, so the paired interval of a - b lies
        // above 0 and around 0.03 RMS(a), though the two rows' own
        // intervals overlap (broken case: compared side by side they would
        // not be told apart).
        let e = normals(1500, 9);
        let a = steps(&e);
        let b = steps(&e.iter().map(|x| 0.97 * x).collect::<Vec<_>>());
        let [lo, hi] = versus(&a, &b, 5).0.unwrap();
        assert!(lo > 0.0 && hi < 0.05, "{lo} {hi}");
        let (ia, ib) = (
            intervals_of(&a, 5).0.unwrap(),
            intervals_of(&b, 5).0.unwrap(),
        );
        assert!(ib[1] > ia[0], "the side-by-side intervals overlap");
        // And a row against itself differs by exactly 0.
        assert_eq!(versus(&a, &a, 5).0, Some([0.0, 0.0]));
    }

    #[test]
    fn correlated_errors_widen_the_interval() {
        // Each error repeated 8 times: 250 independent values, so the width
        // grows by about sqrt(8) = 2.8 over the independent case; an
        // interval that resampled single steps would not see it (broken
        // case: the independent series of the same length).
        let base = normals(250, 2);
        let repeated: Vec<f64> = base.iter().flat_map(|e| [*e; 8]).collect();
        let wide = intervals_of(&steps(&repeated), 7).0.unwrap();
        let narrow = intervals_of(&steps(&normals(2000, 3)), 7).0.unwrap();
        let ratio = (wide[1] - wide[0]) / (narrow[1] - narrow[0]);
        assert!(ratio > 1.8, "width ratio {ratio}");
    }

    #[test]
    fn nearest_rank_percentiles() {
        // 1..=1000: the 25th and the 975th value.
        let v: Vec<f64> = (1..=1000).map(f64::from).collect();
        assert_eq!(percentiles(v), Some([25.0, 975.0]));
        // Broken case: another rank would not give these.
        let v: Vec<f64> = (1..=1000).map(f64::from).collect();
        assert_ne!(percentiles(v), Some([26.0, 975.0]));
        assert_eq!(percentiles(vec![]), None);
    }
}
