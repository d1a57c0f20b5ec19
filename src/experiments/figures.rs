//! Figures 5-10 of the paper redrawn from our runs (real path dotted, CP
//! dashed, NN solid), and the figures `docs/reproduction.md` adds: the
//! training curve and the noise / normalisation sweeps that explain the
//! variance ratio.
//!
//! Every figure is computed here from the built-in scenarios, the shipped
//! default network and fixed seeds, so it is the same on every run.

use std::path::{Path, PathBuf};

use super::run::{Method, Trace, trace};
use super::table1::{Table1Config, evaluate_row};
use crate::motion::{NoiseDistribution, NoiseLevel, Scenario};
use crate::net::{EpochStats, Network};
use crate::plot::{Figure, FigureFormat, LineStyle, Panel, Series, Series3, colors};
use crate::predict::{Quantity, Rho, RhoTable};
use crate::{Error, Result};

/// File stems of Figures 5-10, in order.
pub const FIGURE_NAMES: [&str; 6] = [
    "fig5_packaging_outlines",
    "fig6_planar_modulated_circle",
    "fig7_planar_x_theta",
    "fig8_spatial_modulated_circle",
    "fig9_spatial_z_phi_psi",
    "fig10_noisy_packaging_errors",
];

/// Seed of the noisy run of Fig. 10.
pub const FIG10_SEED: u64 = 10;

/// The rectangle drawn for the packaged object in Fig. 5: 40 mm x 20 mm.
const OUTLINE: (f64, f64) = (40.0, 20.0);

fn builtin(name: &str) -> Result<Scenario> {
    Scenario::builtin(name)
        .ok_or_else(|| Error::invalid("figures", "scenario", format!("no built-in {name}")))
}

fn run(scenario: &Scenario, level: NoiseLevel, seed: u64, net: &Network) -> Trace {
    let sampled = scenario.sample(level, NoiseDistribution::Uniform, seed);
    trace(sampled, &scenario.rho_table(), scenario.period, net)
}

/// `(t, value)` of the samples where `values` is defined.
fn timed(times: &[f64], values: impl Iterator<Item = f64>) -> Vec<(f64, f64)> {
    times
        .iter()
        .zip(values)
        .filter(|(_, v)| v.is_finite())
        .map(|(&t, v)| (t, v))
        .collect()
}

fn real_series(points: Vec<(f64, f64)>) -> Series {
    Series::line("real path", points, LineStyle::Dotted, colors::REAL)
}

fn predicted(label: Method, points: Vec<(f64, f64)>) -> Series {
    match label {
        Method::Cubic => Series::line(
            "CP: paper's cubic",
            points,
            LineStyle::Dashed,
            colors::CUBIC,
        ),
        Method::Network => Series::line("NN: network", points, LineStyle::Solid, colors::NETWORK),
        Method::ExactCubic => Series::line("exact cubic", points, LineStyle::Dashed, colors::EXACT),
    }
}

/// Units of a DOF (`mm` or `deg`) for a quantity.
fn unit(angle: bool, q: Quantity) -> &'static str {
    match (angle, q) {
        (false, Quantity::Position) => "mm",
        (false, Quantity::Velocity) => "mm/s",
        (false, Quantity::Acceleration) => "mm/s^2",
        (true, Quantity::Position) => "deg",
        (true, Quantity::Velocity) => "deg/s",
        (true, Quantity::Acceleration) => "deg/s^2",
    }
}

/// The time series of one quantity of one DOF: truth dotted, CP dashed,
/// NN solid.
fn quantity_panel(tr: &Trace, dof: usize, name: &str, angle: bool, q: Quantity) -> Panel {
    let times = &tr.sampled.times;
    let truth = timed(times, (0..times.len()).map(|j| tr.sampled.truth(q, j)[dof]));
    let mut series = vec![real_series(truth)];
    for m in [Method::Cubic, Method::Network] {
        series.push(predicted(
            m,
            timed(times, tr.predictions(m, q, dof).iter().copied()),
        ));
    }
    let what = match q {
        Quantity::Position if angle => "orientation",
        Quantity::Position => "position",
        Quantity::Velocity => "velocity",
        Quantity::Acceleration => "acceleration",
    };
    Panel::chart(
        format!("{what} {name}"),
        "time (s)",
        format!("{what} ({})", unit(angle, q)),
        series,
    )
}

/// One column per DOF `(index, name, is an angle)`, one row per
/// quantity (position, velocity, acceleration).
fn dof_figure(title: &str, tr: &Trace, dofs: &[(usize, &str, bool)]) -> Figure {
    let mut panels = Vec::new();
    for q in Quantity::ALL {
        for &(dof, name, angle) in dofs {
            panels.push(quantity_panel(tr, dof, name, angle, q));
        }
    }
    Figure::new(title, panels, dofs.len(), (1200, 1200))
}

/// Corners of the object's outline centred at `(x, y)`, rotated by `theta`
/// degrees, closed.
fn outline(x: f64, y: f64, theta: f64) -> Vec<(f64, f64)> {
    let (s, c) = theta.to_radians().sin_cos();
    let (a, b) = (OUTLINE.0 / 2.0, OUTLINE.1 / 2.0);
    [(-a, -b), (a, -b), (a, b), (-a, b), (-a, -b)]
        .iter()
        .map(|&(u, v)| (x + c * u - s * v, y + s * u + c * v))
        .collect()
}

/// Fig. 5: the packaging slide sampled every 0.16 s (so the outlines do not
/// overlap), the object's outline at each sample: real dotted, NN solid
/// (from the fifth sample: the position module needs four), CP dashed.
fn figure5(net: &Network) -> Result<Figure> {
    let s = builtin("packaging")?.with_period(0.16)?;
    let tr = run(&s, NoiseLevel::default(), 0, net);
    let n = tr.sampled.times.len();
    let real: Vec<_> = (0..n)
        .map(|j| {
            let p = &tr.sampled.position[j];
            outline(p[0], p[1], p[2])
        })
        .collect();
    let mut series = vec![Series {
        label: "real outline".into(),
        paths: real,
        style: LineStyle::Dotted,
        color: colors::REAL,
    }];
    for m in [Method::Cubic, Method::Network] {
        let q = Quantity::Position;
        let (x, y, th) = (
            tr.predictions(m, q, 0),
            tr.predictions(m, q, 1),
            tr.predictions(m, q, 2),
        );
        let paths = (0..n)
            .filter(|&j| x[j].is_finite())
            .map(|j| outline(x[j], y[j], th[j]))
            .collect();
        let (label, style, color) = match m {
            Method::Cubic => (
                "CP outline (paper's cubic)",
                LineStyle::Dashed,
                colors::CUBIC,
            ),
            _ => ("NN outline (network)", LineStyle::Solid, colors::NETWORK),
        };
        series.push(Series {
            label: label.into(),
            paths,
            style,
            color,
        });
    }
    let centre = (0..n)
        .map(|j| (tr.sampled.position[j][0], tr.sampled.position[j][1]))
        .collect();
    series.push(Series::line(
        "real path of the centre",
        centre,
        LineStyle::Dotted,
        colors::MEASURED,
    ));
    let panel = Panel::chart(
        "40 x 20 mm object, T = 0.16 s, 45 deg/s rotation, no noise",
        "x (mm)",
        "y (mm)",
        series,
    )
    .with_equal_aspect();
    Ok(Figure::new(
        "Fig. 5: trajectory of the sliding object in the packaging process",
        vec![panel],
        1,
        (1200, 700),
    ))
}

/// Fig. 6: the planar modulated circle in the plane.
fn figure6(net: &Network) -> Result<(Figure, Trace)> {
    let s = builtin("modulated-circle")?;
    let tr = run(&s, NoiseLevel::default(), 0, net);
    let q = Quantity::Position;
    let xy = |xs: &[f64], ys: &[f64]| -> Vec<(f64, f64)> {
        xs.iter()
            .zip(ys)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(&x, &y)| (x, y))
            .collect()
    };
    let real: Vec<(f64, f64)> = tr.sampled.position.iter().map(|p| (p[0], p[1])).collect();
    let mut series = vec![real_series(real)];
    for m in [Method::Cubic, Method::Network] {
        series.push(predicted(
            m,
            xy(tr.predictions(m, q, 0), tr.predictions(m, q, 1)),
        ));
    }
    let panel = Panel::chart(
        "x = r cos th, y = r sin th, r = 200 mm cos 2th, 36 deg/s, T = 0.04 s, no noise",
        "x (mm)",
        "y (mm)",
        series,
    )
    .with_equal_aspect();
    Ok((
        Figure::new(
            "Fig. 6: planar generic trajectory, one period ahead",
            vec![panel],
            1,
            (1000, 1000),
        ),
        tr,
    ))
}

fn figure8(net: &Network) -> Result<(Figure, Trace)> {
    let s = builtin("modulated-circle-3d")?;
    let tr = run(&s, NoiseLevel::default(), 0, net);
    let q = Quantity::Position;
    let real = tr
        .sampled
        .position
        .iter()
        .map(|p| (p[0], p[1], p[2]))
        .collect();
    let mut series = vec![Series3 {
        label: "real path".into(),
        points: real,
        style: LineStyle::Dotted,
        color: colors::REAL,
    }];
    for (m, label, style, color) in [
        (
            Method::Cubic,
            "CP: paper's cubic",
            LineStyle::Dashed,
            colors::CUBIC,
        ),
        (
            Method::Network,
            "NN: network",
            LineStyle::Solid,
            colors::NETWORK,
        ),
    ] {
        let (x, y, z) = (
            tr.predictions(m, q, 0),
            tr.predictions(m, q, 1),
            tr.predictions(m, q, 2),
        );
        let points = (0..x.len())
            .filter(|&j| x[j].is_finite())
            .map(|j| (x[j], y[j], z[j]))
            .collect();
        series.push(Series3 {
            label: label.into(),
            points,
            style,
            color,
        });
    }
    let panel = Panel::chart3d(
        "z = -r sin th, rotations 30, 20, 10 deg/s",
        ["x (mm)", "y (mm)", "z (mm)"],
        series,
    );
    Ok((
        Figure::new(
            "Fig. 8: spatial generic trajectory, one period ahead",
            vec![panel],
            1,
            (1100, 1000),
        ),
        tr,
    ))
}

/// Fig. 10: a noisy packaging run (Table I's 2.8 % / 2.8 % noise): left,
/// each axis with the measurements; right, the prediction errors against
/// the clean path.
fn figure10(net: &Network) -> Result<Figure> {
    let s = builtin("packaging")?;
    let level = NoiseLevel {
        position_pct: 2.8,
        orientation_pct: 2.8,
    };
    let tr = run(&s, level, FIG10_SEED, net);
    let times = &tr.sampled.times;
    let q = Quantity::Position;
    let mut panels = Vec::new();
    for (dof, name, angle) in [(0, "x", false), (1, "y", false), (2, "theta", true)] {
        let u = unit(angle, q);
        let measured = timed(times, tr.sampled.measured.iter().map(|p| p[dof]));
        let truth = timed(times, tr.sampled.position.iter().map(|p| p[dof]));
        let mut left = vec![
            real_series(truth.clone()),
            Series::line(
                "measured (noisy)",
                measured,
                LineStyle::Points,
                colors::MEASURED,
            ),
        ];
        let mut right = Vec::new();
        for m in [Method::Cubic, Method::Network] {
            let pred = tr.predictions(m, q, dof);
            left.push(predicted(m, timed(times, pred.iter().copied())));
            let err = timed(
                times,
                pred.iter()
                    .zip(&tr.sampled.position)
                    .map(|(p, t)| p - t[dof]),
            );
            let mut e = predicted(m, err);
            e.label = format!("{} error", e.label);
            right.push(e);
        }
        panels.push(Panel::chart(
            format!("{name}: real, measured, predicted"),
            "time (s)",
            format!("{name} ({u})"),
            left,
        ));
        panels.push(Panel::chart(
            format!("{name}: prediction error against the clean path"),
            "time (s)",
            format!("error ({u})"),
            right,
        ));
    }
    Ok(Figure::new(
        "Fig. 10: packaging slide with uniform noise of max 2.8 % of the working range (seed 10)",
        panels,
        2,
        (1200, 1200),
    ))
}

/// Writes Figures 5-10 to `out` in `format` with the shipped default model;
/// returns the paths written, in order.
pub fn write_figures(out: &Path, format: FigureFormat) -> Result<Vec<PathBuf>> {
    let (_, net) = crate::net::default_model()?;
    write_figures_with(out, format, &net)
}

/// [`write_figures`] with any network.
pub fn write_figures_with(out: &Path, format: FigureFormat, net: &Network) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let (f6, planar) = figure6(net)?;
    let (f8, spatial) = figure8(net)?;
    let figures = [
        figure5(net)?,
        f6,
        dof_figure(
            "Fig. 7: planar generic trajectory, along X and around Z (T = 0.04 s, no noise)",
            &planar,
            &[(0, "along X", false), (2, "around Z (theta)", true)],
        ),
        f8,
        // What the spatial motion adds to the planar one: z and the
        // rotations about Y and X (x and theta behave as in Fig. 7).
        dof_figure(
            "Fig. 9: spatial generic trajectory, along Z, around Y (phi) and around X (psi) (T = 0.04 s, no noise)",
            &spatial,
            &[
                (2, "along Z", false),
                (4, "around Y (phi)", true),
                (5, "around X (psi)", true),
            ],
        ),
        figure10(net)?,
    ];
    figures
        .iter()
        .zip(FIGURE_NAMES)
        .map(|(f, name)| f.save(&out.join(name), format))
        .collect()
}

/// The training curve: RMS and maximum normalised error per epoch (log
/// scale), with the paper's 0.02 target.
pub fn write_training_curve_figure(
    curve: &[EpochStats],
    target: f64,
    path: &Path,
    format: FigureFormat,
) -> Result<PathBuf> {
    // Every 10th epoch (and the last) keeps the file small; the curve is smooth.
    let pick = |f: fn(&EpochStats) -> f64| -> Vec<(f64, f64)> {
        curve
            .iter()
            .enumerate()
            .filter(|(i, _)| i % 10 == 0 || *i + 1 == curve.len())
            .map(|(_, s)| (s.epoch as f64, f(s)))
            .filter(|p| p.1 > 0.0)
            .collect()
    };
    let last = curve.last().map_or(1.0, |s| s.epoch as f64);
    let series = vec![
        Series::line(
            "max |error|",
            pick(|s| s.max),
            LineStyle::Solid,
            colors::NETWORK,
        ),
        Series::line(
            "RMS error",
            pick(|s| s.rms),
            LineStyle::Dashed,
            colors::CUBIC,
        ),
        Series::line(
            format!("target {target}"),
            vec![(0.0, target), (last, target)],
            LineStyle::Dotted,
            colors::REAL,
        ),
    ];
    let panel = Panel::chart(
        "333 patterns, per-pattern backpropagation, seed 1",
        "epoch",
        "normalised error (output units, rho = 22.5)",
        series,
    )
    .with_log_y();
    Figure::new(
        "Training curve of the 3-20-20-1 network",
        vec![panel],
        1,
        (1000, 650),
    )
    .save(path, format)
}

/// One point of a sweep: the NN/CP variance ratio and the NN minus CP mean
/// error of the position modules on x and theta.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SweepPoint {
    /// The swept value (noise % or rho multiplier).
    pub value: f64,
    /// NN/CP variance ratio along X.
    pub ratio_x: f64,
    /// NN/CP variance ratio around Z.
    pub ratio_theta: f64,
    /// NN mean error minus CP mean error along X (% of the working range).
    pub mean_gap_x: f64,
    /// The same around Z.
    pub mean_gap_theta: f64,
    /// Network position inputs outside the training domain (%).
    pub outside_pct: f64,
}

/// Noise maxima (% of the working range, position and orientation alike)
/// of the noise sweep.
pub const NOISE_SWEEP_PCT: [f64; 12] = [
    0.01, 0.03, 0.1, 0.2, 0.5, 1.0, 2.0, 3.1, 5.5, 11.1, 20.0, 40.0,
];
/// Multipliers of the derived rho in the normalisation sweep.
pub const RHO_SWEEP: [f64; 9] = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0];

fn point(value: f64, r: &super::table1::Row) -> SweepPoint {
    SweepPoint {
        value,
        ratio_x: r.x.nn_cp_variance_ratio,
        ratio_theta: r.theta.nn_cp_variance_ratio,
        mean_gap_x: r.x.nn.mean - r.x.cp.mean,
        mean_gap_theta: r.theta.nn.mean - r.theta.cp.mean,
        outside_pct: r.nn_inputs_outside_training_domain_pct.position,
    }
}

/// The noise sweep on the planar modulated circle (derived rho) and the
/// normalisation sweep at Table I's 6.3 % / 5.5 % noise (rho times a
/// multiplier), with `runs` runs per point.
pub fn sweeps(runs: usize, net: &Network) -> Result<(Vec<SweepPoint>, Vec<SweepPoint>)> {
    let s = builtin("modulated-circle")?;
    let rho = s.rho_table();
    let config = Table1Config {
        runs,
        seed: 7,
        ..Table1Config::default()
    };
    let noise = NOISE_SWEEP_PCT
        .iter()
        .enumerate()
        .map(|(i, &pct)| {
            let level = NoiseLevel {
                position_pct: pct,
                orientation_pct: pct,
            };
            evaluate_row(&s, &rho, level, &config, i, net).map(|r| point(pct, &r))
        })
        .collect::<Result<Vec<_>>>()?;
    let level = NoiseLevel {
        position_pct: 6.3,
        orientation_pct: 5.5,
    };
    let scaled = RHO_SWEEP
        .iter()
        .enumerate()
        .map(|(i, &k)| {
            let table = RhoTable(
                rho.0
                    .iter()
                    .map(|r| Rho {
                        position: r.position * k,
                        velocity: r.velocity * k,
                        acceleration: r.acceleration * k,
                    })
                    .collect(),
            );
            evaluate_row(&s, &table, level, &config, 100 + i, net).map(|r| point(k, &r))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((noise, scaled))
}

/// Draws the two sweeps (2 x 2 panels: variance ratio and mean-error gap
/// against the noise, then against the rho multiplier).
pub fn write_noise_sweep_figure(
    noise: &[SweepPoint],
    scaled: &[SweepPoint],
    path: &Path,
    format: FigureFormat,
) -> Result<PathBuf> {
    let curves = |pts: &[SweepPoint], f: fn(&SweepPoint) -> f64, g: fn(&SweepPoint) -> f64| {
        vec![
            Series::line(
                "along X",
                pts.iter().map(|p| (p.value, f(p))).collect(),
                LineStyle::Solid,
                colors::NETWORK,
            ),
            Series::line(
                "around Z",
                pts.iter().map(|p| (p.value, g(p))).collect(),
                LineStyle::Dashed,
                colors::CUBIC,
            ),
        ]
    };
    let mut ratio_noise = curves(noise, |p| p.ratio_x, |p| p.ratio_theta);
    let one = |pts: &[SweepPoint]| {
        Series::line(
            "ratio 1",
            vec![(pts[0].value, 1.0), (pts[pts.len() - 1].value, 1.0)],
            LineStyle::Dotted,
            colors::REAL,
        )
    };
    ratio_noise.push(one(noise));
    let mut ratio_rho = curves(scaled, |p| p.ratio_x, |p| p.ratio_theta);
    ratio_rho.push(one(scaled));
    let panels = vec![
        Panel::chart(
            "NN/CP variance ratio vs noise (derived rho)",
            "noise maximum (% of the working range)",
            "NN variance / CP variance",
            ratio_noise,
        )
        .with_log_x()
        .with_log_y(),
        Panel::chart(
            "NN minus CP mean error vs noise",
            "noise maximum (% of the working range)",
            "mean error gap (% of the working range)",
            curves(noise, |p| p.mean_gap_x, |p| p.mean_gap_theta),
        )
        .with_log_x(),
        Panel::chart(
            "NN/CP variance ratio vs rho (noise 6.3 % / 5.5 %)",
            "rho / derived rho",
            "NN variance / CP variance",
            ratio_rho,
        )
        .with_log_x()
        .with_log_y(),
        Panel::chart(
            "NN minus CP mean error vs rho",
            "rho / derived rho",
            "mean error gap (% of the working range)",
            curves(scaled, |p| p.mean_gap_x, |p| p.mean_gap_theta),
        )
        .with_log_x(),
    ];
    Figure::new(
        "Why the network's variance is lower: planar modulated circle, position modules",
        panels,
        2,
        (1200, 1000),
    )
    .save(path, format)
}
