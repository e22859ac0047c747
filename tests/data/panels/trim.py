#!/usr/bin/env python3
"""Trims a results.json of `camber run` (docs/results-format.md) into a small test fixture:
every time series (results["runs"] and the sensitivity histories) keeps every K-th sample,
the rest of the document is kept as written.

    python3 tests/data/panels/trim.py IN.json OUT.json [K]
"""
import json
import sys


def thin(entry, k):
    t, v = entry.get("t"), entry.get("values")
    if isinstance(t, list) and isinstance(v, list) and len(t) == len(v):
        entry["t"], entry["values"] = t[::k], v[::k]


def main():
    src, dst = sys.argv[1], sys.argv[2]
    k = int(sys.argv[3]) if len(sys.argv) > 3 else 4
    with open(src) as f:
        doc = json.load(f)
    for run in doc.get("runs") or []:
        thin(run, k)
    for study in doc.get("studies") or []:
        for man in study.get("maneuvers") or []:
            for h in man.get("histories") or []:
                thin(h, k)
    with open(dst, "w") as f:
        json.dump(doc, f, separators=(",", ":"), ensure_ascii=False)
        f.write("\n")


if __name__ == "__main__":
    main()
