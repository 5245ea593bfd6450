#!/usr/bin/env python3
"""The live server's cost: steps/s of the same run without and with `maglev-run --live` and N
viewers connected (Foxglove's own client, tools/node/live_client.mjs, subscribed to every
channel), alternated so both see the same machine load. Prints one JSON report: every run's
steps/s and digest, the medians and the cost (1 - with/without). No threshold: a bench.

  bench/live/live_cost.py [--scenario FILE] [--pairs N] [--clients N] [--record]
                          [--decode] [--duration-s S] [--domain N] [--smoke]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(os.environ.get("MAGLEV_BIN_DIR", ROOT / "build" / "bin"))
NODE_TOOLS = ROOT / "tools" / "node"


def scenario_variant(base: Path, duration_s: float | None, directory: Path) -> Path:
    if duration_s is None:
        return base
    text = base.read_text()
    text, count = re.subn(r"^duration_s:\s*[0-9.eE+-]+", f"duration_s: {duration_s}", text,
                          count=1, flags=re.M)
    if count != 1:
        sys.exit(f"{base}: no top-level duration_s to replace")
    out = directory / base.name
    out.write_text(text)
    return out


def run_once(scenario: Path, work: Path, domain: int, live: bool, clients: int, record: bool,
             decode: bool) -> dict:
    summary = work / "summary.json"
    port_file = work / "port"
    for f in (summary, port_file):
        f.unlink(missing_ok=True)
    command = [str(BIN / "maglev-run"), str(scenario), "--domain", str(domain),
               "--summary-json", str(summary)]
    if record:
        command += ["--record", str(work / "run.mcap")]
    viewer = None
    if live:
        command += ["--live", "127.0.0.1:0", "--live-port-file", str(port_file)]
        viewer_command = ["node", str(NODE_TOOLS / "live_client.mjs"), "--port-file",
                          str(port_file), "--clients", str(clients), "--timeout-s", "300"]
        if not decode:
            viewer_command.append("--count-only")
        # The viewers first, waiting for the port: connected before the run's first step.
        viewer = subprocess.Popen(viewer_command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  text=True)
        time.sleep(0.5)
    run = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         timeout=600)
    if run.returncode != 0:
        sys.exit(f"run failed ({run.returncode}):\n{run.stderr[-3000:]}")
    result = json.loads(summary.read_text())
    out = {"live": live, "steps_per_s": result["steps_per_s"], "digest": result["digest"]}
    if viewer is not None:
        stdout, stderr = viewer.communicate(timeout=120)
        if viewer.returncode != 0:
            sys.exit(f"viewer failed ({viewer.returncode}): {stderr[-2000:]}")
        report = json.loads(stdout)
        out["viewer_messages"] = [sum(c["messages"].values()) for c in report["clients"]]
        out["dropped"] = [c["dropped"] for c in (report["clients"][0]["lastRunState"] or {}).get("clients", [])]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "bogie_damped.pbtxt"))
    parser.add_argument("--pairs", type=int, default=5)
    parser.add_argument("--clients", type=int, default=2)
    parser.add_argument("--record", action="store_true", help="record both runs too")
    parser.add_argument("--decode", action="store_true",
                        help="viewers decode every sample (as Foxglove does) instead of counting")
    parser.add_argument("--duration-s", type=float, default=None)
    parser.add_argument("--domain", type=int, default=212)
    parser.add_argument("--smoke", action="store_true", help="one short pair (the test suite's)")
    args = parser.parse_args()
    if args.smoke:
        args.pairs, args.duration_s = 1, args.duration_s or 0.5
    with tempfile.TemporaryDirectory(prefix="maglev-live-bench-") as tmp:
        work = Path(tmp)
        scenario = scenario_variant(Path(args.scenario), args.duration_s, work)
        runs = []
        for _ in range(args.pairs):
            for live in (False, True):
                runs.append(run_once(scenario, work, args.domain, live, args.clients, args.record,
                                     args.decode))
    without = [r["steps_per_s"] for r in runs if not r["live"]]
    with_live = [r["steps_per_s"] for r in runs if r["live"]]
    digests = sorted({r["digest"] for r in runs})
    report = {
        "scenario": args.scenario, "duration_s": args.duration_s, "clients": args.clients,
        "record": args.record, "decode": args.decode, "runs": runs,
        "median_steps_per_s": {"without": statistics.median(without),
                               "with_live": statistics.median(with_live)},
        "cost": 1 - statistics.median(with_live) / statistics.median(without),
        "digests": digests,
    }
    print(json.dumps(report, indent=1))
    if len(digests) != 1:
        sys.exit("the digest changed with the live server on")
    if any(m == 0 for r in runs if r["live"] for m in r["viewer_messages"]):
        sys.exit("a viewer received nothing")


if __name__ == "__main__":
    main()
