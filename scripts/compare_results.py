"""Compare two result files bitwise: every dataset and every attribute, floats by their
bits, except what differs on every run (wall times, creation time, commit and version).
Run files and fit files alike.

    python scripts/compare_results.py A.h5 B.h5      # exit 1 and list what differs

A refactor that must keep the files' contract (ids, stored numbers) shows it with this;
tests/python/test_resume.py uses it on the committed fixture."""
import sys

import h5py
import numpy as np

# A fit's `estimate_seconds` and `uncertainty_seconds` are wall times too.
VOLATILE = {"wall_seconds", "created", "git_commit", "tool_version", "estimate_seconds",
            "uncertainty_seconds"}
# Dimension scales hold object references, equal whenever the layout is.
REFERENCES = {"DIMENSION_LIST", "REFERENCE_LIST"}
# `scheme: auto`'s ladder, "cells:integrator:outcome:seconds:error" per solve, carries
# each solve's wall seconds in its fourth field.
LADDER = "auto_ladder"


def without_wall_times(ladder):
    """The ladder's entries with the seconds of each solve left out."""
    def entry(text):
        return " ".join(
            ":".join(p.split(":")[:3] + p.split(":")[4:]) for p in text.split()
        )
    texts = np.asarray(ladder).ravel()
    return np.array([entry(x.decode() if isinstance(x, bytes) else x) for x in texts])


def same(x, y) -> bool:
    x, y = np.asarray(x), np.asarray(y)
    if x.shape != y.shape or x.dtype != y.dtype:
        return False
    return x.tobytes() == y.tobytes() if x.dtype.kind == "f" else bool(np.array_equal(x, y))


def differences(a_path, b_path) -> list[str]:
    """What differs between the two files, as readable lines (empty: bitwise equal)."""
    out = []
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:

        def attrs(name, x, y):
            keys = (set(x.attrs) | set(y.attrs)) - VOLATILE - REFERENCES
            for k in sorted(keys):
                if k not in x.attrs or k not in y.attrs:
                    out.append(f"{name or '/'}: attribute {k} only in one file")
                elif k == LADDER:
                    if not same(without_wall_times(x.attrs[k]), without_wall_times(y.attrs[k])):
                        out.append(f"{name or '/'}: attribute {k} differs")
                elif not same(x.attrs[k], y.attrs[k]):
                    out.append(f"{name or '/'}: attribute {k} differs")

        def visit(name, x):
            if name not in b:
                out.append(f"{name}: only in {a_path}")
                return
            y = b[name]
            attrs(name, x, y)
            leaf = name.split("/")[-1]
            if isinstance(x, h5py.Dataset) and leaf not in VOLATILE:
                u, v = x[()], y[()]
                if leaf == LADDER:
                    u, v = without_wall_times(u), without_wall_times(v)
                if not same(u, v):
                    out.append(f"{name}: data differ")

        attrs("", a, b)
        a.visititems(visit)
        b.visit(lambda name: out.append(f"{name}: only in {b_path}") if name not in a else None)
    return out


if __name__ == "__main__":
    found = differences(sys.argv[1], sys.argv[2])
    print("\n".join(found) or f"{sys.argv[1]} and {sys.argv[2]}: bitwise equal (wall times, dates and versions aside)")
    sys.exit(1 if found else 0)
