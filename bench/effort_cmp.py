#!/usr/bin/env python3
"""Modeling-effort table over CMP façades (Musialski et al. 2012, Section 5.1 / Fig. 9).

Runs `fenestra-cli effort cmp_bNNNN.jpg --truth cmp_bNNNN.png --mode M --json` for every mode on
CMP FIRST..LAST and prints, per mode, the operation totals, how many façades were finished (every
window above the ground floor its own leaf with IoU >= 0.8) and the ratio of split+selection ops
to manual — on all façades and on those every mode finished (the same result).

usage: bench/effort_cmp.py [FIRST LAST] [--cli build/src/cli/fenestra-cli] [--data ../shared/data/cmp]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

MODES = ["manual", "cb-manual", "cb-interactive"]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("first", type=int, nargs="?", default=1)
    ap.add_argument("last", type=int, nargs="?", default=120)
    ap.add_argument("--cli", default=os.path.join(here, "..", "build", "src", "cli", "fenestra-cli"))
    ap.add_argument("--data", default=os.path.join(here, "..", "..", "shared", "data", "cmp"))
    a = ap.parse_args()
    rows = {}
    for i in range(a.first, a.last + 1):
        stem = os.path.join(a.data, "cmp_b%04d" % i)
        if not os.path.exists(stem + ".jpg"):
            continue
        rows[i] = {}
        for m in MODES:
            p = subprocess.run([a.cli, "effort", stem + ".jpg", "--truth", stem + ".png", "--mode", m, "--json"],
                               capture_output=True, text=True)
            if p.returncode != 0:
                rows[i][m] = {"error": (p.stdout + p.stderr).strip().splitlines()[-1:]}
                continue
            rows[i][m] = json.loads(p.stdout.strip().splitlines()[-1])
        print("%d: %s" % (i, "  ".join("%s %s/%s ops %s" % (m, r.get("windows_matched"), r.get("windows"),
                                                               r.get("split_ops", 0) + r.get("selection_ops", 0))
                                       for m, r in rows[i].items())), file=sys.stderr, flush=True)
    ok = [i for i in rows if all("error" not in rows[i][m] for m in MODES)]
    same = [i for i in ok if all(rows[i][m]["done"] for m in MODES)]
    ops = lambda r: r["split_ops"] + r["selection_ops"]
    print("CMP %d-%d: %d façades, %d with windows above the ground floor; %d finished in every mode" %
          (a.first, a.last, len(rows), len(ok), len(same)))
    print("| mode | façades done | windows matched | split-ops | selection-ops | split+sel | ratio manual/mode (all) |"
          " split+sel on the %d done by all | ratio there | median per-façade ratio there | mean IoU | ms/façade |" % len(same))
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    base_all = sum(ops(rows[i]["manual"]) for i in ok)
    base_same = sum(ops(rows[i]["manual"]) for i in same)
    for m in MODES:
        rs = [rows[i][m] for i in ok]
        total = sum(ops(r) for r in rs)
        same_total = sum(ops(rows[i][m]) for i in same)
        per = [ops(rows[i]["manual"]) / max(1, ops(rows[i][m])) for i in same]
        print("| %s | %d/%d | %d/%d | %d | %d | %d | %.2f | %d | %.2f | %.2f | %.3f | %.0f |" % (
            m, sum(r["done"] for r in rs), len(rs), sum(r["windows_matched"] for r in rs), sum(r["windows"] for r in rs),
            sum(r["split_ops"] for r in rs), sum(r["selection_ops"] for r in rs), total, base_all / max(1, total),
            same_total, base_same / max(1, same_total), statistics.median(per) if per else 0.0,
            statistics.mean(r["window_iou"] for r in rs), statistics.mean(r["ms"] for r in rs)))
    errors = [(i, m, rows[i][m]["error"]) for i in rows for m in MODES if "error" in rows[i][m]]
    for i, m, e in errors[:10]:
        print("error: CMP %d %s: %s" % (i, m, e))


if __name__ == "__main__":
    main()
