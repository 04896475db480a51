"""The longest Rust functions of the tree, for issue 14's rule "no function over ~80 lines
without a reason stated in its comment".

    python3 scripts/fnlen.py [ROOT] [N]     # the N longest (default 20) under ROOT/src

A function runs from its `fn` line to the closing brace at the same indentation."""
import re
import sys
from pathlib import Path

FN = re.compile(r"^(\s*)(pub(\([^)]*\))?\s+)?(const\s+)?fn\s+(\w+)")


def lengths(root: Path):
    for path in sorted((root / "src").rglob("*.rs")):
        lines = path.read_text().split("\n")
        for i, line in enumerate(lines):
            m = FN.match(line)
            if not m or line.rstrip().endswith(";"):
                continue
            close = m.group(1) + "}"
            end = next((j for j in range(i + 1, len(lines)) if lines[j] == close), None)
            if end is not None:
                yield end - i + 1, path.relative_to(root).as_posix(), m.group(5)


if __name__ == "__main__":
    root = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    rows = sorted(lengths(root), reverse=True)
    for n, path, name in rows[:count]:
        print(n, path, name)
    print("over 80:", sum(1 for r in rows if r[0] > 80))
