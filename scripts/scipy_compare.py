#!/usr/bin/env python3
"""brakevib's DOPRI5 side by side with SciPy's solve_ivp (RK45 and DOP853) on the
paper's block problem: same rtol/atol, output on the same uniform grid, and for each
solver the steps, RHS evaluations, time, and the largest deviation of the block
velocity from a DOP853 run at rtol = atol = 1e-12.

    python3 scripts/scipy_compare.py [--preset paper-cast-iron] [--rtol 1e-6] [--atol 1e-9]

Installs numpy and scipy into .venv/ (beside Cargo.toml) on first use.
"""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV = os.path.join(ROOT, ".venv")


def ensure_venv():
    py = os.path.join(VENV, "bin", "python")
    if os.path.realpath(sys.prefix) == os.path.realpath(VENV):
        return
    if not os.path.exists(py):
        print("scipy_compare: creating .venv with numpy and scipy", file=sys.stderr)
        subprocess.check_call([sys.executable, "-m", "venv", VENV])
    try:
        subprocess.check_call([py, "-c", "import numpy, scipy"], stderr=subprocess.DEVNULL)
    except subprocess.CalledProcessError:
        subprocess.check_call([py, "-m", "pip", "install", "--quiet", "numpy", "scipy"])
    os.execv(py, [py] + sys.argv)


ensure_venv()
import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

# Karwatzki coefficients k1..k5 of the paper's Eqs. (16) and (17), as in src/scenario.rs.
LAWS = {"cast-iron": (0.024, 62.5, 12.5, 100.0, 20.0), "composite": (0.055, 200.0, 50.0, 150.0, 75.0)}


def brakevib(*args):
    exe = os.path.join(ROOT, "target", "release", "brakevib")
    return subprocess.run([exe, *args], check=True, capture_output=True, text=True).stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="paper-cast-iron")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--atol", type=float, default=1e-9)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    sets = ["--preset", a.preset, "--set", f"rtol={a.rtol}", "--set", f"atol={a.atol}"]
    report = json.loads(brakevib("run", *sets, "--json"))
    sc, rs = report["scenario"], report["response"]
    if sc["friction_speed"] != "wheel" or sc["material"] not in LAWS:
        sys.exit("scipy_compare: this script models friction_speed = wheel with the paper's materials")
    m, c, k = sc["block_mass_kg"], rs["damping_ns_m"], sc["stiffness_n_m"]
    n_kn = rs["normal_force_kn"]
    v0, dec, T, fs = sc["initial_speed_kmh"] / 3.6, rs["deceleration_m_s2"], rs["duration_s"], sc["sample_rate_hz"]
    k1, k2, k3, k4, k5 = LAWS[sc["material"]]
    scale = k1 * (n_kn + k2) / (n_kn + k3)

    def rhs(t, y):
        vw = max(v0 - dec * t, 0.0)
        v = 3.6 * vw
        f = scale * (v + k4) / (v + k5) * n_kn * 1000.0
        return [y[1], (f - c * y[1] - k * y[0]) / m]

    grid = np.arange(int(np.floor(T * fs + 1e-9))) / fs

    def solve(method, rtol, atol):
        best, sol = float("inf"), None
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            sol = solve_ivp(rhs, (0.0, T), [0.0, 0.0], method=method, rtol=rtol, atol=atol, dense_output=True)
            ydot = sol.sol(grid)[1]
            best = min(best, time.perf_counter() - t0)
        return sol, ydot, best * 1e3

    ref_sol, ref, _ = solve("DOP853", 1e-12, 1e-12)
    rows = []
    for method in ["RK45", "DOP853"]:
        sol, ydot, ms = solve(method, a.rtol, a.atol)
        rows.append((f"SciPy {method}", len(sol.t) - 1, "-", sol.nfev, ms, np.max(np.abs(ydot - ref))))
    csv = brakevib("run", *sets, "--csv").splitlines()[1:]
    ours = np.array([float(line.split(",")[2]) for line in csv])
    bench = json.loads(brakevib("bench", *sets, "--repeat", "50"))
    rows.append(("brakevib DOPRI5", rs["steps_accepted"], rs["steps_rejected"], rs["rhs_evaluations"], bench["stages"]["ode"]["median_ms"], np.max(np.abs(ours - ref[: len(ours)]))))
    print(f"{a.preset}: rtol {a.rtol:g}, atol {a.atol:g}, {len(grid)} samples at {fs:g} Hz over {T:g} s; "
          f"reference SciPy DOP853 rtol = atol = 1e-12 ({len(ref_sol.t) - 1} steps)")
    print(f"{'solver':<18}{'accepted':>10}{'rejected':>10}{'RHS':>9}{'time [ms]':>12}{'max |Δẏ| [m/s]':>17}")
    for name, acc, rej, nfev, ms, dev in rows:
        print(f"{name:<18}{acc:>10}{rej:>10}{nfev:>9}{ms:>12.3f}{dev:>17.3e}")
    print("time: SciPy best of", a.repeat, "runs of solve_ivp plus dense evaluation on the grid; brakevib median of 50 runs of its ODE stage")


if __name__ == "__main__":
    main()
