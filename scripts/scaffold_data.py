"""The fit's measurements from the traced scaffold pores (experiments/data/scaffold-pores/).

Each pore `<id>` has its outline as the fibres bound it (`PORE_<id>.dat`, day 0) and the
void still open on its imaging day (`VOID_<id>.dat`, the day is in the id), in
micrometres, image coordinates. The fit compares runs with the tissue area produced,
A_T = area(PORE) − area(VOID), and with the void's traced points, both in mm in the
frame the tool runs the outline in (its own coordinates, scaled like the manifest's
`scale: 0.001`). Writes `areas.csv` and `interface.csv` beside the outlines:

    python scripts/scaffold_data.py [DIR]

Tracing leaves a repeated closing point and either orientation; both are accepted. A
file that is not `x y` numbers per line, or an outline of fewer than 3 distinct points, is
refused with its file and line.
"""

import re
import sys
from pathlib import Path

import numpy as np

DIR = Path(__file__).resolve().parent.parent / "experiments" / "data" / "scaffold-pores"
MM_PER_UM = 1e-3
ID = re.compile(r"^CRS500DAY(\d+)IMAGE\d+PORE\d+$")
HEADER = """# Measurements of the {n} traced scaffold pores of this directory (README.md: VandenHeuvel
# et al. 2023, MIT licence), made by scripts/scaffold_data.py from PORE_<id>.dat and
# VOID_<id>.dat: {what}
"""


def outline(path: Path) -> np.ndarray:
    """Points of a traced outline in mm, without a repeated closing point."""
    points = []
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        try:
            x, y = (float(v) for v in line.replace(",", " ").split())
        except ValueError:
            sys.exit(f"{path}:{number}: expected two numbers `x y`, got {line.strip()!r}")
        points.append((x * MM_PER_UM, y * MM_PER_UM))
    p = np.array(points)
    if len(p) > 1 and np.array_equal(p[0], p[-1]):
        p = p[:-1]
    if len(np.unique(p, axis=0)) < 3:
        sys.exit(f"{path}: an outline needs at least 3 distinct points, got {len(p)}")
    return p


def area(p: np.ndarray) -> float:
    """Enclosed area (shoelace), whichever way round the points run."""
    x, y = p[:, 0], p[:, 1]
    return abs(0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def main(directory: Path) -> None:
    areas, interface = [], []
    pores = sorted(directory.glob("PORE_*.dat"))
    if not pores:
        sys.exit(f"{directory}: no PORE_<id>.dat files")
    for pore_file in pores:
        label = pore_file.stem.removeprefix("PORE_")
        match = ID.match(label)
        if not match:
            sys.exit(f"{pore_file}: the id {label!r} does not say its day (CRS500DAY<d>IMAGE<i>PORE<k>)")
        day = int(match.group(1))
        void_file = directory / f"VOID_{label}.dat"
        if not void_file.exists():
            sys.exit(f"{pore_file}: no {void_file.name} beside it")
        pore, void = outline(pore_file), outline(void_file)
        areas.append(
            f"{label},{day},{area(pore) - area(void):.9f},{area(pore):.9f},{area(void):.9f}"
        )
        interface += [f"{label},{day},{x:.6f},{y:.6f}" for x, y in void]
    n = len(pores)
    (directory / "areas.csv").write_text(
        HEADER.format(n=n, what="A_T = area(PORE) - area(VOID) on the imaging day (mm^2)")
        + "shape,day,area_mm2,pore_area_mm2,void_area_mm2\n"
        + "\n".join(areas)
        + "\n"
    )
    (directory / "interface.csv").write_text(
        HEADER.format(n=n, what="the VOID outline's points on the imaging day (mm, image frame)")
        + "shape,day,x_mm,y_mm\n"
        + "\n".join(interface)
        + "\n"
    )
    print(f"{directory}: areas.csv ({n} pores), interface.csv ({len(interface)} points)")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else DIR)
