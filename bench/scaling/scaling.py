#!/usr/bin/env python3
"""How the cost of a distributed run grows (issue 13).

Three sweeps, each a real `maglev-run` per point on this host (loopback and shared memory
only):

1. participants: the bogie loop of bench/scenarios/bogie_lockstep_1ms.pbtxt (plant, sensors,
   controller, amplifier, every 1 ms step) with N gap-sensor participants reading the one
   plant (the loop's own and N - 1 more, each publishing on a topic of its own that nobody
   reads): steps/s, CPU per step (every process of the launch: user + system) and the time
   from the clock's start to every participant READY;
2. window: the same with N = --window-n sensor participants, for each lockstep window W;
3. discovery: time to READY against N with simple discovery and with a discovery server
   (fast-discovery-server on 127.0.0.1, started by maglev-run).

  bench/scaling/scaling.py [--counts 2,4,8,16,32] [--windows 1,4,16,64,128] [--window-n 8]
                           [--duration S] [--domain N] [--json FILE] [--plot PNG] [--smoke]

Prints one line per point and a table; --json writes every figure, --plot a PNG (gnuplot).
Binaries from MAGLEV_BIN_DIR (default build/bin). Exit 0 when every run completed with the
digest of its fused run, 1 otherwise.
"""
import argparse
import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("MAGLEV_BIN_DIR", os.path.join(ROOT, "build", "bin"))
BASE = os.path.join(ROOT, "bench", "scenarios", "bogie_lockstep_1ms.pbtxt")
sys.path.insert(0, os.path.join(ROOT, "bench", "soak"))
import soak  # noqa: E402  (its /proc readers)

# One more gap-sensor participant: it reads the plant's truth and publishes on its own topic.
EXTRA_SENSOR = """
participant {{
  name: "extra_sensors_{index}"
  period_steps: 1
  remap {{ from: "bogie/gaps" to: "bench/gaps_{index}" }}
  gap_sensors {{ all {{ noise_std_m: 5e-6 quantization_bits: 12 range_min_m: 0.0 range_max_m: 0.060 }} }}
}}
"""


def replace_field(text, field, value):
    match = re.search(r"^(\s*)" + re.escape(field) + r":[^\n#]*", text, re.M)
    if match is None:
        if field == "window_steps":
            return text + f"\nlockstep {{ window_steps: {value} }}\n"
        raise SystemExit(f"scaling: the bench scenario has no {field}")
    return text[: match.start()] + f"{match.group(1)}{field}: {value} " + text[match.end():]


def scenario_text(base, sensors, duration, window):
    text = replace_field(base, "duration_s", repr(duration))
    text = replace_field(text, "window_steps", str(window))
    return text + "".join(EXTRA_SENSOR.format(index=i) for i in range(1, sensors))


def run(text, label, domain, extra, workdir, fused=False):
    """One maglev-run: its summary, wall time, CPU seconds of the launch, time to READY."""
    scenario = os.path.join(workdir, f"{label}.pbtxt")
    summary = os.path.join(workdir, f"{label}.json")
    with open(scenario, "w") as f:
        f.write(text)
    argv = [os.path.join(BIN, "maglev-run"), scenario, "--summary-json", summary,
            "--domain", str(domain)] + (["--fused"] if fused else []) + extra
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.monotonic()
    # The controller's memory and threads while the run goes: what one participant pays for
    # the others it discovered.
    controller = {"rss_kb": 0, "threads": 0}
    with tempfile.TemporaryFile(mode="w+") as out, tempfile.TemporaryFile(mode="w+") as err:
        launch = subprocess.Popen(argv, stdout=out, stderr=err, text=True)
        while launch.poll() is None:
            if time.monotonic() - started > 600:
                launch.kill()
            for pid in soak.descendants(launch.pid):
                try:
                    if soak.process_name(pid) == "controller":
                        sample = soak.sample_process(pid)
                        controller = {k: max(controller[k], sample[k]) for k in controller}
                except (OSError, AttributeError, ValueError):
                    continue
            time.sleep(0.25)
        err.seek(0)
        stderr = err.read()
    wall = time.monotonic() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if launch.returncode != 0:
        raise RuntimeError(f"{label}: maglev-run exit {launch.returncode}\n{stderr[-3000:]}")
    with open(summary) as f:
        result = json.load(f)
    ready = re.search(r"all (\d+) participants connected after ([0-9.]+) s", stderr)
    result["ready_s"] = float(ready.group(2)) if ready else None
    result["processes_connected"] = int(ready.group(1)) if ready else None
    result["cpu_s"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    result["launch_wall_s"] = wall
    result["controller"] = controller
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--counts", default="2,4,8,16,32")
    parser.add_argument("--windows", default="1,4,16,64,128")
    parser.add_argument("--window-n", type=int, default=8)
    parser.add_argument("--duration", type=float, default=3.0)
    parser.add_argument("--domain", type=int, default=230)
    parser.add_argument("--json")
    parser.add_argument("--plot")
    parser.add_argument("--smoke", action="store_true", help="a short run (the test suite's)")
    args = parser.parse_args()
    if args.smoke:
        args.counts, args.windows, args.window_n, args.duration = "1,3", "16", 3, 0.4
    counts = [int(n) for n in args.counts.split(",")]
    windows = [int(w) for w in args.windows.split(",")]
    with open(BASE) as f:
        base = f.read()
    report = {"machine_cores": os.cpu_count(), "duration_s": args.duration,
              "participants": [], "windows": [], "discovery": []}
    failures = []
    port = 12000 + args.domain  # the discovery server's, on 127.0.0.1 only

    with tempfile.TemporaryDirectory(prefix="maglev-scaling-") as workdir:
        def checked(text, label, extra):
            fused = run(text, label + "_fused", args.domain, [], workdir, fused=True)
            result = run(text, label, args.domain, extra, workdir)
            if result["digest"] != fused["digest"]:
                failures.append(f"{label}: digest {result['digest']} != fused {fused['digest']}")
            return result

        # CPU per step is marginal: the launch's CPU minus that of a short run of the same
        # processes (start, discovery, teardown), over the steps between them.
        short_duration = min(args.duration / 4, 0.2)
        short_runs = {}

        def short_run(n):
            if n not in short_runs:
                short_runs[n] = run(scenario_text(base, n, short_duration, 64), f"short{n}",
                                    args.domain, [], workdir)
            return short_runs[n]

        def cpu_us_per_step(long, short):
            return 1e6 * (long["cpu_s"] - short["cpu_s"]) / (long["steps"] - short["steps"])

        for n in counts:
            r = checked(scenario_text(base, n, args.duration, 64), f"n{n}", [])
            point = {"sensors": n, "processes": n + 3, "steps_per_s": r["steps_per_s"],
                     "cpu_us_per_step": cpu_us_per_step(r, short_run(n)), "ready_s": r["ready_s"],
                     "controller_rss_mb": r["controller"]["rss_kb"] / 1024,
                     "controller_threads": r["controller"]["threads"], "digest": r["digest"]}
            report["participants"].append(point)
            print(f"N = {n:2d} sensor participants ({n + 3} lockstep processes): "
                  f"{point['steps_per_s']:7.0f} steps/s, CPU {point['cpu_us_per_step']:7.1f} us/step, "
                  f"READY after {point['ready_s']} s, controller {point['controller_rss_mb']:.1f} MB "
                  f"{point['controller_threads']} threads   [digest {r['digest']}]", flush=True)
        for w in windows:
            r = checked(scenario_text(base, args.window_n, args.duration, w), f"w{w}", [])
            point = {"window_steps": w, "sensors": args.window_n, "steps_per_s": r["steps_per_s"],
                     "cpu_us_per_step": cpu_us_per_step(r, short_run(args.window_n))}
            report["windows"].append(point)
            print(f"W = {w:3d}, N = {args.window_n}: {point['steps_per_s']:7.0f} steps/s, "
                  f"CPU {point['cpu_us_per_step']:7.1f} us/step", flush=True)
        for n in counts:
            text = scenario_text(base, n, short_duration, 64)
            simple = short_run(n)
            server = run(text, f"ds_server{n}", args.domain,
                         ["--transport", "discovery-server",
                          "--discovery-server", f"127.0.0.1:{port}"], workdir)
            point = {"sensors": n, "processes": n + 3, "ready_simple_s": simple["ready_s"],
                     "ready_server_s": server["ready_s"], "cpu_simple_s": simple["cpu_s"],
                     "cpu_server_s": server["cpu_s"],
                     "controller_rss_simple_mb": simple["controller"]["rss_kb"] / 1024,
                     "controller_rss_server_mb": server["controller"]["rss_kb"] / 1024}
            report["discovery"].append(point)
            print(f"READY, N = {n:2d}: simple discovery {simple['ready_s']} s, "
                  f"discovery server {server['ready_s']} s; a short run's CPU {simple['cpu_s']:.2f} s "
                  f"and {server['cpu_s']:.2f} s", flush=True)

    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=2)
    if args.plot:
        plot(report, args.plot)
    for failure in failures:
        print(f"scaling: {failure}", file=sys.stderr)
    return 1 if failures else 0


def plot(report, path):
    """Three panels: steps/s and CPU per step against N, steps/s against W, READY against N."""
    with tempfile.TemporaryDirectory(prefix="maglev-scaling-plot-") as tmp:
        def table(name, rows):
            file = os.path.join(tmp, name)
            with open(file, "w") as f:
                for row in rows:
                    f.write(" ".join(str(v) for v in row) + "\n")
            return file
        n = table("n.dat", [(p["sensors"], p["steps_per_s"], p["cpu_us_per_step"])
                            for p in report["participants"]])
        w = table("w.dat", [(p["window_steps"], p["steps_per_s"]) for p in report["windows"]])
        d = table("d.dat", [(p["sensors"], p["ready_simple_s"], p["ready_server_s"])
                            for p in report["discovery"]])
        script = f"""
set terminal pngcairo size 1500,450 font ",10"
set output '{path}'
set multiplot layout 1,3
set grid
set key top right
set logscale x 2
set xlabel 'gap-sensor participants reading one plant (N)'
set ylabel 'steps/s'
set y2label 'CPU per step (us)'
set ytics nomirror
set y2tics
set title 'Lockstep loop at W = 64'
plot '{n}' using 1:2 with linespoints title 'steps/s', '{n}' using 1:3 axes x1y2 with linespoints title 'CPU us/step'
unset y2label
unset y2tics
set ytics mirror
set xlabel 'lockstep window W (steps)'
set ylabel 'steps/s'
set title 'Window, N = {report["windows"][0]["sensors"] if report["windows"] else ""}'
plot '{w}' using 1:2 with linespoints title 'steps/s'
set xlabel 'gap-sensor participants (N)'
set ylabel 'time to READY (s)'
set title 'Time to READY'
plot '{d}' using 1:2 with linespoints title 'simple discovery', '{d}' using 1:3 with linespoints title 'discovery server'
unset multiplot
"""
        subprocess.run(["gnuplot"], input=script, text=True, check=True)


if __name__ == "__main__":
    sys.exit(main())
