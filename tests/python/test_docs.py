"""The docs' measured tables come from the make targets that compute them: every slot a
doc has for one names a results file a known target writes and a block its script
marks, and has been filled by that target (scripts/splice_results.py)."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_every_results_slot_names_a_block_its_target_writes():
    out = subprocess.run([sys.executable, "scripts/splice_results.py", "--check"], cwd=ROOT,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def test_a_slot_for_a_block_no_script_writes_is_refused(tmp_path, monkeypatch):
    sys.path.insert(0, str(ROOT / "scripts"))
    import splice_results

    doc = tmp_path / "doc.md"
    doc.write_text("<!-- results/accuracy.md#no-such-table -->\n<!-- /results -->\n")
    monkeypatch.setattr(splice_results, "docs", lambda: [doc])
    found = splice_results.check()
    assert any("writes no block `no-such-table`" in p for p in found), found
    assert any("never filled" in p for p in found), found
