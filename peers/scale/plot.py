#!/usr/bin/env python3
"""Plot the figures of run.sh (time and peak memory against model size) as an SVG for the README.

Usage: plot.py [/tmp/torvib-scale.csv] [docs/scale.svg]   (needs matplotlib: pip install matplotlib)
"""
import csv
import sys

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt  # noqa: E402

src = sys.argv[1] if len(sys.argv) > 1 else "/tmp/torvib-scale.csv"
dst = sys.argv[2] if len(sys.argv) > 2 else "docs/scale.svg"
rows = list(csv.DictReader(open(src)))
series = {}
for r in rows:
    series.setdefault((r["tool"], r["task"]), []).append((int(r["n"]), float(r["seconds"]), int(r["kb"]) / 1024))
labels = {
    ("torvib", "modes"): "torvib modes (30 + 30)",
    ("scipy", "modes"): "scipy eigsh + eigs (30 + 30)",
    ("torvib", "frf"): "torvib FRF, 10 000 frequencies",
    ("torvib", "campbell"): "torvib Campbell, 200 speeds",
    ("torvib", "modes-tree"): "torvib modes, tree (hub + branches of 10)",
    ("scipy", "modes-tree"): "scipy eigsh + eigs, tree",
    ("torvib", "modes-gearbox"): "torvib modes, twin-engine gearbox",
    ("scipy", "modes-gearbox"): "scipy eigsh + eigs, gearbox",
}
# one colour per model and task, solid for torvib, dashed for the scipy peer on the same model
colours = {"modes": "C0", "modes-gearbox": "C1", "modes-tree": "C2", "frf": "C3", "campbell": "C4"}
fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(11, 5))
for key, pts in sorted(series.items(), key=lambda kv: (list(colours).index(kv[0][1]) if kv[0][1] in colours else 9, kv[0][0] == "scipy")):
    pts.sort()
    n = [p[0] for p in pts]
    style = "--" if key[0] == "scipy" else "-"
    colour = colours.get(key[1])
    ax_t.loglog(n, [p[1] for p in pts], style, color=colour, marker="o", label=labels.get(key, " ".join(key)))
    ax_m.loglog(n, [p[2] for p in pts], style, color=colour, marker="o", label=labels.get(key, " ".join(key)))
ax_t.set_xlabel("DOFs (chain unless labelled)")
ax_t.set_ylabel("wall time, whole process [s]")
ax_m.set_xlabel("DOFs (chain unless labelled)")
ax_m.set_ylabel("peak resident memory [MB]")
for ax in (ax_t, ax_m):
    ax.grid(True, which="both", alpha=0.3)
handles, names = ax_t.get_legend_handles_labels()
fig.legend(handles, names, fontsize=8, loc="lower center", ncol=4, frameon=False)
fig.suptitle("torvib scaling against scipy (2-core shared VM; peers/scale/run.sh)")
fig.tight_layout(rect=(0, 0.12, 1, 1))
fig.savefig(dst)
print(f"wrote {dst}")
