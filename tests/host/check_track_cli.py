#!/usr/bin/env python3
"""`pavise simulate --perception stereo --export-measurements` then `pavise track`, checked without the library:
one JSON answer per measurement line, in order, with the fields the CLI promises; the landing estimate converges to
the true landing (found here from the exported true positions by fitting a parabola and intersecting it with the
protective sphere); the plan changes exactly where `action` says so; the final executed trajectory is sampled every
10 ms from the first motion's start, within the PR2's velocity limits, consistent with its velocities, ending at rest;
a malformed line gets a status and does not stop the stream.

usage: check_track_cli.py --pavise PATH --work DIR
"""
import argparse
import json
import math
import os
import subprocess
import sys

G = 9.81
STEP = 0.01
CENTRE, RADIUS = (-0.7, 0.0, 0.9), 1.56  # the default protective sphere (docs/landing.md)
VMAX = [1.0, 1.0, 1.5, 1.5, 1.5, 1.5, 1.123352]  # the PR2 arm's joint velocity limits [rad/s] (MoveIt's, docs/robot.md)


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd, stdin=None):
    p = subprocess.run(cmd, input=stdin, capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        fail(f"{' '.join(cmd)} exited {p.returncode}: {p.stderr}")
    return p.stdout


def true_landing(lines):
    """The parabola through the true positions (least squares on x, y linear and z quadratic with known g), then its
    first entry into the sphere by stepping and bisection."""
    t0 = lines[0]["t"]
    ts = [m["t"] - t0 for m in lines]
    ps = [m["true"] for m in lines]
    n = len(ts)
    mt = sum(ts) / n
    state = []
    for axis in range(3):
        ys = [p[axis] + (0.5 * G * t * t if axis == 2 else 0.0) for p, t in zip(ps, ts)]
        my = sum(ys) / n
        v = sum((t - mt) * (y - my) for t, y in zip(ts, ys)) / sum((t - mt) ** 2 for t in ts)
        state.append((my - v * mt, v))

    def pos(t):
        return [state[a][0] + state[a][1] * t - (0.5 * G * t * t if a == 2 else 0.0) for a in range(3)]

    def outside(t):
        return math.dist(pos(t), CENTRE) - RADIUS

    t = 0.0
    while outside(t) > 0.0:
        t += 1e-3
        if t > 5.0:
            fail("the true path never enters the sphere")
    a, b = t - 1e-3, t
    for _ in range(60):
        m = 0.5 * (a + b)
        (a, b) = (m, b) if outside(m) > 0.0 else (a, m)
    return t0 + b, pos(b)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pavise", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    stream = os.path.join(a.work, "measurements.jsonl")
    # Throw 2 of seed 1: on the cap; the whole flight is seen (detection range 30 m).
    run([a.pavise, "simulate", "--perception", "stereo", "--throws", "3", "--export-throw", "2", "--detection-range",
         "30", "--export-measurements", stream, "--quiet", "--no-verify"])
    lines = [json.loads(l) for l in open(stream) if l.strip()]
    if len(lines) < 20:
        fail(f"only {len(lines)} measurements exported")
    for k, m in enumerate(lines):
        if not all(f in m for f in ("t", "p", "cov", "now", "true")) or len(m["p"]) != 3 or len(m["cov"]) != 3:
            fail(f"exported line {k} malformed: {m}")
        if k and not m["t"] > lines[k - 1]["t"]:
            fail("exported capture times not increasing")
    landing_time, landing_point = true_landing(lines)

    # A malformed line in the middle: answered with a status, the rest still processed.
    text = "".join(json.dumps(m) + "\n" for m in lines[:10]) + "{not json\n" + "".join(
        json.dumps(m) + "\n" for m in lines[10:])
    out = [json.loads(l) for l in run([a.pavise, "track"], stdin=text).splitlines() if l.strip()]
    updates, end = out[:-1], out[-1]
    if len(updates) != len(lines) + 1:
        fail(f"{len(updates)} answers for {len(lines) + 1} lines")
    if updates[10]["status"] != "invalid_input" or "message" not in updates[10]:
        fail(f"the malformed line got {updates[10]}")
    updates = updates[:10] + updates[11:]
    changes, worst_late = 0, None
    for m, u in zip(lines, updates):
        for f in ("status", "filter_status", "action", "plan_status", "phase", "plan_changed", "update_us", "landing",
                  "estimate", "replans"):
            if f not in u:
                fail(f"answer {u} lacks {f}")
        if u["t"] != m["t"] or u["now"] != m["now"]:
            fail(f"answer out of order: {u['t']} for {m['t']}")
        if not (isinstance(u["update_us"], (int, float)) and u["update_us"] >= 0.0):
            fail(f"update_us {u['update_us']}")
        if u["plan_changed"] != (u["action"] in ("started", "replanned")):
            fail(f"plan_changed {u['plan_changed']} with action {u['action']}")
        changes += u["plan_changed"]
        lnd = u["landing"]
        if lnd["status"] == "ok" and "tangent_std" in lnd:
            if not lnd["tangent_std"][0] >= lnd["tangent_std"][1] >= 0.0:
                fail(f"tangent_std {lnd['tangent_std']}")
    last = updates[-1]["landing"]
    if last["status"] != "ok":
        fail(f"the last landing estimate has status {last['status']}")
    err = math.dist(last["point"], landing_point)
    sigma = math.sqrt(sum(last["point_covariance"][k][k] for k in range(3)))
    if not err <= max(5.0 * sigma, 0.01):
        fail(f"the last landing estimate is {err:.4f} m from the true landing (predicted sigma {sigma:.4f} m)")
    if abs(last["time"] - landing_time) > max(5.0 * last["time_std"], 2e-3):
        fail(f"landing time {last['time']} vs true {landing_time}")
    first = next(u for u in updates if u["landing"]["status"] == "ok" and "point" in u["landing"])
    if not math.dist(first["landing"]["point"], landing_point) >= err:
        fail("the estimate did not improve from the first landing estimate to the last")

    # The executed trajectory.
    samples, motions = end["samples"], end["motions"]
    if len(motions) != changes or end["replans"] != changes - 1:
        fail(f"{len(motions)} motions and {end['replans']} replans for {changes} plan changes")
    if not samples:
        fail("no samples although the plan changed")
    t0 = motions[0]["start"]
    for k, s in enumerate(samples[:-1]):
        if abs(s["t"] - (t0 + k * STEP)) > 1e-12 or len(s["q"]) != 7:
            fail(f"sample {k} at {s['t']}")
    t_end = motions[-1]["start"] + motions[-1]["duration"]
    if abs(samples[-1]["t"] - t_end) > 1e-12 or any(abs(v) > 1e-9 for v in samples[-1]["qd"]):
        fail(f"the last sample {samples[-1]} is not the final goal at rest at {t_end}")
    if samples[0]["q"] != end["home"] or any(v != 0.0 for v in samples[0]["qd"]):
        fail("the executed trajectory does not start at home at rest")
    worst = 0.0
    for s, n in zip(samples, samples[1:]):
        dt = n["t"] - s["t"]
        for j in range(7):
            if abs(n["q"][j] - s["q"][j]) > VMAX[j] * dt + 1e-9:
                fail(f"joint {j} moves faster than its limit at t = {s['t']}")
            worst = max(worst, abs(n["q"][j] - s["q"][j] - 0.5 * (s["qd"][j] + n["qd"][j]) * dt))
    if worst > 10.0 * STEP * STEP / 4 + 1e-9:
        fail(f"positions and velocities disagree by {worst} rad")
    print(f"ok: {len(lines)} measurements, {changes} plan changes, landing error {err * 1e3:.1f} mm "
          f"(sigma {sigma * 1e3:.1f} mm), {len(samples)} samples, max update {max(u['update_us'] for u in updates):.0f} us")


if __name__ == "__main__":
    main()
