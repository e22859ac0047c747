#!/usr/bin/env python3
"""Scan a design box of two parameters with `camber evaluate` and count the outcomes.

Evaluates an N x N grid (default 15 x 15) over lo..hi (default 0.5..1.5) times the initial values
of two parameters of the model (default l0_f and l0_r, the air springs' relaxed lengths, Table 1
#2 and #10) for every maneuver given (default the step steer and the speed bumps), and prints per
maneuver a table of counts: ok, and failed by cause (the first words of camber's message, with
the time of failure), followed by a map of the grid. Python 3 standard library only.

Run from the repository root:

    python3 tools/design_box_scan.py                       # build/app/camber, 15 x 15, both maneuvers
    python3 tools/design_box_scan.py --camber build-eq/app/camber --n 5 --jobs 2 --csv scan.csv

Exit code 0 when the scan ran (whatever the counts), 1 when camber could not be run at all.
"""
import argparse
import collections
import concurrent.futures
import csv
import json
import os
import re
import subprocess
import sys

# Causes, in the order they are tested against camber's stderr; (key, regular expression, legend).
CAUSES = [
    ("no-equilibrium", r"no static equilibrium", "no physical equilibrium (the message names the cause)"),
    ("equilibrium-newton", r"static equilibrium .* not found", "equilibrium Newton did not converge"),
    ("position", r"position problem did not converge", "position problem did not converge"),
    ("assembly", r"loops cannot be closed", "kinematic loops cannot be closed (assembly)"),
    ("step-collapse", r"step size collapsed", "integrator step size collapsed"),
    ("integrator", r"CVODE|CVode|integrator", "integrator failure"),
]
SYMBOL = {"ok": ".", "no-equilibrium": "N", "equilibrium-newton": "E", "position": "P", "assembly": "A",
          "step-collapse": "S", "integrator": "I", "other": "?"}


def classify(rc, stderr):
    """Returns (cause key, time of failure or None, message)."""
    if rc == 0:
        return "ok", None, ""
    msg = stderr.strip().splitlines()[-1] if stderr.strip() else "(no message, exit %d)" % rc
    m = re.search(r"at t = ([-+0-9.eE]+) s", msg)
    t = float(m.group(1)) if m else None
    for key, pattern, _ in CAUSES:
        if re.search(pattern, msg):
            return key, t, msg
    return "other", t, msg


def evaluate(args, maneuver, names, values):
    cmd = [args.camber, "evaluate", args.model, "--maneuver", maneuver]
    for n, v in zip(names, values):
        cmd += ["--set", "%s=%.10g" % (n, v)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    key, t, msg = classify(p.returncode, p.stderr)
    out = {"rc": p.returncode, "cause": key, "time": t, "message": msg, "objective": None, "steps": None}
    if p.returncode == 0:
        try:
            j = json.loads(p.stdout)
            out["objective"] = j["objective"]["value"]
            out["steps"] = j.get("steps")
        except (ValueError, KeyError):
            out["cause"], out["message"] = "other", "unreadable JSON output"
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--camber", default="build/app/camber")
    ap.add_argument("--model", default="models/coach/coach.json")
    ap.add_argument("--maneuver", action="append",
                    help="maneuver file (repeatable; default the step steer and the speed bumps)")
    ap.add_argument("--params", default="l0_f,l0_r", help="the two parameters, comma-separated")
    ap.add_argument("--n", type=int, default=15, help="grid points per parameter (default 15)")
    ap.add_argument("--lo", type=float, default=0.5, help="lower factor on the initial value")
    ap.add_argument("--hi", type=float, default=1.5, help="upper factor on the initial value")
    ap.add_argument("--jobs", type=int, default=1, help="camber processes at a time (default 1)")
    ap.add_argument("--csv", help="write every point (parameters, maneuver, outcome, message) here")
    args = ap.parse_args()
    maneuvers = args.maneuver or ["models/maneuvers/step-steer.json", "models/maneuvers/speed-bumps.json"]
    names = args.params.split(",")
    if len(names) != 2:
        sys.exit("design_box_scan: --params needs exactly two names")
    if not os.access(args.camber, os.X_OK):
        sys.exit("design_box_scan: cannot run %s (build it first)" % args.camber)
    with open(args.model) as f:
        model = json.load(f)
    try:
        base = [float(model["parameters"][n]["value"]) for n in names]
    except KeyError as e:
        sys.exit("design_box_scan: parameter %s not in %s" % (e, args.model))
    n = args.n
    factors = [args.lo + (args.hi - args.lo) * i / (n - 1) for i in range(n)] if n > 1 else [args.lo]

    jobs = [(man, i, j) for man in maneuvers for i in range(n) for j in range(n)]
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as ex:
        futs = {ex.submit(evaluate, args, man, names, (base[0] * factors[i], base[1] * factors[j])): (man, i, j)
                for man, i, j in jobs}
        for fu in concurrent.futures.as_completed(futs):
            results[futs[fu]] = fu.result()

    print("design box scan: %s x %s = %.4g..%.4g x %.4g..%.4g (%s..%s x initial), %d x %d points, %s"
          % (names[0], names[1], base[0] * factors[0], base[0] * factors[-1], base[1] * factors[0],
             base[1] * factors[-1], args.lo, args.hi, n, n, args.camber))
    legend = dict((k, l) for k, _, l in CAUSES)
    legend["other"] = "other failure"
    total = collections.Counter()
    for man in maneuvers:
        counts = collections.Counter()
        for i in range(n):
            for j in range(n):
                r = results[(man, i, j)]
                when = "" if r["cause"] == "ok" else (" (t = 0)" if r["time"] == 0 else
                                                     " (t > 0)" if r["time"] is not None else "")
                counts[r["cause"] + when] += 1
        total.update(counts)
        print("\n%s" % man)
        print("  %-60s %5s" % ("outcome", "count"))
        for key in sorted(counts, key=lambda k: (k != "ok", k)):
            base_key = key.split(" ")[0]
            label = "ok" if key == "ok" else legend.get(base_key, base_key) + key[len(base_key):]
            print("  %-60s %5d" % (label, counts[key]))
        print("  %-60s %5d" % ("total", sum(counts.values())))
        steps = [results[(man, i, j)]["steps"] for i in range(n) for j in range(n)
                 if results[(man, i, j)]["steps"] is not None]
        if steps:
            print("  integrator steps of the ok points: min %d, max %d" % (min(steps), max(steps)))
        # Map: rows = first parameter (top = lo), columns = second parameter.
        print("  map (rows %s factor %s..%s top to bottom, columns %s; %s):" % (
            names[0], args.lo, args.hi, names[1],
            ", ".join("%s %s" % (s, k) for k, s in SYMBOL.items())))
        for i in range(n):
            print("    %5.3f  %s" % (factors[i], "".join(SYMBOL[results[(man, i, j)]["cause"]] for j in range(n))))
    print("\nall maneuvers: " + ", ".join("%s %d" % (k, total[k]) for k in sorted(total, key=lambda k: (k != "ok", k))))
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow([names[0], names[1], "maneuver", "cause", "time", "steps", "objective", "message"])
            for (man, i, j), r in sorted(results.items()):
                w.writerow(["%.10g" % (base[0] * factors[i]), "%.10g" % (base[1] * factors[j]), man,
                            r["cause"], r["time"], r["steps"], r["objective"], r["message"]])
    return 0


if __name__ == "__main__":
    sys.exit(main())
