#!/usr/bin/env python3
"""What DDS-Security costs a run (issue 10), in one command:

  * bogie_damped distributed on this host, without and with --security: steps/s and the time
    until every participant was READY (the clock's ready_after_s), median of --runs launches;
  * the rig loop against maglev-rig-emulator (maglev-bench-rig), without and with --security:
    record in -> command packet out p50/p99, and the time to READY.

  bench/security/secured_runs.py [--runs N] [--cycles N] [--domain N] [--smoke]

Binaries from MAGLEV_BIN_DIR (default build/bin). The lab is made per run with
maglev-security init in a temporary directory and removed afterwards.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("MAGLEV_BIN_DIR", os.path.join(ROOT, "build", "bin"))


def run(argv, what, allowed=(0,)):
    r = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    if r.returncode not in allowed:
        sys.exit(f"secured_runs: {what} failed (exit {r.returncode}):\n{r.stdout[-2000:]}"
                 f"{r.stderr[-3000:]}")
    return r


def bogie(tmp, args, secured):
    scenario = os.path.join(ROOT, "scenarios", "bogie_damped.pbtxt")
    if args.smoke:
        text = open(scenario).read().replace("duration_s: 3.0", "duration_s: 0.3", 1)
        scenario = os.path.join(tmp, "bogie.pbtxt")
        open(scenario, "w").write(text)
    extra = []
    if secured:
        lab = os.path.join(tmp, "bogie-lab")
        if not os.path.isdir(lab):
            run([os.path.join(BIN, "maglev-security"), "init", lab, "--scenario", scenario],
                "maglev-security init")
        extra = ["--security", lab]
    results = []
    for i in range(args.runs):
        summary = os.path.join(tmp, f"bogie-{secured}-{i}.json")
        run([os.path.join(BIN, "maglev-run"), scenario, "--domain", str(args.domain),
             "--summary-json", summary] + extra, "maglev-run bogie_damped")
        results.append(json.load(open(summary)))
    digests = {r["digest"] for r in results}
    return {
        "steps_per_s": statistics.median(r["steps_per_s"] for r in results),
        "ready_after_s": statistics.median(r["ready_after_s"] for r in results),
        "ready_max_s": max(r["ready_after_s"] for r in results),
        "digests": sorted(digests),
    }


def rig(tmp, args, secured):
    out = os.path.join(tmp, f"rig-{secured}.json")
    argv = [os.path.join(BIN, "maglev-bench-rig"), "--cycles", str(args.cycles), "--domain",
            str(args.domain + 1), "--json", out]
    if secured:
        argv.append("--security")
    if args.smoke:
        argv.append("--smoke")
    # Exit 1 with its report written: the magnet dropped (said below), the figures stand.
    run(argv, "maglev-bench-rig", allowed=(0, 1) if not args.smoke else (0,))
    report = json.load(open(out))
    latency = report["rig"]["command_latency"]
    return {"p50_us": latency["p50_us"], "p99_us": latency["p99_us"],
            "ready_after_s": report["ready_after_s"],
            "tick_p99_us": report["emulator"]["tick_lateness"]["p99_us"],
            "held": not report["emulator"]["control"]["dropped_while_controlled"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--cycles", type=int, default=5000)
    parser.add_argument("--domain", type=int, default=216)
    parser.add_argument("--smoke", action="store_true")
    args = parser.parse_args()
    if args.smoke:
        args.runs, args.cycles = 1, 300
    with tempfile.TemporaryDirectory(prefix="maglev-bench-secured-") as tmp:
        plain, secured = bogie(tmp, args, False), bogie(tmp, args, True)
        print(f"secured_runs on {os.cpu_count()} cores, {args.runs} launches of bogie_damped each")
        for label, r in (("without security", plain), ("with security", secured)):
            print(f"  bogie_damped {label:17s} {r['steps_per_s']:8.0f} steps/s   READY after "
                  f"{r['ready_after_s']:.2f} s (max {r['ready_max_s']:.2f} s)   "
                  f"digest {','.join(r['digests'])}")
        if plain["digests"] != secured["digests"] or len(plain["digests"]) != 1:
            sys.exit("secured_runs: the digests differ")
        rig_plain, rig_secured = rig(tmp, args, False), rig(tmp, args, True)
        for label, r in (("without security", rig_plain), ("with security", rig_secured)):
            print(f"  rig loop     {label:17s} record -> command p50 {r['p50_us']:7.1f} us  p99 "
                  f"{r['p99_us']:8.1f} us   READY after {r['ready_after_s']:.2f} s   "
                  f"(emulator ticks p99 {r['tick_p99_us']:.0f} us late)"
                  f"{'' if r['held'] else '   magnet DROPPED'}")


if __name__ == "__main__":
    main()
