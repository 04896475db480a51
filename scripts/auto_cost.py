"""What `scheme: auto` costs against the fixed choices of the paper manifests (make
auto-cost). Reads results/auto-cost/fixed-<name>.h5 (the manifests of experiments/ as
they are) and auto-<name>.h5 (experiments/auto/, tolerance 1e-3 mm), both run one run
at a time, and writes results/auto-cost.md: per manifest the summed wall time of each,
whether auto met its tolerance in every run (its own estimate), and how far the fixed
choice's interface is from auto's (mean |r_fixed - r_auto| over the interface, largest
over the outputs and runs: about the fixed choice's error wherever auto's is smaller)."""
from pathlib import Path

import h5py
import numpy as np

from tgplot import RESULTS

MANIFESTS = ["circle-validation", "cosine-trench", "polygon-pores", "cosine-length-sweep"]
DIR = RESULTS / "auto-cost"


def runs(path):
    """(shape, D, A) -> (attrs, time, s, r) for every run of a file."""
    out = {}
    with h5py.File(path, "r") as f:
        for g in f["runs"].values():
            a = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in g.attrs.items()}
            key = (a["shape"], float(a["diffusivity"]), float(a["depletion_rate"]))
            out[key] = (a, g["time"][()], g["s"][()], g["r"][()])
    return out


def distance(fixed, auto):
    (_, tf, sf, rf), (_, ta, sa, ra) = fixed, auto
    period = len(sa) * (sa[1] - sa[0])
    worst = 0.0
    for i, t in enumerate(tf):
        j = np.flatnonzero(np.isclose(ta, t, rtol=1e-9, atol=1e-12))
        if len(j) == 0:
            continue
        ref = np.interp(sf, np.concatenate([sa - period, sa, sa + period]), np.tile(ra[j[0]], 3))
        worst = max(worst, float(np.mean(np.abs(rf[i] - ref))))
    return worst


def main():
    lines = ["# `scheme: auto` against the fixed choices", "",
             "Computed by `scripts/auto_cost.py` (`make auto-cost`), every run one at a time on one core.", "",
             "| manifest | runs | fixed: method, wall (s) | auto: wall (s) | auto / fixed | auto met 1e-3 mm | fixed vs auto, largest (mm) |",
             "|---|---|---|---|---|---|---|"]
    total_fixed = total_auto = 0.0
    all_met = True
    for name in MANIFESTS:
        fixed, auto = runs(DIR / f"fixed-{name}.h5"), runs(DIR / f"auto-{name}.h5")
        wf = sum(v[0]["wall_seconds"] for v in fixed.values())
        wa = sum(v[0]["wall_seconds"] for v in auto.values())
        met = all(int(v[0]["auto_met"]) == 1 for v in auto.values())
        gap = max(distance(fixed[k], auto[k]) for k in fixed)
        a0 = next(iter(fixed.values()))[0]
        method = f"{a0['scheme']}/{a0['integrator']} {a0['cells']} cells"
        lines.append(f"| {name} | {len(fixed)} | {method}, {wf:.2f} | {wa:.2f} | {wa / wf:.2f} | "
                     f"{'yes' if met else 'NO'} | {gap:.1e} |")
        total_fixed += wf
        total_auto += wa
        all_met &= met
    lines.append(f"| **all** | | {total_fixed:.2f} | {total_auto:.2f} | {total_auto / total_fixed:.2f} | "
                 f"{'yes' if all_met else 'NO'} | |")
    out = Path(RESULTS) / "auto-cost.md"
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
