"""What the length sweep needs of `scheme: auto` (make length-grids): at four of its D,
the largest interface error (over the cells and the daily outputs) of what `auto`
solves on each grid of its ladder (experiments/auto/length-sweep-grids.yaml), of what
`auto` returns (experiments/auto/cosine-length-sweep.yaml) and of the sweep's fixed
choice (experiments/cosine-length-sweep.yaml), against 16896 cells at an eighth of the
step limit (length-sweep-truth.yaml), whose own error is its distance from 8448 cells.
Writes results/length-grids.md; exits non-zero when the reference's own error is above
a fifth of the tolerance (the table would then say little) or `auto`'s estimate is
below its true error."""
import sys

import numpy as np

import tgplot
from tgplot import RESULTS, block

DIR = RESULTS / "length-grids"
TOLERANCE = 1e-3
GRIDS = [264, 528, 1056, 2112, 4224]
REFERENCE, CHECK = 16896, 8448
# How far from a kink a cell must be to count as away from it (mm): four cells of 528.
MARGIN = 0.05
# Days at which the kinks' path is tabled.
PATH_DAYS = [10, 14, 20, 30, 50, 60]


def by_d_and_cells(name):
    return {(float(ds.attrs["diffusivity"]), int(ds.attrs["cells"])): ds
            for _, ds in tgplot.runs(DIR / f"{name}.h5")}


def errors(coarse, fine):
    """[`tgplot.block_errors`] of two runs' `r` at the same outputs."""
    assert np.array_equal(coarse.time.values, fine.time.values)
    return tgplot.block_errors(coarse.r.values, fine.r.values)


def largest(coarse, diff):
    """The largest of `diff` (per output and cell of `coarse`) and where: (error, day, s)."""
    t, i = np.unravel_index(np.argmax(diff), diff.shape)
    return float(diff[t, i]), float(coarse.time[t]), float(coarse.s[i])


def worst(run, ref):
    """The largest error of `run` against `ref`."""
    return largest(run, errors(run, ref))[0]


def kinks(ref, day):
    """Where the reference is most concave at `day`: its local minima of kappa below half
    the most negative value (the concave kinks, or at large D the troughs)."""
    kappa = ref.kappa.sel(time=day).values
    low = (kappa < 0.5 * kappa.min()) & (kappa <= np.roll(kappa, 1)) & (kappa <= np.roll(kappa, -1))
    return ref.s.values[low] if kappa.min() < 0 else np.array([])


def from_kink(ref, day, s):
    """Distance along s (periodic) from each `s` to the nearest of [`kinks`] at `day`."""
    sr = ref.s.values
    period = len(sr) * (sr[1] - sr[0])
    d = np.abs(np.subtract.outer(np.atleast_1d(s), kinks(ref, day)))
    return np.min(np.minimum(d, period - d), axis=1, initial=np.inf)


def away_from_kinks(coarse, diff, ref, margin):
    """The largest of `diff` over the cells farther than `margin` from every kink of `ref`."""
    s = coarse.s.values
    return max(float(diff[t][from_kink(ref, day, s) > margin].max(initial=0.0))
               for t, day in enumerate(coarse.time.values))


def main():
    truth, grids = by_d_and_cells("truth"), by_d_and_cells("grids")
    fixed, auto = by_d_and_cells("fixed"), by_d_and_cells("auto")
    ds_values = sorted({d for d, _ in grids})
    failures = []
    rows, where = [], []
    for d in ds_values:
        ref = truth[(d, REFERENCE)]
        own = worst(truth[(d, CHECK)], ref)
        if own > TOLERANCE / 5:
            failures.append(f"D = {d:g}: the reference's own error {own:.1e} mm is above a fifth of the tolerance")
        diffs = {n: errors(grids[(d, n)], ref) for n in GRIDS}
        errs = [largest(grids[(d, n)], diffs[n]) for n in GRIDS]
        orders = [np.log2(a[0] / b[0]) for a, b in zip(errs, errs[1:])]
        (_, a), = [(n, ds) for (dd, n), ds in auto.items() if dd == d]
        true = worst(a, ref)
        estimate = float(a.attrs["auto_error_estimate"])
        if true > estimate:
            failures.append(f"D = {d:g}: auto's estimate {estimate:.2e} is below its true error {true:.2e}")
        (_, f), = [(n, ds) for (dd, n), ds in fixed.items() if dd == d]
        rows.append(f"| {d:.2g} | " + " | ".join(f"{e[0]:.1e}" for e in errs)
                    + f" | {' '.join(f'{o:.2f}' for o in orders)}"
                    + f" | {int(a.attrs['cells'])} (estimate {estimate:.1e}, true {true:.1e})"
                    + f" | {worst(f, ref):.1e} | {own:.1e} |")
        steps = " | ".join(str(int(grids[(d, n)].attrs["steps"])) for n in GRIDS)
        at = "; ".join(f"{n}: day {e[1]:.0f}, {from_kink(ref, e[1], e[2])[0]:.3f} mm"
                       for n, e in zip(GRIDS, errs))
        away = " | ".join(f"{away_from_kinks(grids[(d, n)], diffs[n], ref, MARGIN):.1e}"
                           for n in (528, 1056))
        where.append(f"| {d:.2g} | {steps} | {at} | {away} |")
    path = []
    for d in ds_values:
        ref = truth[(d, REFERENCE)]
        cells = []
        for day in PATH_DAYS:
            at = kinks(ref, day)
            # The troughs of 2 + 0.5 cos 3x are at x = pi/3 + 2 pi k/3.
            off = np.abs(at % (2 * np.pi / 3) - np.pi / 3)
            snap = ref.sel(time=day)
            cells.append(f"{off.max(initial=0):.2f} mm, κ {float(snap.kappa.min()):.0f} /mm, "
                         f"ρ {float(snap.rho.max()):.3f} to {float(snap.rho.min()):.3f}")
        path.append(f"| {d:.2g} | " + " | ".join(cells) + " |")
    lines = [
        "# What the length sweep needs (make length-grids)", "",
        *block("errors", [
            f"| D (mm²/d) | {' | '.join(f'{n} cells' for n in GRIDS)} | observed orders "
            f"| auto returns | fixed choice (slope front, 256) | reference's own error |",
            "|---|" + "---|" * len(GRIDS) + "---|---|---|---|",
            *rows]),
        "",
        *block("where", [
            "| D (mm²/d) | " + " | ".join(f"steps, {n}" for n in GRIDS)
            + " | largest error at (cells: day, distance from the nearest concave kink) "
            + f"| largest farther than {MARGIN} mm from every kink, 528 cells | 1056 |",
            "|---|" + "---|" * len(GRIDS) + "---|---|---|",
            *where]),
        "",
        *block("path", [
            "| D (mm²/d): kink from its trough, least κ, ρ most to least | "
            + " | ".join(f"day {t}" for t in PATH_DAYS) + " |",
            "|---|" + "---|" * len(PATH_DAYS),
            *path]),
    ]
    out = RESULTS / "length-grids.md"
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out}")
    for f in failures:
        print(f"FAILED: {f}", file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
