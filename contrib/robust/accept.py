#!/usr/bin/env python3
"""Issue 29's acceptance run: plans with and without time buffers, verified and simulated.

For the embedded scenario and FIELDS generated fields (`datamule generate --nodes 40
--obstacles 15 --seed S`, S = 1..FIELDS), both presets, k = 2..5:

1. plan without tolerances and with `--start-delay-tolerance 1 --speed-tolerance 1` (every plan
   is checked by the independent verifier before it is written; `datamule verify` again here);
2. `simulate --policy resync --runs RUNS --start-delay 1 --speed-error 1` on the buffered plans:
   every run must read all data and keep the separation;
3. `simulate --policy open --start-delay RESIDUAL` (no speed error): no visit short;
4. `simulate --policy reactive --start-delay 1 --speed-error 1` on the plans without
   tolerances (today's plans): every run collects all data; delay and separation reported.

Prints markdown tables (docs/benchmarks.md, "Time buffers") and exits non-zero when a check
fails.

    contrib/robust/accept.py target/release/datamule /tmp/accept [FIELDS] [RUNS]
"""
import json
import statistics
import subprocess
import sys
from pathlib import Path

BIN, OUT = sys.argv[1], Path(sys.argv[2])
FIELDS = int(sys.argv[3]) if len(sys.argv) > 3 else 30
RUNS = int(sys.argv[4]) if len(sys.argv) > 4 else 1000
TOLERANCES = ["--start-delay-tolerance", "1", "--speed-tolerance", "1"]
KS = [2, 3, 4, 5]


def run(*args):
    done = subprocess.run([BIN, *args], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"failed: {' '.join(args)}\n{done.stderr}")
    return done.stdout


def plans(scenario, preset, tag, extra):
    """The plan files per k (planned one k at a time), `None` for a k that fails to plan."""
    found = {}
    for k in KS:
        out = OUT / tag / preset / f"k{k}"
        args = ["plan", *([scenario] if scenario else []), "--preset", preset, "--agents",
                str(k), "--out", str(out), "--no-svg", "--no-animation", *extra]
        done = subprocess.run([BIN, *args], capture_output=True, text=True)
        if done.returncode != 0:
            print(f"{tag} {preset} k = {k}: {done.stderr.strip()}", file=sys.stderr, flush=True)
            found[k] = None
            continue
        folder = next(out.iterdir())
        found[k] = folder / f"plan-k{k}.json"
    return found


def simulate(plan, policy, *extra):
    target = plan.with_suffix(f".{policy}.json")
    run("simulate", str(plan), "--policy", policy, "--runs", str(RUNS), "--json", str(target),
        *extra)
    summary = json.loads(target.read_text())
    return summary[0]["summary"]


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    fields = [("embedded", None)]
    for seed in range(1, FIELDS + 1):
        path = OUT / f"field-{seed}.ron"
        run("generate", "--nodes", "40", "--obstacles", "15", "--seed", str(seed),
            "--out", str(path))
        fields.append((f"field-{seed}", str(path)))
    rows, failures, reactive = [], [], []
    for name, scenario in fields:
        for preset in ["paper", "improved"]:
            base = plans(scenario, preset, f"{name}/base", [])
            buffered = plans(scenario, preset, f"{name}/buffered", TOLERANCES)
            for k in KS:
                if base[k] is None or buffered[k] is None:
                    failures.append(dict(field=name, preset=preset, k=k, planned=False))
                    continue
                plain = json.loads(base[k].read_text())
                safe = json.loads(buffered[k].read_text())
                verdict = run("verify", str(buffered[k]))
                resync = simulate(buffered[k], "resync", "--start-delay", "1", "--speed-error", "1")
                residual = safe["timing"]["residual"]
                open_loop = simulate(buffered[k], "open", "--start-delay", str(residual))
                today = simulate(base[k], "reactive", "--start-delay", "1", "--speed-error", "1")
                row = dict(field=name, preset=preset, k=k,
                           base=plain["metrics"]["full_time"], buffered=safe["metrics"]["full_time"],
                           all_data=resync["runs_all_data"],
                           separation=resync["separation_violations"],
                           open_short=open_loop["visits_short"])
                rows.append(row)
                reactive.append(dict(preset=preset, k=k, planned=plain["metrics"]["full_time"],
                                     all_data=today["runs_all_data"], p50=today["mission_time"]["p50"],
                                     p95=today["mission_time"]["p95"],
                                     separation=today["separation_violations"],
                                     closest=today["min_separation"]))
                bad = (row["all_data"] != RUNS or row["separation"] != 0 or row["open_short"] != 0
                       or "viable" not in verdict.lower() or today["runs_all_data"] != RUNS)
                if bad:
                    failures.append(row)
                print(json.dumps(row), file=sys.stderr, flush=True)
    print(f"### Time buffers: {len(fields)} fields, {RUNS} resync runs per plan\n")
    print("| preset | k | plans | mean full time without | with buffers | mean cost | worst | "
          "resync runs with all data | runs too close | open-loop visits short at the residual |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for preset in ["paper", "improved"]:
        for k in KS:
            group = [r for r in rows if r["preset"] == preset and r["k"] == k]
            if not group:
                continue
            costs = [r["buffered"] / r["base"] - 1 for r in group]
            print(f"| {preset} | {k} | {len(group)} | {statistics.mean(r['base'] for r in group):.1f} s | "
                  f"{statistics.mean(r['buffered'] for r in group):.1f} s | "
                  f"{100 * statistics.mean(costs):+.1f} % | {100 * max(costs):+.1f} % | "
                  f"{sum(r['all_data'] for r in group)} of {RUNS * len(group)} | "
                  f"{sum(r['separation'] for r in group)} | {sum(r['open_short'] for r in group)} |")
    for preset in ["paper", "improved"]:
        group = [r for r in rows if r["preset"] == preset]
        costs = [r["buffered"] / r["base"] - 1 for r in group]
        print(f"| {preset} | all | {len(group)} | | | {100 * statistics.mean(costs):+.1f} % | "
              f"{100 * max(costs):+.1f} % | | | |")
    print(f"\n### Reactive policy on plans without tolerances ({RUNS} runs, start delay ≤ 1 s, ±1 %)\n")
    print("| preset | k | runs with all data | mission time p50 / p95 against planned | runs too close | closest |")
    print("|---|---|---|---|---|---|")
    for preset in ["paper", "improved"]:
        for k in KS:
            group = [r for r in reactive if r["preset"] == preset and r["k"] == k]
            p50 = statistics.median(r["p50"] / r["planned"] - 1 for r in group)
            p95 = statistics.median(r["p95"] / r["planned"] - 1 for r in group)
            print(f"| {preset} | {k} | {sum(r['all_data'] for r in group)} of {RUNS * len(group)} | "
                  f"{100 * p50:+.1f} % / {100 * p95:+.1f} % (median over fields) | "
                  f"{sum(r['separation'] for r in group)} of {RUNS * len(group)} | "
                  f"{min(r['closest'] for r in group):.3f} m |")
    unplanned = [f for f in failures if f.get("planned") is False]
    refused = ", ".join("{field} {preset} k = {k}".format(**f) for f in unplanned)
    print(f"\nPlans refused: {len(unplanned)} of {len(fields) * 2 * len(KS)} ({refused})")
    if failures:
        sys.exit(f"{len(failures)} plans failed: {failures[:5]}")


main()
