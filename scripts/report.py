"""Reproduction report: what the paper states against what this project's files say.
Every number is computed here from results/*.h5 (make sweep); writes results/report.md."""
from pathlib import Path

import numpy as np
import xarray as xr

import fig_error_map
import fig_length
from fit_real import interval_text
from tgplot import RESULTS, run, summary

V0 = 0.016


def closed_form_agreement():
    table = summary("circle-validation")
    worst = 0.0
    for rid in table.run.values:
        ds = run("circle-validation", rid)
        a, r0 = ds.attrs["depletion_rate"], ds.attrs["radius"]
        if ds.attrs["outcome"] == "pore_closed":
            ds = ds.isel(time=slice(0, -1))  # the last state is the closure event itself (R → 0)
        t = ds.time.values
        decayed = t if a == 0 else (1 - np.exp(-a * t)) / a
        radius = r0 * np.sqrt(1 - 2 * V0 / r0 * decayed)
        worst = max(worst, float(np.max(np.abs(np.hypot(ds.x, ds.y) / radius[:, None] - 1))))
    return worst, table.sizes["run"]


def final_lengths():
    table = summary("cosine-trench").sortby("diffusivity")
    return {float(d): float(run("cosine-trench", rid).L[-1]) for rid, d in zip(table.run.values, table.diffusivity.values)}


def worst_cell_errors():
    """Over the paper manifests' files (experiments/*.yaml) and the nightly ones; not the
    accuracy and stability files, whose runs are pushed past their limits on purpose."""
    experiments = Path(__file__).resolve().parents[1] / "experiments"
    names = [m.stem for m in experiments.glob("*.yaml")]
    paths = [RESULTS / f"{n}.h5" for n in names] + sorted((RESULTS / "nightly").glob("*.h5"))
    worst = {}
    for path in (p for p in paths if p.exists()):
        table = xr.open_dataset(path, engine="h5netcdf")
        for scheme in np.unique(table.scheme.values):
            err = float(table.max_cell_error.where(table.scheme == scheme).max())
            worst[scheme] = max(worst.get(scheme, 0.0), err)
    return worst


def production_rate():
    table = summary("bioscaffold-pores")
    rid = next(r for r, s in zip(table.run.values, table["shape"].values) if s == "circle")
    ds = run("bioscaffold-pores", rid)
    return ds.attrs["kf0"] * float(ds.N[0]), ds.attrs["radius"]


def error_map():
    fit = xr.open_dataset(RESULTS / "bioscaffold-error-map.h5", group="fit", engine="h5netcdf")
    made_at = fig_error_map.truth(fit.attrs["areas_csv"])
    return fit.attrs, made_at, fit.sizes


def timestep_spread():
    """A_T(21 d) of each cornered pore over the forced steps and grids of the manifest."""
    table = summary("concave-only-timestep")
    out = {}
    for rid, shape in zip(table.run.values, table["shape"].values):
        ds = run("concave-only-timestep", rid)
        out.setdefault(str(shape), []).append((float(ds.tissue_area[-1]), ds.attrs["forced_dt"], int(ds.attrs["cells"])))
    return out


REAL_FIT = RESULTS / "scaffold-pores-fit.h5"


def real_fit():
    """`make fit-real`'s estimates with their intervals and the held-out coverage, as lines
    of markdown (a line saying how to make them when its file is not there)."""
    if not REAL_FIT.exists():
        return ["", "## The model fitted to real scaffold pores", "",
                f"Not run yet: `make fit-real` writes {REAL_FIT.relative_to(RESULTS.parent)}."]
    fit = xr.open_dataset(REAL_FIT, group="fit", engine="h5netcdf")
    a = fit.attrs

    pred = xr.open_dataset(REAL_FIT, group="fit/prediction", engine="h5netcdf")
    under = float((pred.measured - pred.predicted).mean())
    lines = ["", "## The model fitted to real scaffold pores", "",
             f"`make fit-real`: {a['n_area']} pores fitted on their imaging day ({a['n_distance']} traced void "
             f"points), {pred.attrs['n_held_out']} held out (day {pred.attrs['hold_out_day']:g}); "
             f"{a['objective']}, 95 % profile-likelihood intervals. Computed from {REAL_FIT.name}.", "",
             "| quantity | value |", "|---|---|"]
    lines += [f"| {name} | {interval_text(REAL_FIT, name)} |" for name in a["free_parameters"].split()]
    lines += [
        f"| noise levels (maximum likelihood) | σ_A = {a['estimate_sigma_area']:.3g} mm², "
        f"σ_x = {a['estimate_sigma_distance'] * 1e3:.3g} µm |",
        f"| held-out day-{pred.attrs['hold_out_day']:g} areas inside their 95 % prediction intervals | "
        f"{pred.attrs['n_inside']} of {pred.attrs['n_held_out']} |",
        f"| held-out mean (measured − predicted) A_T | {under:+.3f} mm² |",
        f"| runs (asked / made / from the cache); seconds (estimate, uncertainty) | "
        f"{a['runs_asked']} / {a['runs_computed']} / {a['cache_hits']}; "
        f"{a['estimate_seconds']:.1f}, {a['uncertainty_seconds']:.1f} |",
    ]
    return lines


def main():
    cf, n_circle = closed_form_agreement()
    lengths = final_lengths()
    _, _, _, best, _, smooth_from = fig_length.analyse()
    rate, r0 = production_rate()
    cells = worst_cell_errors()
    fit, made_at, grid = error_map()
    spread = timestep_spread()
    made = f"made at A = {made_at[0]:g}, D = {made_at[1]:g}" if made_at else "measured"
    spread_text = "; ".join(
        f"{shape}: {min(v)[0]:.3f} ({min(v)[2]} cells, dt {min(v)[1]:g} d) to {max(v)[0]:.3f} mm² ({max(v)[2]} cells, dt {max(v)[1]:g} d)"
        for shape, v in sorted(spread.items()))
    rows = [
        ("Circular pore follows R(t) = R0 √(1 − 2(v0/R0)(1 − e^{−At})/A) (fig2)", "indistinguishable",
         f"largest relative error {cf:.1e} over {n_circle} runs (D = 1e-4…1, A = 0, 0.1)", "—"),
        ("L(t) tends to 2π = 6.2832 mm (figLength)", "yes",
         ", ".join(f"L(50 d) = {v:.4f} at D = {d:g}" for d, v in lengths.items()), "fig_length.png, fig_cosine.png"),
        ("D minimising ∫ L dt (figLength inset)", "≈ 0.0075 mm²/day",
         f"{best:.2g} mm²/day (31 log-spaced values, 1e-5…10; neighbours 0.0050, 0.0079)", "fig_length.png"),
        ("D above which L(t) no longer oscillates (figLength, figCosine)", "≈ 0.015 mm²/day",
         f"{smooth_from:.2g} mm²/day (criterion: dL/dt never > 1e-6 of L's range)", "fig_length.png"),
        ("Initial tissue production rate, circular bioscaffold pore (Sect. 3.2)", "≈ 0.051 mm²/day",
         f"kf0·N(0) = {rate:.4f} mm²/day for R0 = {r0} mm, v0 = {V0} mm/day", "fig_bioscaffolds.png"),
        ("Error map ε = α ε_PTA + ε_κ over (A, D) is minimal at (appx errorcalc, fig3)",
         "A ≈ 0.1/day, D ≈ e^−9.2 ≈ 1e-4 mm²/day (on the measured data, α ≈ 549.6)",
         f"on the shipped synthetic data ({made}, noise in their header): A = {fit['best_depletion_rate']:g}/day, "
         f"D = {fit['best_diffusivity']:.3g} mm²/day (ln D = {np.log(fit['best_diffusivity']):.2f}) "
         f"on a {grid['depletion_rate']} × {grid['diffusivity']} grid; α = {fit['alpha']:.1f} mm⁻³ by the paper's rule; "
         f"ε_PTA alone: A = {fit['best_pta_depletion_rate']:g}, D = {fit['best_pta_diffusivity']:.3g}; "
         f"ε_κ alone: A = {fit['best_kappa_depletion_rate']:g}, D = {fit['best_kappa_diffusivity']:.3g}",
         "fig_error_map.png"),
        ("Concave-only law on straight-sided pores: A_T(21 d) at A = 0.1, D = 1e-4 over time steps 0.1…0.001 day and 128…512 cells",
         "not discussed", f"{spread_text}: not converged; the figures use one fixed choice (IMEX-SSP2, 256 cells, safety 0.4)",
         "fig_bioscaffolds.png, fig_bioscaffolds2.png"),
        ("Worst cell-number error over all runs (the sweep's and the nightly files)", "3 % (finite differences, triangle, D = 0.005)",
         ", ".join(f"{s}: {e:.1e}" for s, e in sorted(cells.items())), "check"),
    ]
    lines = ["# Reproduction of Alias & Buenzli (2017), Section 3", "",
             "Computed by `scripts/report.py` from the files in `results/`; nothing here is typed in.", "",
             "| claim | paper | this project | figure |", "|---|---|---|---|"]
    lines += [f"| {c} | {p} | {m} | {f} |" for c, p, m, f in rows]
    lines += real_fit()
    out = Path(RESULTS) / "report.md"
    out.write_text("\n".join(lines) + "\n")
    print(out.read_text())
    print(f"wrote {out}")
    failed = check(cf, best, smooth_from, rate, fit, made_at, cells, spread)
    if failed:
        raise SystemExit("report: a stated result no longer holds:\n  " + "\n  ".join(failed))


def check(cf, best, smooth_from, rate, fit, made_at, cells, spread):
    """What docs/validation.md states of this report, each within a stated margin (measured on
    2026-12-13: 2.4e-7, 0.0063, 0.016, 0.0503, the truth, 1.1e-12 and 3.0e-2, 0.26-0.56)."""
    failed = []
    if not cf <= 1e-6:
        failed.append(f"closed form: largest relative error {cf:.1e} > 1e-6")
    if not 0.0050 <= best <= 0.0079:
        failed.append(f"D minimising the integral of L: {best:.2g}, outside its grid neighbours 0.0050-0.0079")
    if not 0.010 <= smooth_from <= 0.025:
        failed.append(f"L stops oscillating from D = {smooth_from:.2g}, outside 0.010-0.025 (paper 0.015)")
    if not abs(rate - 0.0503) <= 0.02 * 0.0503:
        failed.append(f"initial production rate {rate:.4f}, more than 2 % from 0.0503")
    if made_at:
        for part in ["", "pta_", "kappa_"]:
            got = (fit[f"best_{part}depletion_rate"], fit[f"best_{part}diffusivity"])
            if not np.allclose(got, made_at, rtol=1e-9):
                failed.append(f"fit ({part or 'both'}) found {got}, the data were made at {made_at}")
    if not cells.get("kt", 1.0) <= 1e-11:
        failed.append(f"kt's worst cell-number error {cells.get('kt')} > 1e-11")
    # fd runs only in the nightly files (make nightly).
    if "fd" in cells and not cells["fd"] >= 1e-2:
        failed.append(f"fd's worst cell-number error {cells.get('fd')} below 1 % (the paper's finding is 3 %)")
    square = spread.get("square")
    if square is None or max(square)[0] < 1.5 * min(square)[0]:
        failed.append("the concave-only law's A_T on the square no longer spreads by 1.5x with the step")
    return failed


if __name__ == "__main__":
    main()
