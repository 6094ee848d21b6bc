#!/usr/bin/env python3
"""Paired timing of two `linesample` binaries: is NEW slower than OLD?

    scripts/bench-against.py OLD_BIN NEW_BIN [--scenes S,...] [--methods M,...]
                             [--rounds N] [--threads T]

Each round runs `bench --runs 1 --no-rmse --json` of both binaries on the same scenes and
methods, the order alternating from round to round so that drift on a shared machine falls
on both alike; the ratio NEW/OLD of each (scene, method) is taken per round and the median
of those ratios reported, with its range. Timed renders are whole `render()` calls (scene
setup included), one warm-up each, as `linesample bench` does.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile


def bench(binary, scenes, methods, threads, out):
    cmd = [binary, "bench", "--scenes", scenes, "--methods", methods, "--runs", "1",
           "--threads", threads, "--no-rmse", "--json", out]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        data = json.load(f)
    return {(r["case"], r["method"], r["threads"]): r["median_s"] for r in data["results"]}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--scenes", default="starburst-2048,comb-2048,random1e5-2048")
    p.add_argument("--methods", default="line,line:corrected,regular")
    p.add_argument("--rounds", type=int, default=11)
    p.add_argument("--threads", default="1")
    a = p.parse_args()
    ratios = {}
    times = {"old": {}, "new": {}}
    with tempfile.TemporaryDirectory() as d:
        for k in range(a.rounds):
            order = [("old", a.old), ("new", a.new)]
            if k % 2:
                order.reverse()
            got = {}
            for name, binary in order:
                got[name] = bench(binary, a.scenes, a.methods, a.threads,
                                  os.path.join(d, f"{name}.json"))
            for key, t_new in got["new"].items():
                t_old = got["old"][key]
                ratios.setdefault(key, []).append(t_new / t_old)
                times["old"].setdefault(key, []).append(t_old)
                times["new"].setdefault(key, []).append(t_new)
            print(f"round {k + 1}/{a.rounds} done", file=sys.stderr)
    print(f"# {a.rounds} paired rounds, {a.threads} thread(s); NEW/OLD of median seconds per round")
    print("| case | method | old s | new s | new/old (median) | range |")
    print("|---|---|---:|---:|---:|---|")
    for key in sorted(ratios):
        case, method, _ = key
        r = ratios[key]
        print(f"| {case} | {method} | {statistics.median(times['old'][key]):.4f} | "
              f"{statistics.median(times['new'][key]):.4f} | {statistics.median(r):.3f} | "
              f"{min(r):.3f}–{max(r):.3f} |")


if __name__ == "__main__":
    main()
