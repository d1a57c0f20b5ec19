//! Draws `docs/figures/hawkeye-arcs.png`: the highest ballistic arc of the
//! Hawk-Eye ball track (samples 694-996, t = 13.9-19.9 s) with the
//! predictions of the f64 network (`--rho auto`), the paper's cubic, the
//! least-squares quadratic and the constant-velocity Kalman filter, one
//! step (20 ms) and five steps (100 ms) ahead, and each one's one-step
//! error along the arc.
//!
//! `cargo run --release --example hawkeye_arcs` (from the repository root).

use std::path::Path;

use anticipator::motion::read_measurements;
use anticipator::plot::{Figure, FigureFormat, LineStyle, Panel, Series, colors};
use anticipator::predict::{ClassicalParams, Method, OnlineConfig, Rho};

fn main() -> anticipator::Result<()> {
    let file = read_measurements(Path::new("tests/data/hawkeye-ball-1.csv"), 0.01)?;
    let (model, network) = anticipator::net::default_model()?;
    let rho = file.auto_rho(Rho {
        position: model.rho,
        velocity: model.rho,
        acceleration: model.rho,
    });
    let (first, last) = (694usize, 996usize);
    let z = 2; // the height column
    let t = |k: usize| file.times[k];
    let methods = [
        (Method::Network, colors::NETWORK),
        (Method::Cubic, colors::CUBIC),
        (Method::LsQuadratic, colors::EXACT),
        (Method::KalmanCv, (170, 90, 0)),
    ];
    let measured = Series {
        label: "measured (Hawk-Eye, 50 Hz)".into(),
        paths: vec![
            (first..=last)
                .map(|k| (t(k), file.samples[k][z] / 1e3))
                .collect(),
        ],
        style: LineStyle::Points,
        color: colors::MEASURED,
    };
    let mut height = vec![measured.clone()];
    let mut errors = Vec::new();
    for horizon in [1usize, 5] {
        for (method, color) in methods {
            let config = OnlineConfig {
                dofs: file.dofs,
                period: file.period,
                horizon,
                rho: &rho,
                classical: ClassicalParams::default(),
                network: Some(&network),
            };
            let mut p = anticipator::predict::online::build(method, &config)?;
            let rows = file.predict(p.as_mut())?;
            let score = file.error_vs_measured(&rows, horizon);
            let arc: Vec<_> = rows
                .iter()
                .filter(|r| (first..=last).contains(&(r.sample + horizon)))
                .collect();
            if horizon == 5 {
                height.push(Series::line(
                    format!(
                        "{}, 100 ms ahead ({:.1} mm RMS over the file)",
                        method.name(),
                        score.position_rms
                    ),
                    arc.iter()
                        .map(|r| (t(r.sample + horizon), r.prediction.position[z] / 1e3))
                        .collect(),
                    LineStyle::Solid,
                    color,
                ));
            } else {
                errors.push(Series::line(
                    format!(
                        "{}, 20 ms ahead ({:.1} mm RMS over the file)",
                        method.name(),
                        score.position_rms
                    ),
                    arc.iter()
                        .map(|r| {
                            let m = &file.samples[r.sample + 1];
                            let d: f64 = (0..3)
                                .map(|i| (r.prediction.position[i] - m[i]).powi(2))
                                .sum();
                            (t(r.sample + 1), d.sqrt())
                        })
                        .collect(),
                    LineStyle::Solid,
                    color,
                ));
            }
        }
    }
    let figure = Figure::new(
        "Hawk-Eye ball track: the highest arc and the predictions",
        vec![
            Panel::chart(
                "Height, measured and predicted 5 periods (100 ms) ahead",
                "t (s)",
                "z (m)",
                height,
            ),
            Panel::chart(
                "One-step (20 ms) error along the arc: |prediction - next measurement|",
                "t (s)",
                "error (mm)",
                errors,
            ),
        ],
        1,
        (1400, 1300),
    );
    let out = figure.save(Path::new("docs/figures/hawkeye-arcs"), FigureFormat::Png)?;
    println!("{}", out.display());
    Ok(())
}
