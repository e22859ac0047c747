#!/usr/bin/env python3
"""Markdown tables of a `camber run` results.json (docs/results-format.md), for the docs and the
closing notes, so that quoted figures come from the results file and not from hand copies.

    python3 tools/results_tables.py DIR/results.json
"""
import json
import sys


def fmt(v, d=4):
    return "-" if v is None else f"{v:.{d}f}" if isinstance(v, float) else str(v)


def vec(v, d=3):
    return "(" + ", ".join(fmt(x, d) for x in v) + ")" if v is not None else "-"


def main(path):
    r = json.load(open(path))
    names = [v["name"] for v in r["design_variables"]]
    objs = [o["name"] for o in r["objectives"]]
    print(f"Project: {r['project']['name']} ({r['project']['hash']}); wall time {r['seconds']:.0f} s, "
          f"{r.get('jobs', 1)} jobs ({r.get('executor', '?')}), {r['failures']} failed evaluations\n")
    for s in r["studies"]:
        k = s["kind"]
        if k == "sweep":
            c = s["counts"]
            print(f"**{s['name']}** ({s['sample']}, {c['total']} points, {s['seconds']:.0f} s): {c['feasible']} feasible, "
                  f"{c['ok'] - c['feasible']} infeasible, {c['failed']} failed; non-dominated feasible points:\n")
            print("| x (" + ", ".join(names) + ") | f (" + ", ".join(objs) + ") | max f |\n|---|---|---|")
            for i in s["nondominated"]:
                p = s["points"][i]
                print(f"| {vec(p['x'])} | {vec(p['f'])} | {max(p['f']):.4f} |")
            print()
        elif k == "optimize":
            o, i0 = s["optimum"], s["initial"]
            print(f"**{s['name']}** ({s['mode']}, {s['algorithm']}, {s['gradients']} gradients): {s['result']}, "
                  f"{s['evaluations']} evaluations ({s['iterations']} iterations), {s['simulations']} simulations, {s['seconds']:.0f} s\n")
            print("| | x | b | psi | f | gamma | feasible |\n|---|---|---|---|---|---|---|")
            print(f"| initial | {vec(i0['x'])} | {vec(i0['b'], 4)} | {vec(i0['psi'])} | {vec(i0['f'])} | - | {i0['feasible']} |")
            print(f"| optimum | {vec(o['x'])} | {vec(o['b'], 4)} | {vec(o['psi'])} | {vec(o['f'])} | {fmt(o['gamma'])} | {o['feasible']} |\n")
        elif k == "pareto":
            print(f"**{s['name']}** (epsilon-constraint, {len(s['points'])} points, {s['seconds']:.0f} s):\n")
            print("| x | f | status | solved by |\n|---|---|---|---|")
            for p in s["points"]:
                print(f"| {vec(p['x'])} | {vec(p.get('f'))} | {p['status']} | {p.get('solved_by', p.get('cause', ''))} |")
            print()
        elif k == "multistart":
            print(f"**{s['name']}** ({len(s['runs'])} runs, {len(s['clusters'])} distinct optima, agrees with the sweep: "
                  f"{s['agrees_with_sweep']}, {s['seconds']:.0f} s):\n")
            print("| run | start x | end x | f | gamma | evaluations | result | cluster |\n|---|---|---|---|---|---|---|---|")
            for i, run in enumerate(s["runs"]):
                e = run.get("end", {})
                print(f"| {i}{' (ISRES)' if run.get('global') else ''} | {vec(run.get('start', {}).get('x'))} | {vec(e.get('x'))} | "
                      f"{vec(e.get('f'))} | {fmt(e.get('gamma'))} | {run.get('evaluations', '-')} | {run.get('result', run.get('error', ''))} | "
                      f"{run.get('cluster')} |")
            print()
        elif k == "sensitivity":
            print(f"**{s['name']}** (sensitivity ranking):\n")
            for m in s["maneuvers"]:
                top = ", ".join(f"{e['name']} {e['normalised']:.3g}" for e in m.get("ranking", [])[:8])
                print(f"- {m.get('maneuver')}: {top}")
            if "chosen" in s:
                print(f"- chosen: {', '.join(s['chosen'])}")
            print()


if __name__ == "__main__":
    main(sys.argv[1])
