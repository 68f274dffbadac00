#!/usr/bin/env python3
"""Run the emulated firmware test image under qemu-system-arm (mps2-an500, Cortex-M7) and check what it printed.

  run_qemu_batch.py --out DIR --run --qemu qemu-system-arm --image pavise_firmware_qemu.elf
                    --reference pavise_fw_reference [--icount-shift 6] [--perturb] [--stack-self-test] [--only SECTION]
  run_qemu_batch.py --out DIR --check digest|instructions|stack[,...] [--max-plan-instructions N] [--report FILE]

--run runs the x86-64 reference program and the image and saves both outputs in DIR; --check evaluates the saved
outputs (both in one call is fine):
  digest        the image's digest of every output bit must equal the reference's. On a mismatch both programs are
                rerun with --dump=SECTION (needs --qemu/--image/--reference) and the differences are classified:
                which recorded values differ (doubles, statuses, keys, counts), by how many units in the last place.
  instructions  QEMU's -icount advances the virtual clock 2^shift ns per guest instruction; the image reads SysTick,
                which QEMU clocks from the board's 25 MHz SYSCLK, so one instruction is 0.025 * 2^shift ticks (1.6
                at shift 6: counts exact to one instruction). The measurement's own cost (the "empty" interval) is
                subtracted. Per call: p50, p99, max; the counted worst case of plan_block; 480 MHz over a range of
                cycles per instruction. Instructions are not cycles. With --max-plan-instructions: the bar.
  stack         the high-water mark of the whole call chain in every section must stay within the reserve.
"""
import argparse
import json
import os
import subprocess
import sys

SYSCLK_HZ = 25_000_000  # QEMU's MPS2 SYSCLK (hw/arm/mps2.c): SysTick's processor clock
CPU_HZ = 480e6          # the target part's core clock (STM32H7-class Cortex-M7)
CPI_RANGE = (0.5, 1.0, 2.0, 3.0)  # cycles per instruction, a stated range (not measured): dual issue at best;
                                  # flash wait states, FP divide/square root and cache misses at worst
OPS = ("validate_table", "check_table_integrity", "predict_landing", "ik_selected", "table_lookup", "greedy_walk",
       "time_path", "plan_block", "replan", "blocker_update")
KIND = {0: "§IV protocol", 1: "aimed at an extra goal state", 2: "aimed at a longest-chain state"}


def run(cmd, timeout):
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return 124, "", f"timed out after {timeout} s: {' '.join(cmd)}\n"
    except OSError as e:
        return 127, "", f"cannot run {cmd[0]}: {e} (Debian package qemu-system-arm for the emulator)\n"
    return p.returncode, p.stdout, p.stderr


def image_args(a):
    return (["--perturb"] if a.perturb else []) + (["--stack-self-test"] if a.stack_self_test else []) + \
           ([f"--only={a.only}"] if a.only else [])


def qemu_cmd(a, extra):
    semihosting = "enable=on,target=native,arg=pavise_firmware_qemu" + "".join(f",arg={x}" for x in extra)
    return [a.qemu, "-machine", "mps2-an500", "-display", "none", "-monitor", "none", "-serial", "null",
            "-icount", f"shift={a.icount_shift},align=off,sleep=off", "-semihosting-config", semihosting,
            "-kernel", a.image]


def reference_cmd(a, extra):
    return [a.reference] + [x for x in extra if x.startswith("--only") or x.startswith("--dump")]


def do_run(a):
    os.makedirs(a.out, exist_ok=True)
    extra = image_args(a)
    rc_ref, ref, ref_err = run(reference_cmd(a, extra), a.timeout)
    rc_img, out, err = run(qemu_cmd(a, extra), a.timeout)
    image = out + err  # semihosting output arrives on QEMU's stderr
    with open(os.path.join(a.out, "reference.txt"), "w") as f:
        f.write(ref)
    with open(os.path.join(a.out, "image.txt"), "w") as f:
        f.write(image)
    with open(os.path.join(a.out, "run.json"), "w") as f:
        json.dump({"reference_rc": rc_ref, "image_rc": rc_img, "icount_shift": a.icount_shift,
                   "qemu": qemu_cmd(a, extra), "args": extra}, f, indent=1)
    for l in image.splitlines():
        if l.startswith(("FAULT", "ASSERT", "startup", "done", "calibration", "bounds")) or "timed out" in l:
            print("image:", l)
    problems = []
    if rc_ref != 0:
        problems.append(f"the x86-64 reference program failed ({rc_ref}): {ref_err.strip()}")
    if rc_img != 0:
        problems.append(f"the image stopped with status {rc_img} (fault, assertion, start-up check, NaN, clock "
                        f"overrun or no emulator)")
    return problems


def load(a):
    with open(os.path.join(a.out, "reference.txt")) as f:
        ref = f.read()
    with open(os.path.join(a.out, "image.txt")) as f:
        image = f.read()
    with open(os.path.join(a.out, "run.json")) as f:
        meta = json.load(f)
    return ref, image, meta


def digest_lines(text):
    return [l for l in text.splitlines()
            if l.startswith("pavise firmware batch digest") or l.startswith("section ") or l.startswith("total ")]


def ulps(a_hex, b_hex):
    a, b = int(a_hex, 16), int(b_hex, 16)
    if (a >> 63) != (b >> 63):
        return None
    return abs(a - b)


def classify(a, section, extra):
    """Reruns both sides with --dump=section; summarises which values differ and by how much."""
    _, ref, _ = run(reference_cmd(a, extra + [f"--dump={section}"]), a.timeout)
    _, out, err = run(qemu_cmd(a, extra + [f"--dump={section}"]), a.timeout)
    for side, text in (("reference", ref), ("image", out + err)):
        with open(os.path.join(a.out, f"dump_{section}.{side}.txt"), "w") as f:
            f.write(text)
    rv = [l.split() for l in ref.splitlines() if l.startswith(f"  {section} #")]
    tv = [l.split() for l in (out + err).splitlines() if l.startswith(f"  {section} #")]
    if len(rv) != len(tv):
        print(f"  {section}: {len(rv)} vs {len(tv)} recorded values: the runs took different paths")
    item, items, discrete, cur = {}, {}, set(), -1
    for k, r in enumerate(rv):  # every item starts with its number (tag n)
        if r[2] == "n":
            cur = int(r[3], 16)
        item[k] = cur
    diff = [(k, r, t) for k, (r, t) in enumerate(zip(rv, tv)) if r[3] != t[3]]
    by_tag = {}
    for k, r, _ in diff:
        by_tag[r[2]] = by_tag.get(r[2], 0) + 1
        items[item.get(k, -1)] = True
        if r[2] != "d":
            discrete.add(item.get(k, -1))
    worst = [u for _, r, t in diff if r[2] == "d" for u in [ulps(r[3], t[3])] if u is not None]
    names = {"d": "doubles", "s": "statuses", "k": "lattice keys", "u": "counts/indices", "b": "flags"}
    print(f"  {section}: {len(diff)} of {len(rv)} recorded values differ, in {len(items)} batch items (" +
          ", ".join(f"{n} {names.get(t, t)}" for t, n in sorted(by_tag.items())) + ")")
    if worst:
        hist = [sum(1 for u in worst if u <= b) for b in (1, 4, 64)]
        print(f"    doubles: {hist[0]} differ by 1 unit in the last place, {hist[1]} by <= 4, {hist[2]} by <= 64, "
              f"{len(worst) - hist[2]} by more")
    if discrete:
        print(f"    items whose discrete outputs differ (status, keys, counts: different decisions): "
              f"{' '.join(str(i) for i in sorted(discrete)[:40])}")
    for _, r, t in diff[:4]:  # the first few
        print(f"    #{r[1][1:]} {r[2]} (item {item.get(int(r[1][1:]), '?')}): x86-64 {r[3]}  Cortex-M7 {t[3]}")


def check_digest(a, ref, image, meta):
    ref_d, img_d = digest_lines(ref), digest_lines(image)
    print("x86-64 reference digest:\n  " + "\n  ".join(ref_d))
    print("Cortex-M7 (QEMU) digest:\n  " + "\n  ".join(img_d))
    if ref_d and ref_d == img_d:
        print("DIGEST MATCH: the emulated Cortex-M7 computes the same bits as x86-64")
        return []
    bad = [l.split()[1] for l in ref_d if l.startswith("section ") and l not in img_d]
    print(f"sections that differ: {' '.join(bad) if bad else '(no digest from the image)'}")
    if bad and a.qemu and a.image and a.reference:
        dumped = []
        for s in bad:
            s = "plan" if s == "timing" else s  # the plan section records both
            if s not in dumped:
                classify(a, s, meta.get("args", []))
                dumped.append(s)
        print(f"  (full dumps: {a.out}/dump_<section>.{{reference,image}}.txt)")
    return ["DIGEST MISMATCH: the emulated Cortex-M7 and x86-64 disagree"]


def percentile(values, q):
    v = sorted(values)
    return v[min(len(v) - 1, int(q * (len(v) - 1) + 0.5))]


def check_instructions(a, image, meta, report):
    shift = meta["icount_shift"]
    tpi = SYSCLK_HZ * (2 ** shift) * 1e-9  # SysTick ticks per instruction
    lines = image.splitlines()
    samples = {}
    for l in lines:
        f = l.split()
        if len(f) == 5 and f[0] == "count":
            samples.setdefault(f[1], []).append((int(f[2]), int(f[3]), int(f[4])))
    failures = []
    for l in lines:
        if l.startswith("calibration"):
            kv = dict(x.split("=") for x in l.split()[1:])
            ratio = int(kv["loop_ticks"]) / int(kv["loop_instructions"])
            if abs(ratio / tpi - 1.0) > 0.01:
                failures.append(f"calibration: {ratio:.4f} ticks per instruction, expected {tpi:.4f}")
    empty = [t for _, t, _ in samples.get("empty", [])]
    overhead = min(empty) if empty else 0
    report.append(f"Instructions per call on the emulated Cortex-M7 (QEMU -icount shift={shift}: {tpi:g} SysTick "
                  f"ticks per instruction; the measurement's own {overhead / tpi:.0f} instructions subtracted). "
                  f"Instructions are not cycles.")
    report.append("")
    report.append("| call | calls | p50 | p99 | max | max at batch item |")
    report.append("|---|---|---|---|---|---|")
    stats = {}
    for op in OPS:
        s = samples.get(op, [])
        if not s:
            continue
        instr = [((max(0, t - overhead)) / tpi, i, w) for i, t, w in s]
        worst = max(instr)
        stats[op] = {"p50": percentile([x for x, _, _ in instr], 0.5), "p99": percentile([x for x, _, _ in instr], 0.99),
                     "max": worst[0], "at": worst[1], "work": worst[2], "all": instr}
        st = stats[op]
        report.append(f"| {op} | {len(instr)} | {st['p50']:,.0f} | {st['p99']:,.0f} | {st['max']:,.0f} | {st['at']} |")
    kinds = {}
    for l in lines:
        f = l.split()
        if len(f) == 4 and f[0] == "item":
            kinds[int(f[1])] = (int(f[2]), int(f[3]))
    if "plan_block" in stats and kinds:
        report.append("")
        report.append("plan_block by kind of throw and options:")
        report.append("")
        report.append("| throws | options | calls | p50 | max | IK calls at max |")
        report.append("|---|---|---|---|---|---|")
        groups = {}
        for x, i, w in stats["plan_block"]["all"]:
            groups.setdefault(kinds.get(i, (-1, -1)), []).append((x, w))
        for (kind, opt), v in sorted(groups.items()):
            names = []
            names.append("first candidate" if opt & 1 else "earliest arrival")
            names.append("paper's path" if opt & 2 else "direct segments")
            xs = [x for x, _ in v]
            report.append(f"| {KIND.get(kind, kind)} | {', '.join(names)} | {len(v)} | {percentile(xs, 0.5):,.0f} | "
                          f"{max(v)[0]:,.0f} | {max(v)[1]} |")
    bounds = {}
    for l in lines:
        if l.startswith("bounds"):
            bounds = {k: int(v) for k, v in (x.split("=") for x in l.split()[1:])}
    report.append("")
    if "plan_block" in stats:
        pb = stats["plan_block"]
        report.append(f"plan_block worst on the batch: {pb['max']:,.0f} instructions (batch item {pb['at']}, "
                      f"{pb['work']} IK calls).")
        # The product calls plan_block with PlanOptions{} (earliest arrival, direct segments): the bar applies to
        # those calls; the others (the paper's path and choice rule, kept for comparison) are reported beside it.
        product = [(x, i, w) for x, i, w in pb["all"] if kinds.get(i, (0, 0))[1] == 0]
        if product:
            pm = max(product)
            report.append(f"plan_block with the product's options (PlanOptions{{}}: earliest arrival, direct "
                          f"segments), {len(product)} calls: p50 {percentile([x for x, _, _ in product], 0.5):,.0f}, "
                          f"max {pm[0]:,.0f} instructions (batch item {pm[1]}, {pm[2]} IK calls).")
            if a.max_plan_instructions:
                met = pm[0] <= a.max_plan_instructions
                report.append(f"Bar: max instructions per plan_block (product options) <= "
                              f"{a.max_plan_instructions:,}: {'met' if met else 'MISSED'}; with the paper's path "
                              f"(direct_segments = false) and earliest arrival up to {pb['max']:,.0f}.")
                if not met:
                    failures.append(f"BAR MISSED: plan_block took up to {pm[0]:,.0f} instructions "
                                    f"(bar {a.max_plan_instructions:,})")
    if "replan" in stats:
        rp = stats["replan"]
        per_sample = max((x / w for x, _, w in rp["all"] if w > 0), default=0.0)
        report.append(f"replan (Planner::replan from a moving arm, after a plan of the same throw), {len(rp['all'])} "
                      f"calls: p50 {rp['p50']:,.0f}, p99 {rp['p99']:,.0f}, max {rp['max']:,.0f} instructions (call "
                      f"{rp['at']}, {rp['work']} motion-check samples); the most instructions per motion-check sample "
                      f"of any call (everything else included): {per_sample:,.0f}.")
    if "blocker_update" in stats:
        bu = stats["blocker_update"]
        quiet = [x for x, _, w in bu["all"] if w == 0]  # no plan or replan: the filter and the landing estimate
        busy = [x for x, _, w in bu["all"] if w > 0]
        stats["blocker_quiet"] = {"max": max(quiet, default=0.0)}
        report.append(f"blocker_update (Blocker::update on one measurement of a recorded stereo stream), "
                      f"{len(bu['all'])} calls: p50 {bu['p50']:,.0f}, p99 {bu['p99']:,.0f}, max {bu['max']:,.0f} "
                      f"instructions (update {bu['at']}, {bu['work']} plan/replan); the {len(quiet)} updates that ran "
                      f"no plan or replan (filter + landing estimate alone): max {max(quiet, default=0.0):,.0f}; the "
                      f"{len(busy)} that ran one: p50 {percentile(busy, 0.5) if busy else 0.0:,.0f}.")
    steps = [x / w for x, _, w in stats.get("greedy_walk", {}).get("all", []) if w > 0]
    if steps and bounds and all(k in stats for k in ("predict_landing", "ik_selected", "table_lookup", "time_path")):
        c, chain = bounds["candidates"], bounds["max_chain"]
        step = max(steps)
        worst = (stats["predict_landing"]["max"] + c * stats["table_lookup"]["max"] +
                 c * (2 + chain) * stats["ik_selected"]["max"] + c * chain * step + c * stats["time_path"]["max"])
        stats["bound"] = {"max": worst}
        report.append(f"Counted worst case of one plan_block: the work bound of docs/planner.md (1 landing; {c} "
                      f"candidates x (1 lookup + {2 + chain} IK calls + {chain} greedy steps + 1 timing)), each "
                      f"operation at the largest count measured for it on the batch (a greedy step at {step:,.0f}, "
                      f"the costliest walk per step): {worst:,.0f} instructions, "
                      f"{worst / stats['plan_block']['max']:.1f} x the batch's worst plan_block. An estimate from "
                      f"measured maxima, not a proof: candidate enumeration and path assembly are not counted "
                      f"separately, and an operation may cost more on inputs the batch lacks.")
    report.append("")
    report.append("At 480 MHz; instructions are not cycles, so the cycles per instruction (CPI) are a stated range:")
    report.append("")
    report.append("| figure | instructions | " + " | ".join(f"CPI {c:g}" for c in CPI_RANGE) + " |")
    report.append("|---|---|" + "---|" * len(CPI_RANGE))
    for name, (op, key) in (("plan_block p50", ("plan_block", "p50")), ("plan_block max", ("plan_block", "max")),
                            ("plan_block counted worst case", ("bound", "max")),
                            ("predict_landing max", ("predict_landing", "max")),
                            ("ik_selected max", ("ik_selected", "max")), ("replan p50", ("replan", "p50")),
                            ("replan max", ("replan", "max")), ("blocker_update p50", ("blocker_update", "p50")),
                            ("blocker_update max", ("blocker_update", "max")),
                            ("blocker_update max without a plan or replan", ("blocker_quiet", "max"))):
        if op in stats:
            n = stats[op][key]
            report.append(f"| {name} | {n:,.0f} | " +
                          " | ".join(f"{n * c / CPU_HZ * 1e3:,.3f} ms" for c in CPI_RANGE) + " |")
    if not stats:
        failures.append("no instruction counts from the image")
    return failures


def check_stack(image, report):
    failures = []
    report.append("")
    report.append("| section | stack high-water of the whole call chain [B] | depth at the section's calls [B] | "
                  "reserve [B] |")
    report.append("|---|---|---|---|")
    seen = False
    for l in image.splitlines():
        if not l.startswith("stack "):
            continue
        seen = True
        f = l.split()
        kv = dict(x.split("=") for x in f[2:] if "=" in x)
        hw, reserve = int(kv["high_water"]), int(kv["reserve"])
        report.append(f"| {f[1]} | {hw:,} | {int(kv['call_site']):,} | {reserve:,} |")
        if hw > reserve or "GUARD_OVERRUN" in f:
            failures.append(f"STACK OVER RESERVE: {f[1]} reached {hw} B of the {reserve} B reserve" +
                            (" and overran the guard band" if "GUARD_OVERRUN" in f else ""))
    if not seen:
        failures.append("no stack measurement from the image")
    return failures


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True, help="directory for the saved outputs")
    ap.add_argument("--run", action="store_true")
    ap.add_argument("--check", default="", help="comma-separated: digest, instructions, stack")
    ap.add_argument("--qemu")
    ap.add_argument("--image")
    ap.add_argument("--reference")
    ap.add_argument("--icount-shift", type=int, default=6)
    ap.add_argument("--timeout", type=int, default=900)
    ap.add_argument("--perturb", action="store_true", help="flip one bit of the image's output (self-test)")
    ap.add_argument("--stack-self-test", action="store_true", help="burn more than the reserve once (self-test)")
    ap.add_argument("--only", help="run only this section of the batch")
    ap.add_argument("--max-plan-instructions", type=int, default=0, help="the bar: fail above it (0: none)")
    ap.add_argument("--report", help="write the instruction and stack tables as Markdown here")
    a = ap.parse_args()
    failures = []
    if a.run:
        if not (a.qemu and a.image and a.reference):
            ap.error("--run needs --qemu, --image and --reference")
        failures += do_run(a)
    checks = [c for c in a.check.split(",") if c]
    if checks:
        ref, image, meta = load(a)
        report = []
        if "digest" in checks:
            failures += check_digest(a, ref, image, meta)
        if "instructions" in checks:
            failures += check_instructions(a, image, meta, report)
        if "stack" in checks:
            failures += check_stack(image, report)
        print("\n".join(report))
        if a.report:
            with open(a.report, "w") as fh:
                fh.write("\n".join(report) + "\n")
    for f in failures:
        print(f)
    print("run_qemu_batch: " + ("FAILED" if failures else "OK"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
