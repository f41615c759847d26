#!/usr/bin/env python3
"""Per task, over the points whose 10 s walk is periodic: Spearman(torque term, cost) and
Spearman(return, cost); the median over the tasks, per scale.
Usage: python3 data/studies/reward_vs_cost/per_task.py data/studies/reward_vs_cost/through_lip.csv"""
import csv
import sys


def ranks(v):
    order = sorted(range(len(v)), key=lambda i: v[i])
    r = [0.0] * len(v)
    for pos, i in enumerate(order):
        r[i] = float(pos)
    return r


def spearman(a, b):
    ra, rb = ranks(a), ranks(b)
    n = len(a)
    ma, mb = sum(ra) / n, sum(rb) / n
    c = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    va = sum((x - ma) ** 2 for x in ra)
    vb = sum((y - mb) ** 2 for y in rb)
    return c / (va * vb) ** 0.5


rows = list(csv.DictReader(open(sys.argv[1])))
for scale in sorted({r["scale"] for r in rows if r["point"] != "0"}, key=float):
    torque, ret = [], []
    for task in sorted({r["task"] for r in rows}):
        pts = [r for r in rows if r["scale"] == scale and r["task"] == task and r["periodic_10s"] == "1" and r["fell"] == "0"]
        if len(pts) > 4:
            cost = [float(r["cost_10s"]) for r in pts]
            torque.append(spearman([float(r["torque_term"]) for r in pts], cost))
            ret.append(spearman([float(r["return"]) for r in pts], cost))
    med = lambda v: sorted(v)[len(v) // 2]
    print(f"scale {scale}: Spearman(torque term, cost) {med(torque):+.3f}, Spearman(return, cost) {med(ret):+.3f} "
          f"(median over {len(torque)} tasks)")
