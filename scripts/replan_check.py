#!/usr/bin/env python3
"""The replanning comparison of docs/replanning.md (issue 18): on every suite scenario and one
real city, GPS is lost everywhere a quarter of the way into the flight; the Monte Carlo flies
(a) the TEST4 plan blind to the loss, (b) the same plan replanning when it happens, and (c) the
contingency plan (corridor plan --contingency) replanning when it happens. Prints and writes the
Markdown table (results/replan-check.md by default).

    scripts/replan_check.py CORRIDOR OUT_DIR RUNS SCENARIO...
"""
import json
import subprocess
import sys
import time
from pathlib import Path


def run(args):
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(map(str, args))}: exit {done.returncode}\n{done.stderr}")
    return done.stdout


def rate(m):
    lo, hi = m["collision_ci"]
    return f"{100 * m['collision_rate']:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}]"


def main():
    corridor, out, runs, scenarios = sys.argv[1], Path(sys.argv[2]), sys.argv[3], sys.argv[4:]
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    started = time.time()
    for scenario in scenarios:
        name = Path(scenario).stem
        plan, contingency = out / f"{name}-plan.json", out / f"{name}-contingency.json"
        run([corridor, "plan", scenario, "--modes", "TEST4", "-q", "--contingency",
             "--contingency-tolerance", "0", "-o", plan])
        run([corridor, "plan", scenario, "--modes", "TEST4", "-q", "--contingency",
                    "-o", contingency])
        share = json.load(open(contingency))["contingency"]["fallback_share"]
        plan_share = json.load(open(plan))["contingency"]["fallback_share"]
        cost = {p: json.load(open(p))["smoothed"]["cost_m3"] for p in (plan, contingency)}
        duration = json.load(open(plan))["smoothed"]["nodes"][-1]["t_s"]
        events = out / f"{name}-events.json"
        events.write_text(json.dumps({"format": "corridor-events/1", "events": [
            {"t_s": round(0.25 * duration, 1), "event": "gps-lost"}]}))
        reports = {}
        for label, p in (("plan", plan), ("contingency", contingency)):
            report = out / f"{name}-{label}-events.json"
            run([corridor, "simulate", p, "--scenario", scenario, "--events", events,
                 "--runs", runs, "--threads", "2", "-o", report])
            reports[label] = json.load(open(report))
        a, b = reports["plan"]["blind"], reports["plan"]["replanned"]
        c_blind, c = reports["contingency"]["blind"], reports["contingency"]["replanned"]
        # The outcome's first words (a no_path outcome carries the whole search message).
        outcome = ", ".join(r["outcome"].split(":")[0]
                            for r in reports["plan"]["replans"]) or "none"
        rows.append(f"| {name} | {round(0.25 * duration, 1)} s | {cost[plan]:.0f} | "
                    f"{100 * plan_share:.0f} % | {rate(a)} | {a['cost_m3']:.0f} | "
                    f"{rate(b)} | {b['cost_m3']:.0f} | {outcome} | {cost[contingency]:.0f} | "
                    f"{100 * share:.0f} % | {rate(c_blind)} | {rate(c)} | {c['cost_m3']:.0f} |")
        print(rows[-1], flush=True)
    table = ["| scenario | GPS lost at | plan cost m^3 | plan: nodes with a fallback | "
             "(a) blind: collisions | (a) cost m^3 | (b) replanned: collisions | (b) cost m^3 | "
             "replan | contingency plan cost m^3 | its nodes with a fallback | "
             "(c) contingency, blind: collisions | (c) contingency + replan: collisions | "
             "(c) cost m^3 |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"] + rows
    text = (f"{runs} Monte Carlo runs per flight, seed 1; {time.time() - started:.0f} s.\n\n" +
            "\n".join(table) + "\n")
    (out / "replan-check.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
