"""`curv batch --plan` and `--rewrite-results`, through which curv.batch drives a batch: the plan
is --dry-run's decisions with each item's outputs and command line, and a table with rows
appended is rewritten as `curv batch` leaves it (one row per item, sorted)."""

import json
import subprocess


def run(curv_exe, *args):
    return subprocess.run([str(curv_exe), "batch", *map(str, args)], capture_output=True,
                          text=True, check=True).stdout


def test_the_plan_is_the_dry_runs_with_outputs_and_command_lines(curv_exe, examples, tmp_path):
    src = tmp_path / "src"
    (src / "deep").mkdir(parents=True)
    for name in ("a.off", "deep/b.off"):
        (src / name).write_bytes((examples / "fandisk.off").read_bytes())
    out = tmp_path / "out"
    args = [src, "-o", out, "--task", "estimate", "--outputs", "ply,csv"]
    run(curv_exe, src / "a.off", "-o", out, "--task", "estimate", "--outputs", "ply,csv", "-q")
    dry = [line.split("\t") for line in run(curv_exe, *args, "--dry-run").splitlines()]
    plan = [json.loads(line) for line in run(curv_exe, *args, "--plan").splitlines()]
    assert [[e["action"], e["item"], e["task"], e["reason"]] for e in plan] == dry
    assert [e["action"] for e in plan] == ["skip", "run"]
    b = plan[1]
    assert b["item"] == "deep/b" and b["outputs"] == ["deep/b.ply", "deep/b.csv"]
    assert b["input"] == str(src / "deep" / "b.off") and b["threads"] is True
    assert b["argv"] == ["estimate", b["input"], "-o", str(out / "deep/b.ply"), "--csv",
                         str(out / "deep/b.csv"), "--quiet"]
    # The plan's command line is the item's: run as is, it writes what curv batch wrote for a.
    a = plan[0]
    before = (out / "a.ply").read_bytes(), (out / "a.csv").read_bytes()
    (out / "a.ply").unlink()
    (out / "a.csv").unlink()
    subprocess.run([str(curv_exe), *a["argv"]], check=True, cwd=tmp_path)
    assert ((out / "a.ply").read_bytes(), (out / "a.csv").read_bytes()) == before


def test_rewrite_results_keeps_one_sorted_row_per_item(curv_exe, examples, tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    for name in ("b.off", "a.off"):
        (src / name).write_bytes((examples / "fandisk.off").read_bytes())
    out = tmp_path / "out"
    run(curv_exe, src, "-o", out, "--task", "estimate", "-q")
    journal = out / "results.jsonl"
    rows = [json.loads(line) for line in journal.read_text().splitlines()]
    assert [r["item"] for r in rows] == ["a", "b"]
    later = dict(rows[0], seconds=123.0)
    with open(journal, "a") as f:  # as curv.batch appends a finished item's row
        f.write(json.dumps(later) + "\n" + '{"item": "cut sh')
    run(curv_exe, src, "-o", out, "--task", "estimate", "--rewrite-results")
    rewritten = [json.loads(line) for line in journal.read_text().splitlines()]
    assert [r["item"] for r in rewritten] == ["a", "b"] and rewritten[0]["seconds"] == 123.0
    csv = (out / "results.csv").read_text().splitlines()
    assert len(csv) == 3 and csv[1].startswith("a,estimate,") and ",123.000," in csv[1]
