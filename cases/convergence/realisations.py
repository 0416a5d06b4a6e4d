#!/usr/bin/env python3
"""The hole of the bumper-hole case over particle arrangements (cases/convergence, `make
realisations`): per spacing the hole diameter of each arrangement (the cubic run of the spacing
series, out/s<h>, and out/r<h>-<arrangement>), their mean, sample standard deviation and range,
the mean's error against the experiment, and the CPU time. A markdown table on standard output.
Only the Python standard library is used."""
import argparse, math, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report import EXPERIMENT_MM, read_run  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--spacings", required=True)
    ap.add_argument("--arrangements", required=True)
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "out"))
    a = ap.parse_args()
    arr = a.arrangements.split()
    print("| spacing (mm) | " + " | ".join(arr) + " | mean +- sd (mm) | range (mm) | mean vs 11.3 mm | CPU (s, all) |")
    print("|---|" + "---|" * len(arr) + "---|---|---|---|")
    for h in a.spacings.split():
        holes, cells, cpu = [], [], 0.0
        for name in arr:
            d = os.path.join(a.root, f"s{h}" if name == "cubic" else f"r{h}-{name}")
            r = read_run(d)
            if not r or r.get("hole_mm") is None:
                cells.append("not run")
                continue
            holes.append(r["hole_mm"])
            cells.append(f"{r['hole_mm']:.3f}")
            cpu += r.get("cpu_s", 0.0)
        if len(holes) >= 2:
            m = sum(holes) / len(holes)
            sd = math.sqrt(sum((x - m) ** 2 for x in holes) / (len(holes) - 1))
            stat = f"{m:.3f} +- {sd:.3f} (n = {len(holes)})"
            rng = f"{min(holes):.3f} - {max(holes):.3f}"
            err = f"{100 * (m / EXPERIMENT_MM - 1):+.1f} %"
        else:
            stat = rng = err = "-"
        print(f"| {h} | " + " | ".join(cells) + f" | {stat} | {rng} | {err} | {cpu:.0f} |")


if __name__ == "__main__":
    main()
