"""`scripts/movies.py` (make movies): one GIF per run asked for, a frame per output the
run has: a trench, a pore that closes before the end (its outputs stop there) and a
`curve` run whose front pinches into two voids."""
import sys
from pathlib import Path

import numpy as np
from PIL import Image

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import movies  # noqa: E402
import stored  # noqa: E402  (tests/python/stored.py)

KT = """\
name: tiny
geometry:
  - {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}
  - {shape: circle, radius: 0.1}      # closes near day 3, before the end
physics: {diffusivity: 0.005, depletion_rate: 0}
numerics: {scheme: kt, cells: 32}
time: {end: 5, output_interval: 0.5}
"""

# The hourglass of experiments/outlines/non-star.yaml, coarse, to past its pinch.
CURVE = """\
name: tiny-hourglass
geometry: {shape: outline, points: [[0, 0], [1, 0], [1, 0.4], [1.4, 0.4], [1.4, 0], [2.4, 0], [2.4, 1], [1.4, 1], [1.4, 0.6], [1, 0.6], [1, 1], [0, 1]]}
physics: {diffusivity: 0.001, depletion_rate: 0}
numerics: {scheme: curve, cells: 256}
time: {end: 10, output_interval: 1}
"""


def outputs(path):
    """Per run id: the outputs with an interface, its shape, and its most voids."""
    runs = {rid: stored.run(path, rid) for rid in stored.ids(path)}
    return {rid: (int(np.isfinite(g["x"].values).any(axis=1).sum()), g.attrs["shape"],
                  int(g["component"].values.max()) + 1 if "component" in g else 1)
            for rid, g in runs.items()}


def test_a_gif_per_run_with_a_frame_per_output(tool, tmp_path):
    out = tmp_path / "movies"
    runs = {}
    for name, text in [("tiny", KT), ("tiny-hourglass", CURVE)]:
        (tmp_path / f"{name}.yaml").write_text(text)
        tool("run", f"{name}.yaml", "-o", f"{name}.h5", "-q")
        movies.main([str(tmp_path / f"{name}.h5"), "--out", str(out)])
        runs.update({rid: (name, *v) for rid, v in outputs(tmp_path / f"{name}.h5").items()})
    gifs = sorted(out.glob("*.gif"))
    assert len(gifs) == len(runs) == 3, gifs
    for rid, (name, frames, shape, voids) in runs.items():
        (gif,) = [g for g in gifs if g.stem.endswith(rid)]
        assert gif.name.startswith(name) and shape in gif.name
        with Image.open(gif) as im:
            assert im.n_frames == frames, (shape, im.n_frames, frames)
        if shape == "circle":
            assert frames < 11  # closed before day 5: fewer frames than the manifest's outputs
        else:
            assert frames == 11
        if shape == "outline":
            assert voids == 2  # the pinch: two voids drawn, each on its own


def test_runs_are_selected_by_id_or_by_value(tool, tmp_path):
    (tmp_path / "tiny.yaml").write_text(KT)
    tool("run", "tiny.yaml", "-o", "tiny.h5", "-q")
    ids = {shape: rid for rid, (_, shape, _) in outputs(tmp_path / "tiny.h5").items()}
    table = movies.summary(tmp_path / "tiny.h5")
    assert movies.select(table, where={"shape": "circle"}) == [ids["circle"]]
    assert movies.select(table, where={"diffusivity": 0.005}) == sorted(ids.values(), key=list(table.run.values).index)
    assert movies.select(table, ids=[ids["cosine"]]) == [ids["cosine"]]
