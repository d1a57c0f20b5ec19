"""Reference values of the classical predictors, computed once with filterpy
and numpy, for the Rust tests in tests/classical.rs (CI never runs this).

Run from the repository root, in a virtual environment with filterpy and numpy:

    python3 -m venv .venv && .venv/bin/pip install filterpy numpy
    .venv/bin/python tests/data/classical/make_fixtures.py

It writes tests/data/classical/fixtures.json, recording the Python, numpy and
filterpy versions used. Two input signals: a noisy cubic (seeded) and the
first 80 samples of the x and z columns of tests/data/hawkeye-ball-1.csv.

Conventions shared with the Rust code (src/predict/abg.rs, kalman.rs,
least_squares.rs): windows and initialisations list samples latest first;
the g-h-k filter starts at the third sample from backward differences,
x = z2, dx = (z2 - z1)/T, ddx = (z2 - 2 z1 + z0)/T^2, and is updated from the
fourth on; a Kalman filter with N states starts at sample N from x0 = J z,
P0 = R J J^T, then predict() and update(z) for every later sample.
"""

import json
import platform
from pathlib import Path

import filterpy
import numpy as np
from filterpy.common import Q_discrete_white_noise
from filterpy.gh import critical_damping_parameters  # lives in filterpy.gh, not filterpy.common
from filterpy.gh import GHKFilter
from filterpy.kalman import KalmanFilter

HERE = Path(__file__).resolve().parent
HAWKEYE = HERE.parent / "hawkeye-ball-1.csv"


def init_matrix(n, dt):
    rows = [
        [1.0, 0.0, 0.0],
        [1.0 / dt, -1.0 / dt, 0.0],
        [1.0 / (dt * dt), -2.0 / (dt * dt), 1.0 / (dt * dt)],
    ]
    return np.array([r[:n] for r in rows[:n]])


def ghk_case(z, dt, theta):
    g, h, k = critical_damping_parameters(theta, order=3)
    z0, z1, z2 = z[0], z[1], z[2]
    f = GHKFilter(x=z2, dx=(z2 - z1) / dt, ddx=(z2 - 2 * z1 + z0) / dt**2, dt=dt, g=g, h=h, k=k)
    steps = []
    for i in range(3, len(z)):
        f.update(z[i])
        steps.append(
            {
                "sample": i,
                "x_prediction": float(f.x_prediction),
                "dx_prediction": float(f.dx_prediction),
                "ddx_prediction": float(f.ddx_prediction),
                "x": float(f.x),
                "dx": float(f.dx),
                "ddx": float(f.ddx),
            }
        )
    return {"theta": theta, "gains": [g, h, k], "steps": steps}


def kalman_case(z, dt, n, measurement_sigma, process_sigma):
    kf = KalmanFilter(dim_x=n, dim_z=1)
    if n == 2:
        kf.F = np.array([[1.0, dt], [0.0, 1.0]])
    else:
        kf.F = np.array([[1.0, dt, 0.5 * dt * dt], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    kf.H = np.array([[1.0] + [0.0] * (n - 1)])
    r = measurement_sigma**2
    kf.R = np.array([[r]])
    kf.Q = Q_discrete_white_noise(dim=n, dt=dt, var=process_sigma**2)
    j = init_matrix(n, dt)
    latest_first = np.array([z[n - 1 - i] for i in range(n)])
    kf.x = j @ latest_first
    kf.P = j @ j.T * r
    case = {
        "states": n,
        "measurement_sigma": measurement_sigma,
        "process_sigma": process_sigma,
        "F": kf.F.tolist(),
        "Q": kf.Q.tolist(),
        "x0": kf.x.tolist(),
        "P0": kf.P.tolist(),
        "steps": [],
    }
    for i in range(n, len(z)):
        kf.predict()
        prior = kf.x.copy()
        kf.update(z[i])
        case["steps"].append(
            {
                "sample": i,
                "x_prior": [float(v) for v in prior],
                "x_post": [float(v) for v in kf.x],
                "P_post": kf.P.tolist(),
            }
        )
    return case


def least_squares_case(z, dt, degree):
    rows = []
    s = np.array([-k * dt for k in range(6)])
    for i in range(5, len(z)):
        window = np.array([z[i - k] for k in range(6)])
        c = np.polyfit(s, window, degree)
        rows.append(
            {
                "sample": i,
                "position": float(np.polyval(c, dt)),
                "velocity": float(np.polyval(np.polyder(c, 1), dt)),
                "acceleration": float(np.polyval(np.polyder(c, 2), dt)) if degree >= 2 else 0.0,
            }
        )
    return {"degree": degree, "rows": rows}


def case(name, z, dt):
    z = [float(v) for v in z]
    return {
        "name": name,
        "period": dt,
        "z": z,
        "abg": [ghk_case(z, dt, theta) for theta in (0.3, 0.8)],
        "kalman": [
            kalman_case(z, dt, 2, 5.0, 10000.0),
            kalman_case(z, dt, 3, 5.0, 1000.0),
            kalman_case(z, dt, 3, 2.0, 50.0),
        ],
        "least_squares": [least_squares_case(z, dt, d) for d in (1, 2, 3)],
    }


def main():
    rng = np.random.default_rng(13)
    dt = 0.02
    t = np.arange(60) * dt
    cubic = 100.0 + 300.0 * t - 2000.0 * t**2 + 5000.0 * t**3 + rng.normal(0.0, 4.0, t.size)

    data = np.loadtxt(HAWKEYE, delimiter=",", skiprows=1)
    steps = np.diff(data[:, 0])
    period = float(np.median(steps[steps > 0]))
    head = data[:80]

    fixtures = {
        "generator": "tests/data/classical/make_fixtures.py",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "filterpy": filterpy.__version__,
        "critical_damping": [
            {"theta": th, "order2": list(critical_damping_parameters(th, 2)), "order3": list(critical_damping_parameters(th, 3))}
            for th in (0.0, 0.1, 0.5, 0.77, 1.0)
        ],
        "q_discrete_white_noise": [
            {"dim": d, "dt": h, "var": v, "Q": Q_discrete_white_noise(dim=d, dt=h, var=v).tolist()}
            for d in (2, 3)
            for (h, v) in ((0.02, 1.0), (0.1, 2.5), (0.04, 1e8))
        ],
        "cases": [
            case("noisy-cubic", cubic, dt),
            case("hawkeye-x", head[:, 1], period),
            case("hawkeye-z", head[:, 3], period),
        ],
    }
    out = HERE / "fixtures.json"
    out.write_text(json.dumps(fixtures, separators=(",", ":")) + "\n")
    print(f"wrote {out} (filterpy {filterpy.__version__}, numpy {np.__version__})")


if __name__ == "__main__":
    main()
