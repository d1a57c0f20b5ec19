//! The Pareto front of implementations: those that no other beats on both
//! accuracy loss and latency (lower is better on both).

/// Indices of the points not dominated by any other, in input order.
///
/// A point dominates another when it is no worse on both coordinates and
/// strictly better on one. Equal points do not dominate each other, so all of
/// them are on the front. Points with a NaN coordinate are never on it.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    (0..points.len())
        .filter(|&i| {
            let (a, b) = points[i];
            !a.is_nan()
                && !b.is_nan()
                && !points
                    .iter()
                    .enumerate()
                    .any(|(j, &(c, d))| j != i && c <= a && d <= b && (c < a || d < b))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_of_a_few_points() {
        let p = [
            (1.0, 5.0),
            (2.0, 2.0),
            (3.0, 3.0),
            (5.0, 1.0),
            (2.0, 2.0),
            (f64::NAN, 0.0),
        ];
        assert_eq!(pareto_front(&p), vec![0, 1, 3, 4]);
    }
}
