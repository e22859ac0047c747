#!/usr/bin/env python3
"""Compare `camber sensitivity` output folders against a reference folder.

    python3 tools/compare_gradients.py REF DIR [DIR...]

For each DIR: its step count, the largest difference of the objective gradient (ranking.json,
`objective_gradient` per parameter) relative to the reference's largest gradient, the worst
relative difference over the gradients above 1e-3 of that largest one, and the largest difference
of the first sensitivity column of the d_<parameter>.csv files (e.g. `--channels vehicle.ay`)
relative to that channel's largest reference value. Used for issue 11's accuracy figures
(docs/sensitivity.md, "Speed"): REF from `--rtol 1e-9 --atol 1e-10`.
"""
import csv
import glob
import json
import os
import sys


def load(d):
    j = json.load(open(os.path.join(d, "ranking.json")))
    grad = {r["parameter"]: r["objective_gradient"] for r in j["ranking"]}
    first = {}
    for f in glob.glob(os.path.join(d, "d_*.csv")):
        with open(f) as fh:
            rows = list(csv.reader(fh))
        first[os.path.basename(f)[2:-4]] = [float(r[1]) for r in rows[1:]]
    return j["steps"], grad, first


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    _, gref, cref = load(sys.argv[1])
    big = max(abs(v) for v in gref.values())
    for d in sys.argv[2:]:
        steps, g, c = load(d)
        err = max(abs(g[p] - gref[p]) for p in gref) / big
        rel = max(abs(g[p] - gref[p]) / abs(gref[p]) for p in gref if abs(gref[p]) > 1e-3 * big)
        cerr = 0.0
        for p, ref in cref.items():
            scale = max(abs(v) for v in ref)
            if scale > 0 and len(c.get(p, [])) == len(ref):
                cerr = max(cerr, max(abs(a - b) for a, b in zip(c[p], ref)) / scale)
        print(f"{d}: {steps} steps; gradient error {err:.2e} of the largest, worst relative {rel:.2e}; "
              f"first channel {cerr:.2e} of its largest value")


if __name__ == "__main__":
    main()
