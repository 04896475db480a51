"""Copy the tables a make target computed into the docs, so that no measured number in
the docs is typed in by hand.

A script of a make target marks the tables it writes into results/<name>.md:

    <!-- block: orders -->
    | scene | ... |
    <!-- /block -->

and a doc names the block where the table belongs:

    <!-- results/accuracy.md#orders -->
    (replaced by the block, with a line saying which target wrote it and when)
    <!-- /results -->

    python scripts/splice_results.py results/accuracy.md     # run by `make charts`
    python scripts/splice_results.py --check                 # every slot names a block a script writes
"""
import re
import sys
from datetime import datetime, timezone
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BLOCK = re.compile(r"<!-- block: (\S+) -->\n(.*?)<!-- /block -->\n", re.S)
SLOT = re.compile(r"(<!-- results/(\S+?)#(\S+) -->\n)(.*?)(<!-- /results -->)", re.S)
# Which target and script write each results file.
MADE_BY = {
    "accuracy.md": ("make charts", "scripts/charts.py"),
    "auto-cost.md": ("make auto-cost", "scripts/auto_cost.py"),
    "bdf-compare.md": ("make bdf-compare", "scripts/bdf_compare.py"),
    "bench.md": ("make bench", "scripts/bench_table.py"),
    "fit-real.md": ("make fit-real", "scripts/fit_real.py"),
    "fit-real-coverage.md": ("make fit-real-coverage", "tests/fit_real_coverage.rs"),
    "length-grids.md": ("make length-grids", "scripts/length_grids.py"),
    "plan-check.md": ("make plan-check", "scripts/plan_check.py"),
}


def docs():
    return sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]


def splice(results: Path) -> int:
    blocks = dict(BLOCK.findall(results.read_text()))
    target, _ = MADE_BY[results.name]
    # The day the target wrote the table, not the day it was copied here.
    day = datetime.fromtimestamp(results.stat().st_mtime, timezone.utc).strftime("%Y-%m-%d")
    stamp = f"*Written by `{target}` on {day} (`results/{results.name}`).*\n\n"
    changed = 0

    def put(m):
        nonlocal changed
        if m.group(2) != results.name:
            return m.group(0)
        if m.group(3) not in blocks:
            raise SystemExit(f"{results}: no block `{m.group(3)}` (a doc asks for it)")
        changed += 1
        return m.group(1) + stamp + blocks[m.group(3)] + m.group(5)

    for doc in docs():
        text = doc.read_text()
        new = SLOT.sub(put, text)
        if new != text:
            doc.write_text(new)
            print(f"{doc.relative_to(ROOT)}: tables from {results.name} spliced in")
    return changed


def check() -> list[str]:
    """Every slot names a results file a known script writes, and a block that script marks."""
    problems = []
    for doc in docs():
        text = doc.read_text()
        if text.count("<!-- results/") != text.count("<!-- /results -->"):
            problems.append(f"{doc.name}: a results slot is not closed")
        for m in SLOT.finditer(text):
            name, block = m.group(2), m.group(3)
            if name not in MADE_BY:
                problems.append(f"{doc.name}: results/{name} is written by no known target")
                continue
            script = (ROOT / MADE_BY[name][1]).read_text()
            # Python scripts mark blocks with tgplot.block; a Rust test writes the marker.
            if f'block("{block}"' not in script and f"<!-- block: {block} -->" not in script:
                problems.append(f"{doc.name}: {MADE_BY[name][1]} writes no block `{block}`")
            if "*Written by `" not in m.group(4):
                problems.append(f"{doc.name}: the slot {name}#{block} was never filled by its target")
    return problems


if __name__ == "__main__":
    if sys.argv[1:] == ["--check"]:
        found = check()
        print("\n".join(found) or "every results slot names a block its target writes")
        sys.exit(1 if found else 0)
    for path in sys.argv[1:]:
        if splice(Path(path)) == 0:
            print(f"{path}: no doc asks for its tables")
