#!/usr/bin/env python3
"""`pavise plan` and `pavise replan` end to end, checked without the library: plan a throw, take the arm's state
from the middle of the printed `samples`, replan from there for a second estimate of the object (read from a file
and from stdin), and check what is printed: one answer per line in order, the transition starting exactly at the
given state, samples every 10 ms ending at the goal at rest, positions consistent with the printed velocities,
and statuses for bad lines (malformed JSON, a velocity beyond the limits).

usage: check_replan_cli.py --pavise PATH --work DIR
"""
import argparse
import json
import math
import os
import subprocess
import sys

STEP = 0.01  # [s] the CLI's sample step
G = 9.81     # [m/s^2]
THROW = [7.8, -1.6, 0.4, -5.6, 1.1, 6.6]  # the README's throw: plans with status ok on the default table


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd, stdin=None):
    p = subprocess.run(cmd, input=stdin, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        fail(f"{' '.join(cmd)} exited {p.returncode}: {p.stderr}")
    return [json.loads(line) for line in p.stdout.splitlines() if line.strip()]


def check_samples(name, samples, q0, qd0, goal, duration, end_tolerance):
    if not samples:
        fail(f"{name}: no samples")
    for k, s in enumerate(samples[:-1]):
        if s["t"] != k * STEP:
            fail(f"{name}: sample {k} at t = {s['t']!r}, expected {k * STEP!r}")
    last = samples[-1]
    if last["t"] != duration or (len(samples) > 1 and not 0 < duration - samples[-2]["t"] <= STEP + 1e-12):
        fail(f"{name}: last sample at {last['t']!r}, duration {duration!r}")
    if samples[0]["q"] != q0 or samples[0]["qd"] != qd0:
        fail(f"{name}: first sample {samples[0]} is not the start ({q0}, {qd0})")
    if any(abs(v) > end_tolerance for v in last["qd"]) or any(abs(a - b) > 1e-12 for a, b in zip(last["q"], goal)):
        fail(f"{name}: last sample {last} is not the goal {goal} at rest")
    # Piecewise-constant accelerations: the trapezoid rule is exact within a phase and off by at most
    # a dt^2 / 4 across a phase change (a <= 10 rad/s^2 for the PR2 arm).
    worst = 0.0
    for a, b in zip(samples, samples[1:]):
        dt = b["t"] - a["t"]
        for j in range(7):
            worst = max(worst, abs(b["q"][j] - a["q"][j] - 0.5 * (a["qd"][j] + b["qd"][j]) * dt))
    if worst > 10.0 * STEP * STEP / 4:
        fail(f"{name}: positions and velocities disagree by {worst} rad")
    return worst


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pavise", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)

    # 1. pavise plan prints the whole trajectory as samples, from home at rest to the goal at rest.
    plan = run([a.pavise, "plan"] + [str(x) for x in THROW])[0]
    if plan["status"] != "ok":
        fail(f"plan: status {plan['status']}")
    home = plan["waypoints"][0]
    # (the timing law's last sample is at rest up to rounding; a replan's transition ends exactly at rest)
    check_samples("plan", plan["samples"], home, [0.0] * 7, plan["goal"]["q"], plan["execution_time"], 1e-12)

    # 2. The arm's state halfway through that motion; the object then, its velocity changed by (0.2, -0.1, 0.1).
    mid = plan["samples"][len(plan["samples"]) // 2]
    t = mid["t"]
    p = [THROW[0] + THROW[3] * t, THROW[1] + THROW[4] * t, THROW[2] + THROW[5] * t - 0.5 * G * t * t]
    v = [THROW[3] + 0.2, THROW[4] - 0.1, THROW[5] - G * t + 0.1]
    if max(abs(x) for x in mid["qd"]) < 0.05:
        fail("the middle of the plan is not a moving state")
    good = {"q": mid["q"], "qd": mid["qd"], "p": p, "v": v}
    rest = {"q": home, "qd": [0.0] * 7, "p": THROW[:3], "v": THROW[3:]}
    too_fast = dict(good, qd=[100.0] + mid["qd"][1:])
    lines = [json.dumps(good), json.dumps(rest), "{not json", json.dumps(too_fast), json.dumps({"q": [0] * 6})]
    path = os.path.join(a.work, "replan_input.jsonl")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    out = run([a.pavise, "replan", "--input", path])
    if len(out) != len(lines):
        fail(f"replan: {len(out)} answers for {len(lines)} lines")
    for k, (r, src) in enumerate([(out[0], good), (out[1], rest)]):
        if r["status"] not in ("ok", "late"):
            fail(f"replan line {k + 1}: status {r['status']} ({r.get('message')})")
        if r["start"]["q"] != src["q"] or r["start"]["qd"] != src["qd"]:
            fail(f"replan line {k + 1}: start {r['start']} is not the given state")
        check_samples(f"replan line {k + 1}", r["samples"], src["q"], src["qd"], r["goal"]["q"], r["times"][1], 0.0)
        if abs(r["execution_time"] - (r["splice_time"] + r["times"][1])) > 1e-12:
            fail(f"replan line {k + 1}: execution_time {r['execution_time']} != splice + duration")
    for k in (2, 4):
        if out[k]["status"] != "invalid_input" or f"line {k + 1}" not in out[k]["message"]:
            fail(f"replan line {k + 1}: {out[k]}")
    if out[3]["status"] != "invalid_input" or out[3]["samples"]:
        fail(f"replan line 4 (velocity beyond the limit): {out[3]}")

    # 3. The same from stdin, with a reaction latency: the given state is where the new motion takes over, so the
    # same motions, their times shifted by the latency (a status may turn from ok to late).
    piped = run([a.pavise, "replan", "--latency", "0.02"], stdin="\n".join(lines) + "\n")
    if len(piped) != len(out):
        fail("replan from stdin: another number of answers")
    for x, y in zip(out, piped):
        if x.get("samples") != y.get("samples"):
            fail("replan from stdin: another answer")
    if abs(piped[0]["execution_time"] - (out[0]["execution_time"] + 0.02)) > 1e-12:
        fail("replan --latency: execution time not shifted by the latency")
    print(f"pavise plan: {len(plan['samples'])} samples; pavise replan: {out[0]['status']} from a moving state "
          f"({len(out[0]['samples'])} samples), {out[1]['status']} from rest; bad lines answered invalid_input")


if __name__ == "__main__":
    main()
