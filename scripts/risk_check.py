#!/usr/bin/env python3
"""Monte Carlo check of the chance constraint (issue 17, docs/risk.md).

For every scenario: the default 2-sigma plan and one plan per risk limit R (`corridor plan
--risk R`, joint model, TEST4), each flown `runs` times by `corridor simulate`; the table gives
the plan's bound, the observed collision rate and its exact (Clopper-Pearson) 95 % interval,
and whether the interval's upper end lies below R. Every command runs under a timeout, so the
check ends; a plan that is not found within it is a row saying so.

A plan for the limit R flies at least 100 / R flights (RUNS at the least): fewer cannot confirm
it. With the true rate at 0.7 R, the interval's upper end is expected below R only from about
30 / R flights (10 000 flights cannot confirm R = 1e-3 for a plan whose true rate is 7e-4,
docs/risk.md); 100 / R confirms rates up to about 0.8 R. The simulation's timeout grows with it.

usage: risk_check.py CORRIDOR OUTDIR RUNS PLAN_TIMEOUT_S SIM_TIMEOUT_S SCENARIO... [-- R...]
"""
import json
import math
import os
import subprocess
import sys
import time


def binomial_cdf(k, n, p):
    if p <= 0.0:
        return 1.0
    if p >= 1.0:
        return 1.0 if k >= n else 0.0
    total = 0.0
    lp, lq = math.log(p), math.log1p(-p)
    for i in range(0, k + 1):
        total += math.exp(math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1)
                          + i * lp + (n - i) * lq)
    return min(1.0, total)


def clopper_pearson(k, n, confidence=0.95):
    """Exact two-sided interval of a binomial proportion (bisection on the binomial cdf)."""
    alpha = 1.0 - confidence

    def decreasing_root(f, target):  # f decreasing in p: the p with f(p) = target
        lo, hi = 0.0, 1.0
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            if f(mid) > target:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    # low: P(X >= k | p) = alpha / 2, i.e. cdf(k - 1, n, p) = 1 - alpha / 2.
    low = 0.0 if k == 0 else decreasing_root(lambda p: binomial_cdf(k - 1, n, p), 1 - alpha / 2)
    high = 1.0 if k == n else decreasing_root(lambda p: binomial_cdf(k, n, p), alpha / 2)
    return low, high


def run(cmd, timeout_s):
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=timeout_s)
        return p.returncode, p.stdout, time.monotonic() - t0
    except subprocess.TimeoutExpired:
        return None, "", time.monotonic() - t0


def main():
    args = sys.argv[1:]
    limits = ["1e-2", "1e-3"]
    if "--" in args:
        cut = args.index("--")
        args, limits = args[:cut], args[cut + 1:]
    corridor, outdir, runs, plan_timeout, sim_timeout = args[:5]
    scenarios = args[5:]
    runs, plan_timeout, sim_timeout = int(runs), float(plan_timeout), float(sim_timeout)
    os.makedirs(outdir, exist_ok=True)
    rows = []
    for scenario in scenarios:
        name = os.path.splitext(os.path.basename(scenario))[0]
        for limit in [None] + limits:
            tag = "2sigma" if limit is None else "risk" + limit
            plan_file = os.path.join(outdir, f"{name}-{tag}.json")
            cmd = [corridor, "plan", scenario, "--modes", "TEST4", "--execution-model", "joint",
                   "-q", "--threads", "1", "-o", plan_file]
            if limit is not None:
                cmd += ["--risk", limit]
            rc, out, plan_s = run(cmd, plan_timeout)
            row = {"scenario": name, "plan": "2-sigma" if limit is None else f"R = {limit}",
                   "limit": None if limit is None else float(limit), "plan_s": plan_s}
            if rc != 0:
                row["status"] = ("timeout after %.0f s" % plan_timeout if rc is None else
                                 "no path" if rc == 2 else "exit %s" % rc)
                if rc == 2:
                    reason = [l for l in out.splitlines() if l.startswith("reason")]
                    row["why"] = reason[0][len("reason"):].strip() if reason else ""
                rows.append(row)
                print(name, tag, row["status"], flush=True)
                continue
            plan = json.load(open(plan_file))
            stats = plan.get("stats", {})
            row["bound"] = stats.get("risk_bound")
            path = plan.get("smoothed") or plan.get("raw") or {}
            row["cost"] = path.get("cost_m3")
            row["length"] = path.get("length_m")
            report = os.path.join(outdir, f"{name}-{tag}-sim")
            flights = runs if limit is None else max(runs, math.ceil(100.0 / float(limit)))
            rc, out, sim_s = run([corridor, "simulate", plan_file, "--scenario", scenario,
                                  "--runs", str(flights), "--threads", "2", "-q", "--no-baseline",
                                  "--trajectories", "0", "-o", report],
                                 sim_timeout * flights / runs)
            row["sim_s"] = sim_s
            if rc is None or not os.path.exists(report + ".json"):
                row["status"] = "simulation timeout" if rc is None else "simulation exit %s" % rc
                rows.append(row)
                continue
            sim = json.load(open(report + ".json"))
            n = int(sim["runs"])
            k = int(sim["plan"]["collisions"])
            low, high = clopper_pearson(k, n)
            row.update(status="ok", runs=n, collisions=k, rate=k / n, ci=(low, high))
            rows.append(row)
            print(name, tag, k, "/", n, flush=True)

    def pct(x):
        return "%.3f %%" % (100.0 * x)

    lines = ["# Chance constraint: Monte Carlo check (`make risk-check`)", "",
             f"TEST4, joint model, {runs} flights per plan and at least 100 / R for a limit R "
             "(`corridor simulate`, seed 1, nominal filter). Interval: exact Clopper-Pearson 95 %. `bound` is the plan's "
             "`stats.risk_bound` (docs/model.md section 8b); `ok` says whether the interval's "
             "upper end lies below the limit R.", "",
             "| scenario | plan | bound | collisions | rate | 95 % interval | upper < R | "
             "cost m^3 | length m | plan s |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] != "ok":
            lines.append(f"| {r['scenario']} | {r['plan']} | | | | {r['status']} "
                         f"{r.get('why', '')} | | | | {r['plan_s']:.1f} |")
            continue
        bound = "" if r["bound"] is None else "%.2e" % r["bound"]
        verdict = "" if r["limit"] is None else ("yes" if r["ci"][1] < r["limit"] else "no")
        lines.append(f"| {r['scenario']} | {r['plan']} | {bound} | {r['collisions']} / "
                     f"{r['runs']} | {pct(r['rate'])} | [{pct(r['ci'][0])}, {pct(r['ci'][1])}] | "
                     f"{verdict} | {r['cost']:.0f} | {r['length']:.1f} | {r['plan_s']:.1f} |")
    with open(os.path.join(outdir, "risk-check.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
