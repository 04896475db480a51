"""Cost of L(100) to 1e-6 on the cosine trench at D = 1, 256 cells: scipy's BDF on a NumPy
port of `kt` with `front: hamilton-jacobi` (src/numerics/kt_hj.rs) against tissuegrowth's
own runs of experiments/timing/, side by side in one run (`make bdf-compare`). Writes a
markdown table of the median of REPEATS wall times of each, run one at a time, to
results/bdf-compare.md, and fails if the port no longer agrees with the binary (BDF at
rtol 1e-10 within 1e-8 mm of the time-converged L(100)) or `time_tolerance: 3e-4` no
longer meets 1e-6 mm.

    .venv/bin/python scripts/bdf_compare.py [--repeats 3] [--bin target/release/tissuegrowth]
"""
import argparse
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_ivp

from tgplot import block
from tgplot import runs as tgplot_runs

ROOT = Path(__file__).resolve().parents[1]
TIMING = ROOT / "experiments" / "timing"
# The scene of experiments/timing/bdf-cosine.yaml; kf0, rho0 and the constant law are
# Physics::default() (src/model/mod.rs), A = 0 so zeta = eta.
N, PERIOD, END = 256, 2 * np.pi, 100.0
DS = PERIOD / N
D, KF, RHO0 = 1.0, 1.0, 0.016
# (rtol, atol): the rtol with scipy's default atol (1e-6, coarse for eta ≈ 0.016)
# and with atol below rtol × |eta| ≈ 1.6e-8 (mm, mm/day), so that rtol rules; the
# tighter pairs find what meets 1e-6 and check the port (its time error → 0).
BDF_TOLERANCES = [(1e-6, 1e-6), (1e-6, 1e-9), (1e-7, 1e-10), (1e-10, 1e-13)]
EULER_DT = 1e-5  # bdf-cosine-euler.yaml's forced step


# hamilton_jacobi.rs's INFLECTION_BOUND (revision 3 of the front), per mm.
INFLECTION_BOUND = 2.0


def smaller(a, b):
    """The smaller in magnitude, chosen smoothly, as hamilton_jacobi.rs's `smaller`
    (van Albada's average, regularised by eps = (INFLECTION_BOUND DS)^2 as in revision 3
    of the front, 0 where both are 0)."""
    eps = (INFLECTION_BOUND * DS) ** 2
    a2, b2 = a * a + eps, b * b + eps
    total = a2 + b2
    return np.where(total == 0.0, 0.0, (b2 * a + a2 * b) / np.where(total == 0.0, 1.0, total))


def minmod(a, b):
    return np.where(a * b > 0.0, np.where(np.abs(a) < np.abs(b), a, b), 0.0)


def geometry(r):
    """Face slopes (face k left of cell k), face metrics, and each cell's metric at the
    Godunov slope of its second-order one-sided slopes. Axis 0 is the cell, so that a 2-D `r`
    (columns of states) works too."""
    sigma = (r - np.roll(r, 1, axis=0)) / DS
    d0, d2, d3 = np.roll(sigma, 1, axis=0), np.roll(sigma, -1, axis=0), np.roll(sigma, -2, axis=0)
    minus = sigma + 0.5 * smaller(sigma - d0, d2 - sigma)
    plus = d2 - 0.5 * smaller(d2 - sigma, d3 - d2)
    p = np.sqrt(np.maximum(np.minimum(minus, 0.0) ** 2, np.maximum(plus, 0.0) ** 2))
    return sigma, np.sqrt(1.0 + sigma * sigma), np.sqrt(1.0 + p * p)


def rhs(t, u):
    """d/dt [r | eta] of kt_hj.rs's `rhs` on a periodic trench with kf constant."""
    r, eta = u[:N], u[N:]
    sigma, g_face, g_cell = geometry(r)
    rho = eta / g_cell
    slope = minmod(rho - np.roll(rho, 1, axis=0), np.roll(rho, -1, axis=0) - rho)
    rho_l, rho_r = np.roll(rho, 1, axis=0), rho
    el = (rho_l + 0.5 * np.roll(slope, 1, axis=0)) * g_face
    er = (rho_r - 0.5 * slope) * g_face
    inv = 1.0 / (1.0 + sigma * sigma)
    # Rusanov speed: the coupled (sigma, eta) system's spectral radius at the face.
    a = (1.0 + np.abs(sigma)) * inv * KF * np.maximum(np.abs(el), np.abs(er))
    flux = (0.5 * (-sigma * inv) * KF * (el * el + er * er) - 0.5 * a * (er - el)
            - D / DS * (rho_r - rho_l) / g_face)
    return np.concatenate([KF * eta, -(np.roll(flux, -1, axis=0) - flux) / DS])


def initial_state():
    x = (np.arange(N) + 0.5) * DS
    r = 2.0 + 0.5 * np.cos(2 * np.pi * 3 * x / PERIOD)
    return np.concatenate([r, RHO0 * geometry(r)[2]])


def length(u):
    return geometry(u[:N])[2].sum() * DS


def sparsity():
    """dr_i needs eta_i; deta_i needs r within 4 cells (metrics of rho's slopes' cells)
    and eta within 2, periodically."""
    def band(w):
        i = np.repeat(np.arange(N), 2 * w + 1)
        j = (i + np.tile(np.arange(-w, w + 1), N)) % N
        return sp.csr_matrix((np.ones(i.size), (i, j)), shape=(N, N))
    return sp.bmat([[None, sp.eye(N)], [band(4), band(2)]], format="csr")


def bdf(rtol, atol):
    """One timed solve. The banded sparsity makes the finite-difference Jacobian 19
    column groups instead of 512 columns (dense: 54 s at rtol 1e-6), and `vectorized`
    evaluates those groups in one call. RHS evaluations are counted as states evaluated,
    Jacobian columns included (solve_ivp's nfev leaves those out)."""
    count = [0]

    def f(t, u):
        count[0] += 1 if u.ndim == 1 else u.shape[1]
        return rhs(t, u)

    start = time.perf_counter()
    sol = solve_ivp(f, (0.0, END), initial_state(), method="BDF", rtol=rtol, atol=atol,
                    jac_sparsity=sparsity(), vectorized=True)
    wall = time.perf_counter() - start
    assert sol.success, sol.message
    return dict(L=length(sol.y[:, -1]), wall=wall, evals=count[0], nfev=sol.nfev,
                njev=sol.njev, nlu=sol.nlu, steps=sol.t.size - 1)


def run_binary(binary, manifest, out):
    """Every run of a manifest, one at a time: id -> (label, steps, wall_seconds, L(100))."""
    subprocess.run([binary, "run", manifest, "-o", out, "--force", "--quiet", "-j", "1"],
                   check=True, capture_output=True)
    runs = {}
    for rid, g in tgplot_runs(out):
        a = g.attrs
        assert a["outcome"] == "completed" and g.time.values[-1] == a["end_time"], a["outcome_detail"]
        label = (f"{a['integrator']}, safety {a['safety']:g}"
                 + (f", time_tolerance {a['time_tolerance']:g}" if "time_tolerance" in a else "")
                 + (", mirror half" if a["symmetry_copies"] > 1 else ""))
        runs[rid] = (label, int(a["steps"]), float(a["wall_seconds"]), float(g.L.values[-1]))
    return runs


def check_port(binary, out):
    """The NumPy state and rhs at t = 0 against the binary's t = 0 and one Euler step."""
    run_binary(binary, TIMING / "bdf-cosine-euler.yaml", out)
    ((_, g),) = tgplot_runs(out)
    state = np.concatenate([g.r.values, g.eta.values], axis=1)
    L0 = float(g.L.values[0])
    ours = initial_state()
    print(f"- L(0): binary {L0:.15f}, NumPy {length(ours):.15f} mm")
    rate = (state[1] - state[0]) / EULER_DT
    du = rhs(0.0, ours)
    for name, part in [("r", slice(0, N)), ("eta", slice(N, None))]:
        print(f"- t = 0, {name}: max |NumPy − binary| {np.abs(ours[part] - state[0][part]).max():.1e}; "
              f"rhs max |Δ| {np.abs(du[part] - rate[part]).max():.1e} of max |rhs| "
              f"{np.abs(rate[part]).max():.1e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=str(ROOT / "target" / "release" / "tissuegrowth"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="/tmp/bdf_compare")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    check_port(args.bin, out / "euler.h5")

    rows = {}  # label -> (cost, [wall...], L)
    for rep in range(args.repeats):
        for rtol, atol in BDF_TOLERANCES:
            b = bdf(rtol, atol)
            label = f"scipy BDF (NumPy port, whole), rtol {rtol:g}, atol {atol:g}"
            cost = (f"{b['evals']} RHS ({b['steps']} steps, nfev {b['nfev']}, "
                    f"{b['njev']} Jacobians, {b['nlu']} LU)")
            rows.setdefault(label, [cost, [], b["L"]])[1].append(b["wall"])
        for name in ("bdf-cosine", "bdf-cosine-reference"):
            for label, steps, wall, L in run_binary(args.bin, TIMING / f"{name}.yaml",
                                                    out / f"{name}.h5").values():
                # kt steps: IMEX 3 hyperbolic RHS (+2 solves), SSP-RK3 3; a controlled
                # step is 3 of them (one dt, two dt/2), rejected tries uncounted.
                per = 3 * (3 if "time_tolerance" in label else 1)
                label = "tissuegrowth kt-hj " + label + ("" if "mirror" in label else ", whole")
                rows.setdefault(label, [f"{steps} steps (≥ {per * steps} RHS)", [], L])[1].append(wall)
    ref_label = "tissuegrowth kt-hj ssp-rk3, safety 0.1, mirror half"
    L_ref = rows[ref_label][2]
    lines = [f"L_ref(100) = {L_ref:.15f} mm ({ref_label}); wall: median of {args.repeats}, "
             "one run at a time", "",
             "| method | steps or RHS evaluations | wall s | abs(L(100) − L_ref(100)) mm |",
             "|---|---|---|---|"]
    for label, (cost, walls, L) in rows.items():
        lines.append(f"| {label} | {cost} | {statistics.median(walls):.4f} | {abs(L - L_ref):.2e} |")
    table = "\n".join(block("bdf", lines)) + "\n"
    print("\n" + table)
    report = ROOT / "results" / "bdf-compare.md"
    report.parent.mkdir(exist_ok=True)
    report.write_text("# scipy BDF on a NumPy port against tissuegrowth\n\n"
                      "Computed by `scripts/bdf_compare.py` (`make bdf-compare`).\n\n" + table)
    print(f"wrote {report}")
    port = abs(rows["scipy BDF (NumPy port, whole), rtol 1e-10, atol 1e-13"][2] - L_ref)
    ours = abs(rows["tissuegrowth kt-hj imex-ssp2, safety 0.8, time_tolerance 0.0003, whole"][2] - L_ref)
    assert port < 1e-8, f"the NumPy port is {port:.1e} mm off: it no longer solves the binary's scheme"
    assert ours < 1e-6, f"time_tolerance 3e-4 is {ours:.1e} mm off, not within 1e-6"


if __name__ == "__main__":
    main()
