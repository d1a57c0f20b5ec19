//! Deployment decisions: the Pareto front, sweeps and latency budgets.

use proptest::prelude::*;

use anticipator::harness::pareto::pareto_front;

proptest! {
    #[test]
    fn pareto_front_is_exactly_the_undominated_points(points in prop::collection::vec((0u8..20, 0u8..20), 0..40)) {
        let pts: Vec<(f64, f64)> = points.iter().map(|&(a, b)| (a as f64, b as f64)).collect();
        let front = pareto_front(&pts);
        let dominated = |i: usize| pts.iter().any(|&(c, d)| c <= pts[i].0 && d <= pts[i].1 && (c < pts[i].0 || d < pts[i].1));
        for (i, p) in pts.iter().enumerate() {
            prop_assert_eq!(front.contains(&i), !dominated(i), "point {} {:?}", i, p);
        }
        // The front is never empty when there are points, and its members do
        // not dominate each other.
        prop_assert_eq!(front.is_empty(), pts.is_empty());
        for &i in &front {
            for &j in &front {
                let (a, b) = (pts[i], pts[j]);
                prop_assert!(!(a.0 <= b.0 && a.1 <= b.1 && (a.0 < b.0 || a.1 < b.1)));
            }
        }
    }
}
