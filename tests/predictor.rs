//! The paper's float predictor: training set, cubic maps, conditioning,
//! streaming predictor.

use anticipator::net::TrainingSet;
use anticipator::predict::{
    DisplacementMap, ExactCubic, FloatPredictor, ObjectKind, PaperCubic, Quantity, Rho, RhoTable,
    StreamingPredictor,
};

#[test]
fn training_set_has_333_triplets_in_appendix_c_order() {
    let set = TrainingSet::paper();
    assert_eq!(set.len(), 333);
    let deg = |k: usize| set.patterns[k].inputs.map(|v| (v * 22.5).round() as i32);
    // Appendix C: the block of D1 = 8 follows D1 = 18..9 (10 blocks of 9).
    assert_eq!(deg(0), [18, 19, 20]);
    assert_eq!(deg(90), [8, 9, 10]);
    assert_eq!(deg(91), [8, 9, 9]);
    assert_eq!(deg(93), [8, 8, 9]);
    assert_eq!(deg(97), [8, 7, 7]);
    assert_eq!(deg(98), [8, 7, 6]);
    assert_eq!(deg(99), [7, 8, 9]);
    assert_eq!(deg(166), [0, 0, 0]);
    assert_eq!(deg(332), [-18, -19, -20]);
    // Targets are the paper's cubic, normalised.
    for p in &set.patterns {
        let want = PaperCubic.displacement(p.inputs.map(|v| v * 22.5)) / 22.5;
        assert!((p.target - want).abs() < 1e-15);
    }
    // Odd symmetry: pattern k and 332 - k are negatives.
    for k in 0..333 {
        let (a, b) = (set.patterns[k], set.patterns[332 - k]);
        assert_eq!(a.inputs, b.inputs.map(|v| -v));
        assert_eq!(a.target, -b.target);
    }
    // Normalised into about -0.8..0.8 (inputs up to 20/22.5).
    assert!(
        set.patterns
            .iter()
            .all(|p| p.inputs.iter().all(|v| v.abs() <= 20.0 / 22.5))
    );
}

fn samples(f: impl Fn(f64) -> f64, t: f64) -> [f64; 6] {
    std::array::from_fn(|k| f(-(k as f64) * t))
}

#[test]
fn paper_cubic_is_exact_on_linear_motion_and_lags_half_a_t2_under_acceleration() {
    let t = 0.04;
    let linear = |s: f64| 3.0 - 250.0 * s;
    let p = samples(linear, t);
    assert!((Quantity::Position.run(&p, 22.5, t, &PaperCubic) - linear(t)).abs() < 1e-12);
    assert!((Quantity::Velocity.run(&p, 22.5, t, &PaperCubic) - -250.0).abs() < 1e-9);
    assert!(Quantity::Acceleration.run(&p, 22.5, t, &PaperCubic).abs() < 1e-6);
    let a = 900.0;
    let accel = |s: f64| 1.0 + 20.0 * s + 0.5 * a * s * s;
    let p = samples(accel, t);
    let lag = accel(t) - Quantity::Position.run(&p, 22.5, t, &PaperCubic);
    assert!((lag - a * t * t / 2.0).abs() < 1e-10, "lag {lag}");
    // The mistake can fail: the exact cubic does not lag.
    assert!((Quantity::Position.run(&p, 22.5, t, &ExactCubic) - accel(t)).abs() < 1e-10);
}

#[test]
fn exact_cubic_is_exact_on_cubic_polynomials_and_modules_reproduce_derivatives() {
    let t = 0.05;
    let f = |s: f64| -2.0 + 7.0 * s + 30.0 * s * s - 80.0 * s * s * s;
    let p = samples(f, t);
    assert!((Quantity::Position.run(&p, 5.0, t, &ExactCubic) - f(t)).abs() < 1e-12);
    // Velocity and acceleration modules give the backward-difference
    // derivatives ending at t0 + T, exactly, on a cubic.
    let v = Quantity::Velocity.run(&p, 5.0, t, &ExactCubic);
    assert!((v - (f(t) - f(0.0)) / t).abs() < 1e-9);
    let acc = Quantity::Acceleration.run(&p, 5.0, t, &ExactCubic);
    assert!((acc - (f(t) - 2.0 * f(0.0) + f(-t)) / (t * t)).abs() < 1e-6);
}

#[test]
fn spatial_predictor_runs_18_modules_and_iterates_ahead() {
    let t = 0.04;
    let pose = |s: f64| [10.0 * s, -5.0 * s, 2.0 + s, 30.0 * s, -20.0 * s, 10.0 * s];
    let rho = RhoTable::uniform(6, Rho::uniform(1.0));
    let mut stream = StreamingPredictor::new(
        FloatPredictor::new(ExactCubic, rho, t).unwrap(),
        ObjectKind::Spatial,
        4,
    );
    assert_eq!(ObjectKind::Spatial.modules(), 18);
    let mut last = None;
    for k in 0..6 {
        last = stream.push(&pose(k as f64 * t)).unwrap();
        assert_eq!(last.is_some(), k == 5);
    }
    let p = last.unwrap();
    let want = pose(9.0 * t);
    for (i, (got, want)) in p.position.iter().zip(want).enumerate() {
        assert!((got - want).abs() < 1e-9, "dof {i}: {got} vs {want}");
    }
    assert!((p.velocity[3] - 30.0).abs() < 1e-9);
}

#[test]
fn predicted_angles_stay_on_the_branch_of_the_latest_measurement() {
    let t = 0.04;
    let rho = RhoTable::uniform(3, Rho::uniform(22.5));
    let mut stream = StreamingPredictor::new(
        FloatPredictor::new(PaperCubic, rho, t).unwrap(),
        ObjectKind::Planar,
        1,
    );
    let mut last = None;
    for k in 0..6 {
        // 170, 178, 186 -> -174, ...: wrapped input, constant 8 deg/period.
        let raw = 170.0 + 8.0 * k as f64;
        let wrapped = if raw >= 180.0 { raw - 360.0 } else { raw };
        last = stream.push(&[0.0, 0.0, wrapped]).unwrap();
    }
    let p = last.unwrap();
    // Latest input 210 - 360 = -150; next is -142, not 218 or a jump.
    assert!((p.position[2] - -142.0).abs() < 1e-9, "{}", p.position[2]);
    assert!((p.velocity[2] - 200.0).abs() < 1e-6);
}
