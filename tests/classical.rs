//! The classical predictors beside the paper's: least-squares window fits
//! (exact on polynomials of their degree, agreeing with numpy's polyfit),
//! the g-h-k tracker and the Kalman filters (agreeing with filterpy's
//! definitions to 1e-9 on the fixtures of `tests/data/classical/`, made once
//! by `make_fixtures.py`), the method names, restarts at a gap, and every
//! predictor on the real Hawk-Eye file.

use std::path::PathBuf;

use anticipator::motion::{MeasurementFile, read_measurements};
use anticipator::net::default_model;
use anticipator::predict::abg::{GhkState, critical_damping_gains};
use anticipator::predict::kalman::{initialisation, q_discrete_white_noise, transition};
use anticipator::predict::online::build;
use anticipator::predict::{
    AlphaBetaGamma, ClassicalParams, DisplacementMap, DofSet, FirWeights, FitDegree, GroupParams,
    KalmanCa, KalmanCv, KalmanParams, LeastSquares, Method, OnlineConfig, Rho, RhoTable,
};
use serde_json::Value;

/// Agreement demanded of the fixtures: `|a - b| <= 1e-9 max(1, |b|)` for
/// positions, velocities and accelerations (in mm, mm/s, mm/s^2: 1e-9 of the
/// value, or 1e-9 mm where it is small), `|a - b| <= 1e-9 |b|` for gains and
/// matrix entries, whose scale is their own (exact zeros must be zeros).
const TOL: f64 = 1e-9;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn fixtures() -> Value {
    let text = std::fs::read_to_string(data("classical/fixtures.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(f).collect()
}

/// `Err` naming the first value that differs by more than [`TOL`].
fn agree(what: &str, got: f64, want: f64) -> Result<(), String> {
    if (got - want).abs() <= TOL * want.abs().max(1.0) {
        Ok(())
    } else {
        Err(format!(
            "{what}: {got} vs {want} (reference), difference {:e}",
            got - want
        ))
    }
}

/// `Err` unless `got` is within 1e-9 of `want`, relatively.
fn agree_rel(what: &str, got: f64, want: f64) -> Result<(), String> {
    if (got - want).abs() <= TOL * want.abs() {
        Ok(())
    } else {
        Err(format!(
            "{what}: {got} vs {want} (reference), relative difference {:e}",
            (got - want) / want
        ))
    }
}

/// One DOF's signal fed to a three-DOF point predictor: `[z, 2 z, -z]`, so
/// each DOF is checked (the filters are linear, so DOF 1 is twice DOF 0).
fn point(z: f64) -> [f64; 3] {
    [z, 2.0 * z, -z]
}

// ---------------------------------------------------------------- least squares

fn poly(coeffs: &[f64], s: f64) -> f64 {
    coeffs.iter().rev().fold(0.0, |acc, c| acc * s + c)
}

fn dpoly(coeffs: &[f64], s: f64) -> f64 {
    let d: Vec<f64> = coeffs
        .iter()
        .enumerate()
        .skip(1)
        .map(|(j, c)| j as f64 * c)
        .collect();
    poly(&d, s)
}

/// The fit's prediction of `coeffs` (a polynomial in seconds) one period
/// ahead of the window ending at 0, against the polynomial itself.
fn ls_errors(degree: FitDegree, coeffs: &[f64], period: f64) -> (f64, f64, f64) {
    let mut ls = LeastSquares::new(degree, DofSet::POINT, period, 1).unwrap();
    let mut last = None;
    for k in (0..6).rev() {
        let v = poly(coeffs, -(k as f64) * period);
        last = ls.push(&[v, v, v]).unwrap();
    }
    let p = last.unwrap();
    let d: Vec<f64> = coeffs
        .iter()
        .enumerate()
        .skip(1)
        .map(|(j, c)| j as f64 * c)
        .collect();
    (
        p.position[0] - poly(coeffs, period),
        p.velocity[0] - dpoly(coeffs, period),
        p.acceleration[0] - dpoly(&d, period),
    )
}

#[test]
fn least_squares_fits_are_exact_on_polynomials_of_their_degree_and_not_of_the_next() {
    let period = 0.02;
    // A polynomial of degree n in seconds whose top term moves ~10 mm over the window.
    let of_degree = |n: usize| -> Vec<f64> {
        let mut c = vec![120.0, -800.0, 3000.0, -90_000.0, 4.0e6];
        c.truncate(n + 1);
        c
    };
    for (degree, d) in [
        (FitDegree::Line, 1),
        (FitDegree::Quadratic, 2),
        (FitDegree::Cubic, 3),
    ] {
        for n in 0..=d {
            let (ep, ev, ea) = ls_errors(degree, &of_degree(n), period);
            assert!(ep.abs() < 1e-9, "{degree:?} on degree {n}: position {ep}");
            assert!(ev.abs() < 1e-6, "{degree:?} on degree {n}: velocity {ev}");
            assert!(
                ea.abs() < 1e-3,
                "{degree:?} on degree {n}: acceleration {ea}"
            );
        }
        // The next degree: the top term c s^(d+1) one period ahead is
        // predicted as c T^(d+1) sum_k w_k (-k)^(d+1), off by the factor of
        // the module doc (-25/3, -121/5, -71 for 1).
        let next = of_degree(d + 1);
        let (ep, _, _) = ls_errors(degree, &next, period);
        let top = next[d + 1] * period.powi(d as i32 + 1);
        let factor = [-25.0 / 3.0, -121.0 / 5.0, -71.0][d - 1];
        assert!(
            (ep - top * (factor - 1.0)).abs() < 1e-9 * top.abs().max(1.0),
            "{degree:?} on degree {}: error {ep}, expected {}",
            d + 1,
            top * (factor - 1.0)
        );
        assert!(ep.abs() > 1.0, "{degree:?} must miss degree {}", d + 1);
    }
}

#[test]
fn least_squares_weights_several_periods_ahead_extrapolate_the_fit() {
    // A quadratic, 4 periods ahead, by the quadratic fit: exact.
    let period = 0.04;
    let c = [3.0, -20.0, 700.0];
    let w = FirWeights::new(FitDegree::Quadratic, 4, period).unwrap();
    let p: [f64; 6] = std::array::from_fn(|k| poly(&c, -(k as f64) * period));
    let dot = |w: &[f64; 6]| w.iter().zip(&p).map(|(a, b)| a * b).sum::<f64>();
    assert!((dot(&w.position) - poly(&c, 4.0 * period)).abs() < 1e-9);
    assert!((dot(&w.velocity) - dpoly(&c, 4.0 * period)).abs() < 1e-7);
    assert!((dot(&w.acceleration) - 1400.0).abs() < 1e-4);
    assert!(FirWeights::new(FitDegree::Line, 0, period).is_err());
    assert!(FirWeights::new(FitDegree::Line, 1, -1.0).is_err());
}

fn compare_least_squares(
    case: &Value,
    degree: FitDegree,
    reference: &Value,
) -> Result<usize, String> {
    let z = floats(&case["z"]);
    let period = f(&case["period"]);
    let mut ls = LeastSquares::new(degree, DofSet::POINT, period, 1).unwrap();
    let rows = reference["rows"].as_array().unwrap();
    let mut checked = 0;
    for (k, &v) in z.iter().enumerate() {
        let Some(p) = ls.push(&point(v)).unwrap() else {
            continue;
        };
        let row = rows
            .iter()
            .find(|r| r["sample"].as_u64() == Some(k as u64))
            .unwrap();
        for (i, scale) in [1.0, 2.0, -1.0].into_iter().enumerate() {
            let at = format!("{} sample {k} dof {i}", case["name"]);
            agree(
                &format!("{at} position"),
                p.position[i],
                scale * f(&row["position"]),
            )?;
            agree(
                &format!("{at} velocity"),
                p.velocity[i],
                scale * f(&row["velocity"]),
            )?;
            agree(
                &format!("{at} acceleration"),
                p.acceleration[i],
                scale * f(&row["acceleration"]),
            )?;
        }
        checked += 1;
    }
    Ok(checked)
}

#[test]
fn least_squares_fits_agree_with_numpy_polyfit() {
    let fx = fixtures();
    for case in fx["cases"].as_array().unwrap() {
        let refs = case["least_squares"].as_array().unwrap();
        for (degree, r) in [FitDegree::Line, FitDegree::Quadratic, FitDegree::Cubic]
            .into_iter()
            .zip(refs)
        {
            assert_eq!(r["degree"].as_u64(), Some(degree.degree() as u64));
            let n = compare_least_squares(case, degree, r).unwrap();
            assert_eq!(n, case["z"].as_array().unwrap().len() - 5);
        }
        // Broken case: the line's predictions are not numpy's quadratic fit.
        assert!(compare_least_squares(case, FitDegree::Line, &refs[1]).is_err());
    }
}

// ---------------------------------------------------------------- g-h-k

#[test]
fn critical_damping_gains_are_filterpys() {
    let fx = fixtures();
    for c in fx["critical_damping"].as_array().unwrap() {
        let theta = f(&c["theta"]);
        let (g, h, k) = critical_damping_gains(theta).unwrap();
        let want = floats(&c["order3"]);
        let check = |(g, h, k): (f64, f64, f64)| -> Result<(), String> {
            agree_rel(&format!("theta {theta} g"), g, want[0])?;
            agree_rel(&format!("theta {theta} h"), h, want[1])?;
            agree_rel(&format!("theta {theta} k"), k, want[2])
        };
        check((g, h, k)).unwrap();
        // Broken case: a slightly different theta gives other gains.
        let other = if theta < 1.0 {
            theta + 1e-6
        } else {
            theta - 1e-6
        };
        assert!(check(critical_damping_gains(other).unwrap()).is_err());
    }
    assert!(critical_damping_gains(1.5).is_err());
    assert!(critical_damping_gains(-0.1).is_err());
    assert!(critical_damping_gains(f64::NAN).is_err());
}

fn compare_abg(case: &Value, reference: &Value, theta: f64) -> Result<(), String> {
    let z = floats(&case["z"]);
    let period = f(&case["period"]);
    let steps = reference["steps"].as_array().unwrap();
    let mut abg = AlphaBetaGamma::new(theta, DofSet::POINT, period, 1).unwrap();
    let mut predictions = 0;
    for (k, &v) in z.iter().enumerate() {
        let out = abg.push(&point(v)).unwrap();
        let at = format!("{} theta {theta} sample {k}", case["name"]);
        if k >= 3 {
            // The state after filterpy's update with this sample.
            let s = steps
                .iter()
                .find(|s| s["sample"].as_u64() == Some(k as u64));
            let s = s.unwrap();
            let got = abg.state(0);
            agree(&format!("{at} x"), got.x, f(&s["x"]))?;
            agree(&format!("{at} dx"), got.dx, f(&s["dx"]))?;
            agree(&format!("{at} ddx"), got.ddx, f(&s["ddx"]))?;
            let twice = abg.state(1);
            agree(&format!("{at} dof 1 x"), twice.x, 2.0 * f(&s["x"]))?;
        }
        // The prediction made at k is filterpy's prediction step of update k + 1.
        if let (Some(p), Some(next)) = (
            out,
            steps
                .iter()
                .find(|s| s["sample"].as_u64() == Some(k as u64 + 1)),
        ) {
            agree(
                &format!("{at} predicted x"),
                p.position[0],
                f(&next["x_prediction"]),
            )?;
            agree(
                &format!("{at} predicted dx"),
                p.velocity[0],
                f(&next["dx_prediction"]),
            )?;
            agree(
                &format!("{at} predicted ddx"),
                p.acceleration[0],
                f(&next["ddx_prediction"]),
            )?;
            agree(
                &format!("{at} predicted dof 2 x"),
                p.position[2],
                -f(&next["x_prediction"]),
            )?;
            predictions += 1;
        }
    }
    if predictions + 6 != z.len() {
        return Err(format!("{predictions} predictions checked"));
    }
    Ok(())
}

#[test]
fn abg_tracker_agrees_with_filterpy_ghk_filter() {
    let fx = fixtures();
    for case in fx["cases"].as_array().unwrap() {
        for r in case["abg"].as_array().unwrap() {
            let theta = f(&r["theta"]);
            let gains = floats(&r["gains"]);
            let (g, h, k) = critical_damping_gains(theta).unwrap();
            agree_rel("g", g, gains[0]).unwrap();
            agree_rel("h", h, gains[1]).unwrap();
            agree_rel("k", k, gains[2]).unwrap();
            compare_abg(case, r, theta).unwrap();
            // Broken case: another theta does not reproduce the reference.
            assert!(compare_abg(case, r, theta + 0.01).is_err());
        }
    }
}

#[test]
fn abg_state_prediction_is_filterpys_predict_step() {
    let s = GhkState::from_three(1.0, 2.0, 4.0, 0.5);
    assert_eq!((s.x, s.dx, s.ddx), (4.0, 4.0, 4.0));
    let p = s.predicted(0.5);
    assert_eq!((p.x, p.dx, p.ddx), (4.0 + 2.0 + 0.5, 6.0, 4.0));
}

// ---------------------------------------------------------------- Kalman

fn matrix_rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(floats).collect()
}

#[test]
fn q_discrete_white_noise_and_transition_are_filterpys() {
    let fx = fixtures();
    for c in fx["q_discrete_white_noise"].as_array().unwrap() {
        let (dim, dt, var) = (c["dim"].as_u64().unwrap(), f(&c["dt"]), f(&c["var"]));
        let want = matrix_rows(&c["Q"]);
        let check = |got: &dyn Fn(usize, usize) -> f64, scale: f64| -> Result<(), String> {
            for (i, row) in want.iter().enumerate() {
                for (j, &w) in row.iter().enumerate() {
                    agree_rel(
                        &format!("Q{dim} dt {dt} var {var} [{i}][{j}]"),
                        got(i, j),
                        w * scale,
                    )?;
                }
            }
            Ok(())
        };
        if dim == 2 {
            let q = q_discrete_white_noise::<2>(dt, var);
            check(&|i, j| q[(i, j)], 1.0).unwrap();
            // Broken case: another variance.
            let q2 = q_discrete_white_noise::<2>(dt, var * (1.0 + 1e-6));
            assert!(check(&|i, j| q2[(i, j)], 1.0).is_err());
        } else {
            let q = q_discrete_white_noise::<3>(dt, var);
            check(&|i, j| q[(i, j)], 1.0).unwrap();
            let q2 = q_discrete_white_noise::<3>(dt * (1.0 + 1e-6), var);
            assert!(check(&|i, j| q2[(i, j)], 1.0).is_err());
        }
    }
}

fn compare_kalman<const N: usize>(
    case: &Value,
    reference: &Value,
    params: KalmanParams,
) -> Result<(), String> {
    let z = floats(&case["z"]);
    let period = f(&case["period"]);
    let name = format!("{} kalman-{N}", case["name"]);
    // The fixed matrices.
    let fm = transition::<N>(period);
    for (i, row) in matrix_rows(&reference["F"]).iter().enumerate() {
        for (j, &w) in row.iter().enumerate() {
            agree_rel(&format!("{name} F[{i}][{j}]"), fm[(i, j)], w)?;
        }
    }
    let q = q_discrete_white_noise::<N>(period, params.process_sigma * params.process_sigma);
    for (i, row) in matrix_rows(&reference["Q"]).iter().enumerate() {
        for (j, &w) in row.iter().enumerate() {
            agree_rel(&format!("{name} Q[{i}][{j}]"), q[(i, j)], w)?;
        }
    }
    let j0 = initialisation::<N>(period);
    let latest: Vec<f64> = (0..N).map(|i| z[N - 1 - i]).collect();
    for (i, &want) in floats(&reference["x0"]).iter().enumerate() {
        let got: f64 = (0..N).map(|c| j0[(i, c)] * latest[c]).sum();
        agree_rel(&format!("{name} x0[{i}]"), got, want)?;
    }
    let steps = reference["steps"].as_array().unwrap();
    let mut tracker =
        anticipator::predict::kalman::KalmanTracker::<N>::new(params, DofSet::POINT, period, 1)
            .unwrap();
    let mut predictions = 0;
    for (k, &v) in z.iter().enumerate() {
        let out = tracker.push(&point(v)).unwrap();
        let at = format!("{name} sample {k}");
        let filter = tracker.filter(0);
        if k + 1 == N {
            for (i, row) in matrix_rows(&reference["P0"]).iter().enumerate() {
                for (c, &w) in row.iter().enumerate() {
                    agree_rel(&format!("{at} P0[{i}][{c}]"), filter.p[(i, c)], w)?;
                }
            }
        }
        if let Some(s) = steps
            .iter()
            .find(|s| s["sample"].as_u64() == Some(k as u64))
        {
            for (i, &w) in floats(&s["x_post"]).iter().enumerate() {
                agree(&format!("{at} x_post[{i}]"), filter.x[i], w)?;
                agree(
                    &format!("{at} dof 1 x_post[{i}]"),
                    tracker.filter(1).x[i],
                    2.0 * w,
                )?;
            }
            for (i, row) in matrix_rows(&s["P_post"]).iter().enumerate() {
                for (c, &w) in row.iter().enumerate() {
                    agree_rel(&format!("{at} P_post[{i}][{c}]"), filter.p[(i, c)], w)?;
                }
            }
        }
        if let (Some(p), Some(next)) = (
            out,
            steps
                .iter()
                .find(|s| s["sample"].as_u64() == Some(k as u64 + 1)),
        ) {
            let prior = floats(&next["x_prior"]);
            agree(&format!("{at} predicted position"), p.position[0], prior[0])?;
            agree(&format!("{at} predicted velocity"), p.velocity[0], prior[1])?;
            let acc = if N == 3 { prior[2] } else { 0.0 };
            agree(
                &format!("{at} predicted acceleration"),
                p.acceleration[0],
                acc,
            )?;
            agree(
                &format!("{at} predicted dof 2 position"),
                p.position[2],
                -prior[0],
            )?;
            predictions += 1;
        }
    }
    if predictions + 6 != z.len() {
        return Err(format!("{predictions} predictions checked"));
    }
    Ok(())
}

#[test]
fn kalman_filters_agree_with_filterpy() {
    let fx = fixtures();
    let mut checked = 0;
    for case in fx["cases"].as_array().unwrap() {
        for r in case["kalman"].as_array().unwrap() {
            let params = KalmanParams {
                measurement_sigma: f(&r["measurement_sigma"]),
                process_sigma: f(&r["process_sigma"]),
            };
            let wrong_q = KalmanParams {
                process_sigma: params.process_sigma * 1.001,
                ..params
            };
            let wrong_r = KalmanParams {
                measurement_sigma: params.measurement_sigma * 1.001,
                ..params
            };
            match r["states"].as_u64() {
                Some(2) => {
                    compare_kalman::<2>(case, r, params).unwrap();
                    // Broken cases: another Q, another R.
                    assert!(compare_kalman::<2>(case, r, wrong_q).is_err());
                    assert!(compare_kalman::<2>(case, r, wrong_r).is_err());
                }
                Some(3) => {
                    compare_kalman::<3>(case, r, params).unwrap();
                    assert!(compare_kalman::<3>(case, r, wrong_q).is_err());
                    assert!(compare_kalman::<3>(case, r, wrong_r).is_err());
                }
                other => panic!("states {other:?}"),
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 9);
}

#[test]
fn kalman_parameters_are_checked() {
    let bad = KalmanParams {
        measurement_sigma: 0.0,
        process_sigma: 1.0,
    };
    let e = KalmanCv::new(bad, DofSet::POINT, 0.02, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("measurement_sigma"), "{e}");
    let ok = ClassicalParams::default().linear.kalman_ca;
    assert!(KalmanCa::new(ok, DofSet::POINT, 0.0, 1).is_err());
    assert!(KalmanCa::new(ok, DofSet::POINT, 0.02, 0).is_err());
}

// ---------------------------------------------------------------- methods

#[test]
fn method_names_are_the_issues() {
    let names = [
        "network",
        "cubic",
        "exact-cubic",
        "ls-line",
        "ls-quadratic",
        "ls-cubic",
        "abg",
        "kalman-cv",
        "kalman-ca",
    ];
    assert_eq!(Method::ALL.len(), names.len());
    for (m, n) in Method::ALL.into_iter().zip(names) {
        assert_eq!(m.to_string(), n);
        assert_eq!(n.parse::<Method>().unwrap(), m);
        assert_eq!(serde_json::to_string(&m).unwrap(), format!("\"{n}\""));
        assert_eq!(
            serde_json::from_str::<Method>(&format!("\"{n}\"")).unwrap(),
            m
        );
    }
    let e = "kalman".parse::<Method>().unwrap_err().to_string();
    assert!(e.contains("kalman") && e.contains("kalman-ca"), "{e}");
}

fn config<'a>(
    dofs: DofSet,
    period: f64,
    rho: &'a RhoTable,
    network: Option<&'a dyn DisplacementMap>,
) -> OnlineConfig<'a> {
    OnlineConfig {
        dofs,
        period,
        horizon: 1,
        rho,
        classical: ClassicalParams::default(),
        network,
    }
}

#[test]
fn every_predictor_restarts_at_a_gap_as_if_the_file_began_there() {
    // A curved path with a gap after sample 14: predictions after the gap
    // are those of a fresh predictor on the samples after the gap.
    let period = 0.02;
    let path = |k: usize| {
        let t = k as f64 * period;
        [500.0 * t.sin(), 300.0 * (2.0 * t).cos(), 40.0 * t * t]
    };
    let keep: Vec<usize> = (0..15).chain(18..40).collect();
    let times: Vec<f64> = keep.iter().map(|&k| k as f64 * period).collect();
    let samples: Vec<Vec<f64>> = keep.iter().map(|&k| path(k).to_vec()).collect();
    let file = MeasurementFile::new(DofSet::POINT, times, samples.clone(), 0.01, "gap").unwrap();
    assert_eq!((file.gaps(), file.restarts()), (1, 1));
    let after = MeasurementFile::new(
        DofSet::POINT,
        keep[15..].iter().map(|&k| k as f64 * period).collect(),
        samples[15..].to_vec(),
        0.01,
        "after",
    )
    .unwrap();
    let (_, net) = default_model().unwrap();
    let rho = RhoTable::uniform(3, Rho::uniform(22.5));
    for m in Method::ALL {
        let mut p = build(m, &config(DofSet::POINT, period, &rho, Some(&net))).unwrap();
        let rows = file.predict(p.as_mut()).unwrap();
        assert_eq!(rows.len(), (15 - 5) + (22 - 5), "{m}");
        assert!(rows.iter().all(|r| r.sample != 15 + 4), "{m}");
        let mut fresh = build(m, &config(DofSet::POINT, period, &rho, Some(&net))).unwrap();
        let want = after.predict(fresh.as_mut()).unwrap();
        for (got, want) in rows[10..].iter().zip(&want) {
            assert_eq!(got.prediction, want.prediction, "{m}");
            assert_eq!(got.sample, want.sample + 15);
        }
        // Broken case: without the restart (one segment), the filters'
        // predictions after the gap differ from a fresh start.
        if m.is_filter() {
            let mut run_on = build(m, &config(DofSet::POINT, period, &rho, None)).unwrap();
            let mut across = Vec::new();
            for s in &samples {
                across.push(run_on.push(s).unwrap());
            }
            let after_gap = across[15 + 5].unwrap();
            assert_ne!(after_gap, want[0].prediction, "{m}");
        }
    }
}

#[test]
fn the_network_method_needs_a_network() {
    let rho = RhoTable::uniform(3, Rho::uniform(22.5));
    let e = build(Method::Network, &config(DofSet::POINT, 0.02, &rho, None))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("network"), "{e}");
}

// ---------------------------------------------------------------- Hawk-Eye

fn hawkeye() -> MeasurementFile {
    read_measurements(&data("hawkeye-ball-1.csv"), 0.01).unwrap()
}

/// One-step-ahead RMS error (mm) of `method` on the Hawk-Eye file.
fn hawkeye_rms(method: Method, rho_position: f64) -> (f64, usize) {
    hawkeye_rms_with(method, rho_position, 1, ClassicalParams::default())
}

/// RMS error (mm) `horizon` periods ahead against the measurement then.
fn hawkeye_rms_with(
    method: Method,
    rho_position: f64,
    horizon: usize,
    classical: ClassicalParams,
) -> (f64, usize) {
    let file = hawkeye();
    let (model, net) = default_model().unwrap();
    let rho = RhoTable::uniform(
        3,
        Rho {
            position: rho_position,
            velocity: model.rho,
            acceleration: model.rho,
        },
    );
    let c = OnlineConfig {
        horizon,
        classical,
        ..config(file.dofs, file.period, &rho, Some(&net))
    };
    let mut p = build(method, &c).unwrap();
    let rows = file.predict(p.as_mut()).unwrap();
    let e = file.error_vs_measured(&rows, horizon);
    (e.position_rms, e.steps)
}

#[test]
fn hawkeye_errors_ahead_and_the_classical_parameters() {
    // The figures of docs/real-data.md beyond one step: 5 periods ahead
    // (100 ms), and how the classical predictors depend on their parameters.
    let (model, _) = default_model().unwrap();
    let d = ClassicalParams::default();
    println!("5 periods ahead, RMS mm (rho-position 800 for the network):");
    for m in Method::ALL {
        let rho = if m == Method::Network {
            800.0
        } else {
            model.rho
        };
        let (rms, steps) = hawkeye_rms_with(m, rho, 5, d);
        assert_eq!(steps, 2969 - 10, "{m}");
        println!("  {m:<13} {rms:8.2}");
    }
    println!("abg theta: RMS mm");
    for theta in [0.2, 0.3, 0.4, 0.5, 0.6, 0.7] {
        let (rms, _) = hawkeye_rms_with(
            Method::Abg,
            0.0 + model.rho,
            1,
            ClassicalParams {
                linear: GroupParams {
                    abg_theta: theta,
                    ..d.linear
                },
                ..d
            },
        );
        println!("  {theta:.1} {rms:8.2}");
    }
    println!("kalman process sigma (mm/s^2), measurement sigma 5 mm: CV, CA RMS mm");
    let mut cv_best = f64::INFINITY;
    for q in [100.0, 1e3, 1e4, 3e4, 1e5, 3e5] {
        let cv = KalmanParams {
            measurement_sigma: 5.0,
            process_sigma: q,
        };
        let (a, _) = hawkeye_rms_with(
            Method::KalmanCv,
            model.rho,
            1,
            ClassicalParams {
                linear: GroupParams {
                    kalman_cv: cv,
                    ..d.linear
                },
                ..d
            },
        );
        let (b, _) = hawkeye_rms_with(
            Method::KalmanCa,
            model.rho,
            1,
            ClassicalParams {
                linear: GroupParams {
                    kalman_ca: cv,
                    ..d.linear
                },
                ..d
            },
        );
        cv_best = cv_best.min(a);
        println!("  {q:8.0} {a:8.2} {b:8.2}");
    }
    // The filters' error depends on their process noise: not a constant.
    assert!(cv_best < hawkeye_rms(Method::KalmanCv, model.rho).0 + 1e-9);
}

#[test]
fn every_predictor_runs_over_the_hawkeye_file() {
    let (model, _) = default_model().unwrap();
    let mut table = Vec::new();
    for m in Method::ALL {
        let (rms, steps) = hawkeye_rms(m, model.rho);
        assert_eq!(
            steps,
            2969 - 6,
            "{m}: every sample from the sixth to the last but one"
        );
        assert!(rms.is_finite() && rms > 0.0, "{m}: {rms}");
        table.push((m, rms));
    }
    let (net800, _) = hawkeye_rms(Method::Network, 800.0);
    println!(
        "one-step-ahead RMS error against the next measurement, mm (rho {}):",
        model.rho
    );
    for (m, rms) in &table {
        println!("  {m:<13} {rms:8.2}");
    }
    println!("  network with rho-position 800: {net800:.2}");
    let rms = |m: Method| table.iter().find(|(n, _)| *n == m).unwrap().1;
    // The issue's figures (measured there on the file resampled to an exact
    // grid): 105.9 mm for the network at the default rho, 23.7 mm for the
    // paper's cubic, 23.3 mm for the network with rho-position 800.
    assert!(
        (rms(Method::Network) - 105.9).abs() < 1.0,
        "{}",
        rms(Method::Network)
    );
    assert!(
        (rms(Method::Cubic) - 23.7).abs() < 0.3,
        "{}",
        rms(Method::Cubic)
    );
    assert!((net800 - 23.3).abs() < 0.3, "{net800}");
}
