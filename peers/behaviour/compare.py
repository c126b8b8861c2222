#!/usr/bin/env python3
"""Compare two recordings of peers/behaviour/record.sh: every number of every JSON file to a relative tolerance.

usage: compare.py BEFORE_DIR AFTER_DIR [--rtol 1e-12]

A number a (before) and b (after) agree when |a - b| <= rtol * max(|a|, |b|, scale), where scale is the largest
magnitude of the list the number sits in (so a 1e-20 entry beside 1e3 entries is judged against 1e3: rounding of
a near-zero entry is not a change). Prints each file's worst relative change and every difference beyond rtol,
with its JSON path; exits 1 if any differs or a file or key is missing on one side.
"""
import json
import math
import os
import sys


def walk(a, b, path, scale, out):
    if isinstance(a, bool) or isinstance(b, bool) or not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
        if type(a) is not type(b) and not (isinstance(a, (int, float)) and isinstance(b, (int, float))):
            out.append((math.inf, path, a, b))
        elif isinstance(a, dict):
            for k in sorted(set(a) | set(b)):
                if k not in a or k not in b:
                    out.append((math.inf, f"{path}.{k}", a.get(k, "<missing>"), b.get(k, "<missing>")))
                else:
                    walk(a[k], b[k], f"{path}.{k}", 0.0, out)
        elif isinstance(a, list):
            if len(a) != len(b):
                out.append((math.inf, f"{path}[len]", len(a), len(b)))
                return
            nums = [abs(x) for x in a + b if isinstance(x, (int, float)) and not isinstance(x, bool)]
            s = max(nums) if nums else 0.0
            for i, (x, y) in enumerate(zip(a, b)):
                walk(x, y, f"{path}[{i}]", s, out)
        elif a != b:
            out.append((math.inf, path, a, b))
        return
    den = max(abs(a), abs(b), scale)
    rel = 0.0 if den == 0 else abs(a - b) / den
    out.append((rel, path, a, b))


def main():
    args = sys.argv[1:]
    rtol = 1e-12
    if "--rtol" in args:
        i = args.index("--rtol")
        rtol = float(args[i + 1])
        del args[i : i + 2]
    before, after = args
    bad = 0
    names = sorted(set(f for f in os.listdir(before) if f.endswith(".json")) | set(f for f in os.listdir(after) if f.endswith(".json")))
    for name in names:
        pa, pb = os.path.join(before, name), os.path.join(after, name)
        if not (os.path.exists(pa) and os.path.exists(pb)):
            print(f"{name}: only in {'before' if os.path.exists(pa) else 'after'}")
            bad += 1
            continue
        with open(pa) as fa, open(pb) as fb:
            ta, tb = fa.read(), fb.read()
        if not ta.strip() or not tb.strip():
            print(f"{name}: empty on one side")
            bad += int(ta.strip() != tb.strip())
            continue
        out = []
        walk(json.loads(ta), json.loads(tb), "", 0.0, out)
        # timing and statistics fields are not results
        out = [o for o in out if not any(w in o[1] for w in ("elapsed", "wall", "seconds_", "time_s", "stats"))]
        worst = max((o[0] for o in out), default=0.0)
        diffs = [o for o in out if o[0] > rtol]
        print(f"{name}: worst relative change {worst:.2e}, {len(diffs)} beyond {rtol:g}")
        for rel, path, a, b in diffs[:20]:
            print(f"    {path}: {a} -> {b} ({rel:.2e})")
        bad += bool(diffs)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
