//! Unit tests of the circuit model: the quantiser, the normal draws, the
//! fixed pattern, the drift law's inverse and the transfer curve.

use super::*;

#[test]
fn quantiser_rounds_and_clips() {
    assert_eq!(
        quantise_symmetric(0.26, 0.1, 3.0),
        (0.30000000000000004, false)
    );
    assert!(quantise_symmetric(-0.9, 0.1, 3.0).1);
    assert_eq!(quantise_symmetric(0.35, 0.1, 3.0).0, 0.30000000000000004);
}

#[test]
fn round_half_away_is_f64_round() {
    let mut r = SplitMix64::new(9);
    let mut xs = vec![
        0.5,
        -0.5,
        1.5,
        -1.5,
        2.5,
        0.49999999999999994,
        -0.49999999999999994,
        0.0,
        -0.0,
        -0.3,
        0.3,
        4_503_599_627_370_495.5,
        4_503_599_627_370_497.0,
        1e300,
        -1e300,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MIN_POSITIVE,
        9_007_199_254_740_993.0,
    ];
    for _ in 0..100_000 {
        let scale = [1.0, 10.0, 4096.0, 1e9, 1e16][(r.next_u64() % 5) as usize];
        xs.push(r.next_symmetric(scale));
        xs.push((r.next_symmetric(scale) * 2.0).round() / 2.0); // ties
    }
    for &x in &xs {
        assert_eq!(round_half_away(x).to_bits(), x.round().to_bits(), "{x}");
    }
    assert!(round_half_away(f64::NAN).is_nan());
    // Sharp: rounding by adding a half and flooring differs from it (on
    // the largest double below a half, and on negative ties).
    let naive = |x: f64| (x + 0.5).floor();
    assert!(
        xs.iter()
            .any(|&x| naive(x).to_bits() != x.round().to_bits())
    );
}

#[test]
fn gaussian_draws_have_unit_variance() {
    let mut r = SplitMix64::new(7);
    let n = 20_000;
    let xs: Vec<f64> = (0..n).map(|_| gaussian(&mut r)).collect();
    let mean = xs.iter().sum::<f64>() / n as f64;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    assert!(mean.abs() < 0.03, "{mean}");
    assert!((var - 1.0).abs() < 0.04, "{var}");
}

#[test]
fn fixed_pattern_depends_only_on_seed_and_site() {
    let s = Synapse {
        chip: 1,
        array: ArrayKind::Feedback,
        row: 3,
        column: 9,
    };
    let a = FixedPattern::new(5);
    assert_eq!(
        a.programming_error(s),
        FixedPattern::new(5).programming_error(s)
    );
    assert_ne!(
        a.programming_error(s),
        FixedPattern::new(6).programming_error(s)
    );
    assert_ne!(a.programming_error(s), a.drift_direction(s));
}

#[test]
fn the_age_for_a_drift_factor_inverts_each_law() {
    let mut d = crate::hardware::analog::board::tests::spec().drift;
    let reference = d.reference_temperature_c;
    // By definition the factor is 1 at one year at the reference
    // temperature under every law; the SquareRoot factor 2 is 4 years,
    // the Linear factor 2 is 2 years.
    for (law, f, years) in [
        (DriftLaw::Linear, 1.0, 1.0),
        (DriftLaw::Linear, 2.0, 2.0),
        (DriftLaw::SquareRoot, 1.0, 1.0),
        (DriftLaw::SquareRoot, 2.0, 4.0),
        (DriftLaw::LogTime, 1.0, 1.0),
    ] {
        d.law = law;
        let a = age_for_drift_factor(&d, f, reference);
        assert!((a - years).abs() < 1e-12 * years, "{law:?} {f}: {a}");
    }
    // Round trip at another temperature, every law.
    for law in [DriftLaw::Linear, DriftLaw::SquareRoot, DriftLaw::LogTime] {
        d.law = law;
        for f in [1e-4, 0.3, 7.0] {
            let a = age_for_drift_factor(&d, f, reference + 30.0);
            let back = drift_age_factor(&d, a, reference + 30.0);
            assert!((back - f).abs() < 1e-12 * f, "{law:?} {f}: {back}");
        }
    }
    assert_eq!(age_for_drift_factor(&d, 0.0, reference), 0.0);
    // Broken case: the Linear inverse applied to a SquareRoot law.
    d.law = DriftLaw::SquareRoot;
    let wrong = 2.0 / arrhenius_factor(d.activation_energy_ev, reference, reference);
    assert!((drift_age_factor(&d, wrong, reference) - 2.0).abs() > 0.5);
}

#[test]
fn a_straight_table_interpolates_to_a_straight_line() {
    // u = 0.5 + x / 8 sampled on -2..2: the cubic Hermite with secant
    // slopes reproduces a line exactly; beyond the table, the ends.
    let c = Curve::new(&TransferCurve::Table {
        x_max: 2.0,
        u: vec![0.25, 0.375, 0.5, 0.625, 0.75],
    });
    for k in 0..=40 {
        let x = -2.0 + 0.1 * k as f64;
        assert!((c.eval(x) - (0.5 + x / 8.0)).abs() < 1e-15, "{x}");
    }
    assert_eq!(c.eval(-5.0), 0.25);
    assert_eq!(c.eval(5.0), 0.75);
    assert_eq!(c.eval(f64::NAN), 0.25);
}

#[test]
fn a_flat_step_stays_flat_between_its_points() {
    let c = Curve::new(&TransferCurve::Table {
        x_max: 2.0,
        u: vec![0.0, 0.5, 0.5, 0.5, 1.0],
    });
    for k in 0..=10 {
        let x = -1.0 + 0.2 * k as f64;
        assert!((c.eval(x) - 0.5).abs() < 1e-15, "{x}: {}", c.eval(x));
    }
}
