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

The 2-sigma plan's flights also fly the uncertainty-blind baseline (the plain shortest path,
waypoint tracking on the best navigation there is: `corridor simulate`'s baseline), its row
next to the plans'. Limits given after `--curve` are planned but not flown: with the flown ones
they make the risk-cost curve, what each R costs in corridor volume and length against the
2-sigma plan (a table, risk-cost.md, and a figure, risk-cost.svg: relative volume against R on
a log axis, one line per scenario).

usage: risk_check.py CORRIDOR OUTDIR RUNS PLAN_TIMEOUT_S SIM_TIMEOUT_S SCENARIO... [-- R...]
                     [--curve R...]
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


def number(x, form):
    return "" if x is None else form % x


def risk_cost_curve(rows):
    """Per scenario, every plan with a limit that was found, relative to the 2-sigma plan."""
    curves = {}
    for r in rows:
        reference = next((q for q in rows if q["scenario"] == r["scenario"] and
                          q["plan"] == "2-sigma" and q.get("cost") is not None), None)
        if r["limit"] is None or reference is None:
            continue
        if r.get("cost") is None:  # no plan within the limit (or the timeout): a row, no point
            curves.setdefault(r["scenario"], []).append({"limit": r["limit"], "cost": None,
                                                         "status": r["status"]})
            continue
        curves.setdefault(r["scenario"], []).append(
            {"limit": r["limit"], "bound": r.get("bound"), "cost": r["cost"],
             "length": r["length"], "cost_ratio": r["cost"] / reference["cost"],
             "length_ratio": r["length"] / reference["length"],
             "flown": r["status"] == "ok"})
    for points in curves.values():
        points.sort(key=lambda p: -p["limit"])
    return curves


def curve_table(curves):
    lines = ["# Risk-cost curve: what each limit R costs against the 2-sigma plan", "",
             "TEST4, joint model; `flown`: the plan was also flown by the Monte Carlo check.", "",
             "| scenario | R | bound | cost m^3 | cost / 2-sigma | length m | length / 2-sigma | "
             "flown |", "|---|---|---|---|---|---|---|---|"]
    for name, points in curves.items():
        for p in points:
            if p["cost"] is None:
                lines.append(f"| {name} | {p['limit']:g} | | {p['status']} | | | | |")
                continue
            lines.append(f"| {name} | {p['limit']:g} | {number(p['bound'], '%.2e')} | "
                         f"{p['cost']:.0f} | {p['cost_ratio']:.3f} | {p['length']:.1f} | "
                         f"{p['length_ratio']:.3f} | {'yes' if p['flown'] else ''} |")
    return lines


def curve_figure(curves, width=640, height=400):
    """Relative corridor volume against R (log axis), one polyline per scenario, as SVG."""
    left, right, top, bottom = 70, 150, 20, 50
    curves = {name: [p for p in ps if p["cost"] is not None] for name, ps in curves.items()}
    curves = {name: ps for name, ps in curves.items() if ps}
    points = [p for ps in curves.values() for p in ps]
    if not points:
        return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}">'
                '<text x="20" y="40">no plan with a risk limit was found</text></svg>\n')
    lo = math.floor(math.log10(min(p["limit"] for p in points)))
    hi = math.ceil(math.log10(max(p["limit"] for p in points)))
    hi = max(hi, lo + 1)
    y_hi = max(1.05, max(p["cost_ratio"] for p in points) * 1.02)
    y_lo = min(1.0, min(p["cost_ratio"] for p in points) * 0.98)
    w, h = width - left - right, height - top - bottom

    def x_of(limit):  # larger R to the left: stricter limits to the right
        return left + w * (hi - math.log10(limit)) / (hi - lo)

    def y_of(ratio):
        return top + h * (y_hi - ratio) / (y_hi - y_lo)

    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
               "#17becf"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           'font-family="sans-serif" font-size="12">',
           f'<rect x="{left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="#444"/>']
    for e in range(lo, hi + 1):
        x = x_of(10.0 ** e)
        out.append(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{top + h}" stroke="#ddd"/>')
        out.append(f'<text x="{x:.1f}" y="{top + h + 16}" text-anchor="middle">1e{e}</text>')
    step = next((t for t in (0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0)
                 if (y_hi - y_lo) / t <= 6), 10.0 ** math.ceil(math.log10((y_hi - y_lo) / 6)))
    y_lo = step * math.floor(y_lo / step + 1e-9)
    y_hi = y_lo + step * math.ceil((y_hi - y_lo) / step - 1e-9)
    for i in range(int(round((y_hi - y_lo) / step)) + 1):
        ratio = y_lo + step * i
        y = y_of(ratio)
        out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{left + w}" y2="{y:.1f}" stroke="#eee"/>')
        out.append(f'<text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end">{ratio:.2f}</text>')
    out.append(f'<text x="{left + w / 2}" y="{height - 10}" text-anchor="middle">'
               'risk limit R (stricter to the right)</text>')
    out.append(f'<text x="16" y="{top + h / 2}" text-anchor="middle" '
               f'transform="rotate(-90 16 {top + h / 2})">corridor volume / 2-sigma plan</text>')
    for i, (name, ps) in enumerate(sorted(curves.items())):
        colour = colours[i % len(colours)]
        path = " ".join(f"{x_of(p['limit']):.1f},{y_of(p['cost_ratio']):.1f}" for p in ps)
        out.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="2"/>')
        for p in ps:
            fill = colour if p["flown"] else "white"
            out.append(f'<circle cx="{x_of(p["limit"]):.1f}" cy="{y_of(p["cost_ratio"]):.1f}" '
                       f'r="4" fill="{fill}" stroke="{colour}" stroke-width="1.5"/>')
        ly = top + 16 + 18 * i
        out.append(f'<line x1="{left + w + 12}" y1="{ly - 4}" x2="{left + w + 32}" '
                   f'y2="{ly - 4}" stroke="{colour}" stroke-width="2"/>')
        out.append(f'<text x="{left + w + 38}" y="{ly}">{name}</text>')
    ly = top + 16 + 18 * len(curves) + 8
    out.append(f'<text x="{left + w + 12}" y="{ly}" font-size="10">filled: flown</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    args = sys.argv[1:]
    limits = ["1e-2", "1e-3"]
    curve = []
    if "--curve" in args:
        cut = args.index("--curve")
        args, curve = args[:cut], args[cut + 1:]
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
        planned_only = [r for r in curve if r not in limits]
        for limit in [None] + limits + planned_only:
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
            if limit in planned_only:
                row["status"] = "planned"
                rows.append(row)
                print(name, tag, "planned", flush=True)
                continue
            report = os.path.join(outdir, f"{name}-{tag}-sim")
            flights = runs if limit is None else max(runs, math.ceil(100.0 / float(limit)))
            # The baseline flies once per scenario, with the 2-sigma plan (twice its time).
            baseline = [] if limit is None else ["--no-baseline"]
            rc, out, sim_s = run([corridor, "simulate", plan_file, "--scenario", scenario,
                                  "--runs", str(flights), "--threads", "2", "-q"] + baseline +
                                 ["--trajectories", "0", "-o", report],
                                 sim_timeout * flights / runs * (2 if limit is None else 1))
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
            if limit is None and "baseline" in sim:
                kb = int(sim["baseline"]["collisions"])
                rows.append({"scenario": name, "plan": "blind baseline", "limit": None,
                             "plan_s": None, "bound": None, "cost": None,
                             "length": sim["baseline"].get("length_m"), "status": "ok",
                             "runs": n, "collisions": kb, "rate": kb / n,
                             "ci": clopper_pearson(kb, n)})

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
        if r["status"] == "planned":
            continue
        if r["status"] != "ok":
            lines.append(f"| {r['scenario']} | {r['plan']} | | | | {r['status']} "
                         f"{r.get('why', '')} | | | | {r['plan_s']:.1f} |")
            continue
        bound = "" if r["bound"] is None else "%.2e" % r["bound"]
        verdict = "" if r["limit"] is None else ("yes" if r["ci"][1] < r["limit"] else "no")
        lines.append(f"| {r['scenario']} | {r['plan']} | {bound} | {r['collisions']} / "
                     f"{r['runs']} | {pct(r['rate'])} | [{pct(r['ci'][0])}, {pct(r['ci'][1])}] | "
                     f"{verdict} | {number(r['cost'], '%.0f')} | {number(r['length'], '%.1f')} | "
                     f"{number(r['plan_s'], '%.1f')} |")
    with open(os.path.join(outdir, "risk-check.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    with open(os.path.join(outdir, "risk-check.json"), "w") as f:
        json.dump(rows, f, indent=1, sort_keys=True)
        f.write("\n")
    curve_rows = risk_cost_curve(rows)
    with open(os.path.join(outdir, "risk-cost.md"), "w") as f:
        f.write("\n".join(curve_table(curve_rows)) + "\n")
    with open(os.path.join(outdir, "risk-cost.svg"), "w") as f:
        f.write(curve_figure(curve_rows))


if __name__ == "__main__":
    main()
