#!/usr/bin/env python3
"""Helper of scripts/survey_data.sh (python3 standard library only).

  survey_stats.py row --file NAME --rc RC --seconds S [--csv EST.csv] [--stderr LOG] >> ROWS.jsonl
      One JSON line: the statistics of one `curv estimate --csv` output (absent or unreadable CSV:
      a row with the exit code, the time and the first line of the error only).
  survey_stats.py report ROWS.jsonl [--md FILE] [--csv FILE] [--title T]
      The Markdown table (stdout, and --md FILE), the rows as CSV (--csv FILE) and a summary line.

Statistics of one CSV (`k1,k2,...,status`, one row per input vertex in input order):
  kmax = max(|k1|, |k2|) over the `ok` vertices; p99 its 99th percentile (linear interpolation
  between closest ranks); max its largest value, ratio = max / p99; over50 the number of ok
  vertices with kmax > 50 p99; worst the 0-based vertex index of the largest kmax.
  not_ok = share of all vertices whose status is not `ok`; failed = share of the referenced
  vertices (all but `unreferenced`, which have no faces and so no estimate) whose status is not ok.
  nonfinite = number of fields that are NaN or +-inf (or do not parse as a number).
"""
import argparse
import csv
import json
import math
import sys

STATUSES = ["ok", "not_converged", "unreferenced", "too_few_samples", "ill_conditioned", "degenerate",
            "truncated"]
OVER = 50.0  # the "extreme" threshold, a multiple of p99

FIELDS = ["file", "vertices", "not_ok_pct", "failed_pct"] + STATUSES[1:] + [
    "other_status", "p99", "max", "ratio", "over50", "worst", "nonfinite", "rc", "seconds", "error"]


def percentile(sorted_vals, q):
    if not sorted_vals:
        return None
    pos = (len(sorted_vals) - 1) * q
    lo = math.floor(pos)
    hi = min(lo + 1, len(sorted_vals) - 1)
    return sorted_vals[lo] + (sorted_vals[hi] - sorted_vals[lo]) * (pos - lo)


def stats(path):
    counts = dict.fromkeys(STATUSES, 0)
    other = 0
    nonfinite = 0
    kmax = []  # (value, vertex index) of the ok vertices
    with open(path, newline="") as f:
        header = f.readline().strip().split(",")
        if header[-1] != "status" or "k1" not in header or "k2" not in header:
            raise ValueError(f"{path}: not a curv estimate CSV (header {','.join(header)})")
        i1, i2 = header.index("k1"), header.index("k2")
        ncol = len(header)
        n = 0
        for line in f:
            fields = line.rstrip("\r\n").split(",")
            if len(fields) != ncol:
                raise ValueError(f"{path}: line {n + 2}: {len(fields)} fields, expected {ncol}")
            status = fields[-1]
            if status in counts:
                counts[status] += 1
            else:
                other += 1
            vals = []
            for s in fields[:-1]:
                try:
                    v = float(s)
                except ValueError:
                    v = math.nan
                if not math.isfinite(v):
                    nonfinite += 1
                vals.append(v)
            if status == "ok":
                a, b = abs(vals[i1]), abs(vals[i2])
                k = a if a >= b else b
                if math.isfinite(k):
                    kmax.append((k, n))
            n += 1
    row = {"vertices": n, "other_status": other, "nonfinite": nonfinite}
    for s in STATUSES[1:]:
        row[s] = counts[s]
    not_ok = n - counts["ok"]
    referenced = n - counts["unreferenced"]
    row["not_ok_pct"] = 100.0 * not_ok / n if n else 0.0
    row["failed_pct"] = 100.0 * (not_ok - counts["unreferenced"]) / referenced if referenced else 0.0
    if kmax:
        vals = sorted(k for k, _ in kmax)
        p99 = percentile(vals, 0.99)
        top = vals[-1]
        worst = next(i for k, i in kmax if k == top)  # the first vertex holding the largest
        row.update(p99=p99, max=top, worst=worst,
                   ratio=(top / p99) if p99 > 0 else None,
                   over50=sum(1 for k in vals if k > OVER * p99) if p99 > 0 else None)
    else:
        row.update(p99=None, max=None, worst=None, ratio=None, over50=None)
    return row


def cmd_row(a):
    row = {"file": a.file, "rc": a.rc, "seconds": a.seconds, "error": ""}
    if a.stderr:
        try:
            with open(a.stderr, errors="replace") as f:
                lines = [l.strip() for l in f if l.strip()]
            if a.rc != 0 and lines:
                row["error"] = lines[-1]
        except OSError:
            pass
    result = {}
    if a.csv:
        try:
            result = stats(a.csv)
        except FileNotFoundError:
            if a.rc == 0:
                row["error"] = "no CSV written"
        except (OSError, ValueError) as e:
            row["error"] = str(e)
    for k in FIELDS:
        row.setdefault(k, result.get(k))
    print(json.dumps(row))


def fmt(v, kind):
    if v is None or v == "":
        return "—"
    if kind == "g":
        return f"{v:.4g}"
    if kind == "pct":
        return f"{v:.2f}"
    if kind == "ratio":
        return f"{v:.1f}"
    if kind == "s":
        return f"{v:.1f}"
    return str(v)


COLUMNS = [  # (header, field, format, right-aligned)
    ("file", "file", "", False), ("V", "vertices", "", True), ("not ok %", "not_ok_pct", "pct", True),
    ("failed % (ref.)", "failed_pct", "pct", True), ("not_conv", "not_converged", "", True),
    ("unref", "unreferenced", "", True), ("few", "too_few_samples", "", True),
    ("ill", "ill_conditioned", "", True), ("degen", "degenerate", "", True),
    ("p99 kmax", "p99", "g", True), ("max kmax", "max", "g", True), ("max/p99", "ratio", "ratio", True),
    (f"> {OVER:g} p99", "over50", "", True), ("worst v", "worst", "", True),
    ("NaN/inf", "nonfinite", "", True), ("rc", "rc", "", True), ("s", "seconds", "s", True)]


def cmd_report(a):
    rows = []
    with open(a.rows) as f:
        for line in f:
            if line.strip():
                rows.append(json.loads(line))
    out = []
    if a.title:
        out += [f"### {a.title}", ""]
    out.append("| " + " | ".join(h for h, _, _, _ in COLUMNS) + " |")
    out.append("|" + "|".join("---:" if r else "---" for _, _, _, r in COLUMNS) + "|")
    for row in rows:
        cells = [fmt(row.get(k), kind) for _, k, kind, _ in COLUMNS]
        if row.get("other_status"):
            cells[1] += f" ({row['other_status']} unknown status)"
        out.append("| " + " | ".join(cells) + " |")
    errors = [r for r in rows if r.get("error")]
    if errors:
        out += ["", "Errors:"]
        out += [f"- `{r['file']}` (exit {r['rc']}): {r['error']}" for r in errors]
    nan_files = sum(1 for r in rows if r.get("nonfinite"))
    unknown_files = sum(1 for r in rows if r.get("other_status"))
    over_files = sum(1 for r in rows if r.get("over50"))
    failed = sum(1 for r in rows if r.get("rc") != 0)
    total = sum(r.get("seconds") or 0.0 for r in rows)
    summary = (f"summary: {len(rows)} files, {nan_files} with NaN/inf, {over_files} with a vertex above "
               f"{OVER:g}x p99, {failed} with non-zero exit, "
               + (f"{unknown_files} with an unknown status, " if unknown_files else "")
               + f"{total:.1f} s in total")
    out += ["", summary]
    text = "\n".join(out) + "\n"
    sys.stdout.write(text)
    if a.md:
        with open(a.md, "w") as f:
            f.write(text)
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
            w.writeheader()
            for row in rows:
                w.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in FIELDS})


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("row", help="statistics of one estimate CSV, as a JSON line")
    r.add_argument("--file", required=True, help="label of the input file")
    r.add_argument("--csv", help="the CSV written by curv estimate")
    r.add_argument("--rc", type=int, required=True, help="exit code of curv estimate")
    r.add_argument("--seconds", type=float, required=True, help="wall seconds of curv estimate")
    r.add_argument("--stderr", help="stderr of curv estimate (its last line is kept on failure)")
    r.set_defaults(func=cmd_row)
    t = sub.add_parser("report", help="Markdown table, CSV and summary of the JSON lines")
    t.add_argument("rows")
    t.add_argument("--md")
    t.add_argument("--csv")
    t.add_argument("--title")
    t.set_defaults(func=cmd_report)
    a = p.parse_args()
    a.func(a)


if __name__ == "__main__":
    main()
