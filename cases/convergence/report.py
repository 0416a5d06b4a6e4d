#!/usr/bin/env python3
"""Collects the convergence runs (cases/convergence/out/*) into docs/accuracy-cost.md:
per spacing particles, steps, wall time, peak memory, hole diameter and its error against the
experiment; Richardson extrapolation with a grid-convergence uncertainty; the physics variants.
Only the Python standard library is used; the plot is drawn by `sphpost plot`."""
import argparse, json, math, os, re, subprocess, sys

EXPERIMENT_MM = 11.3
PAPER_SPH_MM = 11.5


def read_run(d):
    r = {"dir": d}
    try:
        m = json.load(open(os.path.join(d, "metrics.json")))
    except (OSError, ValueError):
        return None
    r["hole_mm"] = m.get("bumper1", {}).get("hole_diameter_mm")
    r["hole_min_mm"] = m.get("bumper1", {}).get("hole_diameter_min_mm")
    r["hole_max_mm"] = m.get("bumper1", {}).get("hole_diameter_max_mm")
    log = open(os.path.join(d, "log.sphsolve")).read()
    fin = re.findall(r"at t = ([0-9.e+-]+) us after (\d+) steps .* ([0-9.e+-]+) particle-steps/s, (\d+) particles", log)
    if fin:
        r["t_end_us"], r["steps"], r["rate"], r["particles"] = float(fin[-1][0]), int(fin[-1][1]), float(fin[-1][2]), int(fin[-1][3])
    tm = open(os.path.join(d, "time.sphsolve")).read()
    w = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([0-9:.]+)", tm)
    if w:
        parts = [float(x) for x in w.group(1).split(":")]
        r["wall_s"] = sum(p * 60 ** (len(parts) - 1 - k) for k, p in enumerate(parts))
    cpu = re.search(r"User time \(seconds\): ([0-9.]+)", tm)
    if cpu:
        r["cpu_s"] = float(cpu.group(1))
    mem = re.search(r"Maximum resident set size \(kbytes\): (\d+)", tm)
    if mem:
        r["peak_mb"] = int(mem.group(1)) / 1024.0
    return r


def richardson(rows):
    """Observed order and extrapolated value from the three finest spacings (any ratios)."""
    rows = sorted(rows, key=lambda r: r["h"])[:3]
    if len(rows) < 3:
        return None
    (h1, f1), (h2, f2), (h3, f3) = [(r["h"], r["hole_mm"]) for r in rows]
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    if e21 == 0 or e32 == 0 or (e32 / e21) <= 0:
        return {"order": float("nan"), "extrapolated": float("nan"), "gci": float("nan"),
                "note": "oscillatory or flat convergence: no Richardson estimate"}
    p = abs(math.log(abs(e32 / e21))) / math.log(r21)
    for _ in range(50):  # fixed point for unequal ratios (Celik et al. 2008)
        s = 1.0 if e32 / e21 > 0 else -1.0
        q = math.log((r21 ** p - s) / (r32 ** p - s))
        p = abs(math.log(abs(e32 / e21)) + q) / math.log(r21)
    fext = (r21 ** p * f1 - f2) / (r21 ** p - 1)
    gci = 1.25 * abs((f1 - f2) / f1) / (r21 ** p - 1)
    return {"order": p, "extrapolated": fext, "gci": gci * f1, "note": ""}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--plot", required=True)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--spacings", default="")
    ap.add_argument("--qspacings", default="")
    ap.add_argument("--variants", default="")
    a = ap.parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    rows, unfinished = [], []
    runs = [("s", s, "full") for s in a.spacings.split()] + [("q", s, "quarter") for s in a.qspacings.split()]
    for prefix, s, model in runs:
        d = os.path.join(here, "out", prefix + s)
        r = read_run(d)
        if r and r.get("hole_mm"):
            r["h"] = float(s)
            r["model"] = model
            rows.append(r)
            continue
        # A run that has not finished: report how far it got (from its diagnostics log).
        try:
            last = open(os.path.join(d, "run", "diagnostics.csv")).read().strip().splitlines()[-1].split(",")
            n = sum(1 for _ in open(os.path.join(d, "run", "diagnostics.csv"))) - 1
            unfinished.append("%s mm: not finished; its run reached t = %.2f us after %s steps with %s "
                              "particles (`make -C cases/convergence` continues it from its checkpoint)"
                              % (s, float(last[1]) * 1e6, last[0], last[4]))
        except (OSError, IndexError, ValueError):
            unfinished.append("%s mm: not run yet" % s)
    variants = []
    for v in a.variants.split():
        r = read_run(os.path.join(here, "out", "v-" + v))
        if r and r.get("hole_mm"):
            r["name"] = v
            variants.append(r)
    if not rows:
        sys.exit("report.py: no finished runs under cases/convergence/out")
    rows.sort(key=lambda r: (-r["h"], r["model"]))
    rich = richardson(rows)
    csv = os.path.join(here, "out", "accuracy-cost.csv")
    with open(csv, "w") as f:
        f.write("wall_s,error_pct,spacing_mm\n")
        for r in rows:
            f.write("%g,%g,%g\n" % (r["wall_s"], abs(r["hole_mm"] / EXPERIMENT_MM - 1) * 100, r["h"]))
    plot_ok = subprocess.call([os.path.join(a.bin, "sphpost"), "plot", csv, "-o", a.plot,
                               "--x", "wall_s", "--y", "error_pct", "--label", "spacing_mm",
                               "--logx", "--title", "bumper-hole: |hole - 11.3 mm| vs wall time",
                               "--xlabel", "wall time (s, 2 cores)", "--ylabel", "error (%)"]) == 0
    L = []
    L.append("# What accuracy costs in time: cases/bumper-hole at several spacings\n")
    L.append("Generated by `make -C cases/convergence` (script `cases/convergence/report.py`) from the "
             "runs under `cases/convergence/out/`. Case: the seed paper's bumper 1, a 6.4 mm Al2017-T4 "
             "sphere at 3.9 km/s onto 1.6 mm Al2024-T3; experiment 11.3 mm, the paper's SPH 11.5 mm. "
             "Each run ends when the hole diameter changes by less than 0.5 % per microsecond "
             "(`run.stop` in the scene). Wall time and peak memory (resident set) are measured with "
             "`/usr/bin/time` on this project's 2-core machine; other work may have shared the machine, "
             "so compare ratios. Model \"quarter\": the quarter x, y > 0 with symmetry planes through "
             "the impact axis (`run.symmetry`), a quarter of the particles (the count shown) and of the "
             "cost, its lattice offset by half a spacing from the planes; `sphpost` measures the "
             "unfolded whole plate.\n")
    L.append("| spacing (mm) | model | h (mm) | particles | steps | end (us) | wall (s) | CPU (s) | particle-steps/s | peak memory (MB) | hole (mm) | min / max Feret (mm) | error vs 11.3 mm |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        L.append("| %.2f | %s | %.2f | %d | %d | %.1f | %.0f | %.0f | %.3g | %.0f | %.2f | %.2f / %.2f | %+.1f %% |" % (
            r["h"], r["model"], 1.2 * r["h"], r["particles"], r["steps"], r["t_end_us"], r["wall_s"], r.get("cpu_s", float("nan")), r["rate"],
            r["peak_mb"], r["hole_mm"], r["hole_min_mm"], r["hole_max_mm"],
            (r["hole_mm"] / EXPERIMENT_MM - 1) * 100))
    L.append("")
    for u in unfinished:
        L.append("- " + u)
    if unfinished:
        L.append("")
    if rich:
        if rich["note"]:
            L.append("Richardson extrapolation (three finest spacings): " + rich["note"] + ".\n")
        else:
            L.append("Richardson extrapolation from the three finest spacings: hole diameter at zero "
                     "spacing **%.2f mm ± %.2f mm** (grid convergence index, safety factor 1.25), observed "
                     "order of convergence **%.2f**; against the experiment %+.1f %%.\n" % (
                         rich["extrapolated"], rich["gci"], rich["order"],
                         (rich["extrapolated"] / EXPERIMENT_MM - 1) * 100))
            if rich["order"] > 3.0:
                L.append("**Caution:** the observed order exceeds the formal order of the scheme (about 2 "
                         "for smooth flows, less with shocks and failure), so these three spacings are not "
                         "yet in the asymptotic range: the extrapolated value and its uncertainty are not "
                         "trustworthy. The finest run (%.2f mm: %.2f mm, %+.1f %%) is the best estimate "
                         "this study gives.\n" % (rows[-1]["h"], rows[-1]["hole_mm"],
                                                    (rows[-1]["hole_mm"] / EXPERIMENT_MM - 1) * 100))
    if plot_ok:
        L.append("![error against wall time](accuracy-cost.png)\n")
    if variants:
        base = next((r for r in rows if abs(r["h"] - 0.4) < 1e-9 and r["model"] == "full"), None)
        L.append("## The main physics choices (0.4 mm spacing)\n")
        L.append("CPU time is the user time of sphsolve (both threads); the runs shared the machine "
                 "with other jobs, so the CPU ratio is the better measure of cost.\n")
        L.append("| variant | overrides | steps | end (us) | wall (s) | CPU (s) | CPU vs default | hole (mm) | error vs 11.3 mm |")
        L.append("|---|---|---|---|---|---|---|---|---|")
        desc = {"epp": "elastic-perfectly-plastic instead of Johnson-Cook",
                "jc-noas": "no artificial stress", "av-low": "viscosity alpha 0.5, beta 1.0",
                "av-high": "viscosity alpha 2.5, beta 2.5",
                "quarter": "the same physics as a quarter (symmetry planes x, y)"}
        if base:
            L.append("| default | Johnson-Cook, artificial stress 0.3/4, alpha 1, beta 2 | %d | %.1f | %.0f | %.0f | 1.00 | %.2f | %+.1f %% |" % (
                base["steps"], base["t_end_us"], base["wall_s"], base["cpu_s"], base["hole_mm"],
                (base["hole_mm"] / EXPERIMENT_MM - 1) * 100))
        for v in variants:
            L.append("| %s | %s | %d | %.1f | %.0f | %.0f | %s | %.2f | %+.1f %% |" % (
                v["name"], desc.get(v["name"], ""), v["steps"], v["t_end_us"], v["wall_s"], v["cpu_s"],
                "%.2f" % (v["cpu_s"] / base["cpu_s"]) if base else "?", v["hole_mm"],
                (v["hole_mm"] / EXPERIMENT_MM - 1) * 100))
        L.append("")
        q = next((v for v in variants if v["name"] == "quarter"), None)
        if q and base:
            L.append("The quarter is not the full model's discretisation cut in four: its lattice sits half "
                     "a spacing off the symmetry planes, and so, where a body has an odd number of sites "
                     "across (the 30 mm plate at 0.4 mm has 75), half a spacing off the full model's. Its "
                     "hole (%.2f mm against %.2f mm) thus also measures how much the lattice's placement "
                     "alone moves the result at this spacing; its CPU time is %.0f %% of the full run's.\n" % (
                         q["hole_mm"], base["hole_mm"], 100 * q["cpu_s"] / base["cpu_s"]))
    open(a.out, "w").write("\n".join(L) + "\n")
    print("\n".join(L))


if __name__ == "__main__":
    main()
