"""Sharding: a manifest run whole and as 1, 2, 3 and 7 shards, merged, holds the same
runs with identical data; merge refuses overlapping, missing and foreign shards and never
modifies its inputs; `slurm` writes a job array and a dependent merge job."""
import re

import h5py
import numpy as np

import stored  # tests/python/stored.py

MANIFEST = """\
name: sharded
geometry:
  - {shape: circle, radius: 1.0}
  - {shape: square, perimeter: 9}
  - {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: [0.0001, 0.005, 0.05]
  depletion_rate: 0.1
numerics: {scheme: kt, cells: 64}
time: {end: 5, output_interval: 1}
"""

# Timing attributes differ between any two computations of the same run.
TIMING = {"wall_seconds"}


def value(ds):
    return ds.asstr()[()].tolist() if ds.dtype.kind == "O" else ds[()].tobytes()


def contents(path):
    """Everything in a file but its timings and creation time, as comparable values."""
    out = {}
    with h5py.File(path, "r") as f:
        out["root"] = {k: v for k, v in f.attrs.items() if k not in {"created", "git_commit"}}
    for rid in stored.ids(path):
        data, attrs = stored.datasets(path, rid)
        out[rid] = {k: v for k, v in attrs.items() if k not in TIMING}
        out[rid].update(data)
    with h5py.File(path, "r") as f:
        for name in ["id", "diffusivity", "cells", "outcome", "max_cell_error"]:
            out[name] = value(f[name])
    return out


def same(a, b):
    try:
        return np.array_equal(a, b, equal_nan=True)
    except TypeError:  # strings: NaN does not arise
        return np.array_equal(a, b)


def test_whole_equals_merged_shards_for_1_2_3_and_7(tool, tmp_path):
    (tmp_path / "m.yaml").write_text(MANIFEST)
    tool("run", "m.yaml", "-o", "whole.h5")
    whole = contents(tmp_path / "whole.h5")
    for n in [1, 2, 3, 7]:
        shards = []
        for i in range(1, n + 1):
            out = tool("run", "m.yaml", "--shard", f"{i}/{n}", "-j", "1", "--quiet").stdout
            path = tmp_path / "results" / f"sharded.shard-{i}-of-{n}.h5"
            assert path.exists(), out
            shards.append(path)
        before = [p.read_bytes() for p in shards]
        tool("merge", *shards, "-o", f"merged-{n}.h5")
        assert [p.read_bytes() for p in shards] == before, "merge never modifies its inputs"
        merged = contents(tmp_path / f"merged-{n}.h5")
        assert merged.keys() == whole.keys()
        for key in whole:
            if key == "root":
                assert merged[key].keys() == whole[key].keys()
                for a in whole[key]:
                    assert same(merged[key][a], whole[key][a]), (n, a)
            elif isinstance(whole[key], (bytes, list)):
                assert merged[key] == whole[key], (n, key)
            else:
                assert merged[key].keys() == whole[key].keys(), (n, key)
                for a, v in whole[key].items():
                    assert same(merged[key][a], v), (n, key, a)
        assert tool("check", f"merged-{n}.h5").returncode == 0


def test_merge_refuses_bad_sets_of_shards(tool, tmp_path):
    (tmp_path / "m.yaml").write_text(MANIFEST)
    for i in (1, 2, 3):
        tool("run", "m.yaml", "--shard", f"{i}/3", "--quiet")
    s = [tmp_path / "results" / f"sharded.shard-{i}-of-3.h5" for i in (1, 2, 3)]
    missing = tool("merge", s[0], s[1], "-o", "m.h5", check=False)
    assert missing.returncode == 2 and "missing from the shards" in missing.stderr
    for rid in stored.ids(s[2]):
        assert rid in missing.stderr, "the message lists what is missing"
    overlap = tool("merge", s[0], s[1], s[2], s[0], "-o", "m.h5", check=False)
    assert overlap.returncode == 2 and "overlap" in overlap.stderr
    (tmp_path / "other.yaml").write_text(MANIFEST.replace("end: 5", "end: 4"))
    tool("run", "other.yaml", "--shard", "1/3", "-o", "other.h5", "--quiet")
    foreign = tool("merge", s[0], s[1], tmp_path / "other.h5", "-o", "m.h5", check=False)
    assert foreign.returncode == 2 and "different manifests" in foreign.stderr
    assert not (tmp_path / "m.h5").exists()


def test_slurm_writes_an_array_and_a_dependent_merge(tool, tmp_path):
    (tmp_path / "m.yaml").write_text(MANIFEST)
    out = tool("slurm", "m.yaml", "--shards", "4", "--time", "00:10:00", "--mem", "1G", "--partition", "debug").stdout
    assert "sbatch --parsable" in out and "--dependency=afterok:" in out
    d = tmp_path / "results" / "sharded.slurm"
    array = (d / "array.sbatch").read_text()
    assert "#SBATCH --array=1-4" in array
    assert "#SBATCH --partition=debug" in array and "#SBATCH --time=00:10:00" in array
    assert re.search(r'--shard "\$\{SLURM_ARRAY_TASK_ID\}/4"', array)
    assert '-j "${SLURM_CPUS_PER_TASK:-1}"' in array
    merge = (d / "merge.sbatch").read_text()
    assert "merge shard-1-of-4.h5 shard-2-of-4.h5 shard-3-of-4.h5 shard-4-of-4.h5" in merge
