#!/usr/bin/env python3
"""The soak bench (issue 12): a long distributed run under maglev-run, its processes sampled.

Every --interval seconds it reads, for each process of the launch (maglev-run, the clock, the
participants, the recorder, and the rig emulator for a rig scenario), its resident memory,
thread count and open file descriptors from /proc, and the /dev/shm files the launch holds
(their count and size). After the run it checks that nothing is left behind: no process of
the launch alive, none of its /dev/shm files still there.

  bench/soak/soak.py [--scenario FILE] [--steps N | --duration S] [--interval S]
                     [--warmup S] [--limit-mb MB] [--no-record] [--domain N] [--out DIR]
                     [--smoke]

Growth per process: the largest RSS after the warm-up minus the RSS at the end of the warm-up
(the first sample --warmup seconds after the launch was up: every process started, each with
its DDS threads). Exit 0 when every process grew less than
--limit-mb (default 5, the issue's target) and nothing was left behind, 1 otherwise.
--out DIR writes soak.csv, soak.json and soak.png (gnuplot, as maglev-rec plot) there.
Binaries from MAGLEV_BIN_DIR (default build/bin).
"""
import argparse
import csv
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("MAGLEV_BIN_DIR", os.path.join(ROOT, "build", "bin"))
SHM = "/dev/shm"


def read_proc(pid, name):
    with open(f"/proc/{pid}/{name}", "rb") as f:
        return f.read()


def start_time(pid):
    """The process's start time (clock ticks since boot): a pid plus it names one process."""
    stat = read_proc(pid, "stat").decode(errors="replace")
    return int(stat[stat.rindex(")") + 2:].split()[19])


def parent_map():
    parents = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = read_proc(entry, "stat").decode(errors="replace")
            parents[int(entry)] = int(stat[stat.rindex(")") + 2:].split()[1])
        except (OSError, ValueError):
            continue
    return parents


def descendants(root):
    children = {}
    for pid, ppid in parent_map().items():
        children.setdefault(ppid, []).append(pid)
    out, todo = [], [root]
    while todo:
        pid = todo.pop()
        out.append(pid)
        todo.extend(children.get(pid, []))
    return out


def process_name(pid):
    argv = [a.decode(errors="replace") for a in read_proc(pid, "cmdline").split(b"\0") if a]
    if not argv:
        raise OSError("no command line (exiting)")
    if "--participant" in argv and argv.index("--participant") + 1 < len(argv):
        return argv[argv.index("--participant") + 1]
    return os.path.basename(argv[0])


def shm_files_of(pid):
    """The /dev/shm files a process has mapped or open."""
    files = set()
    for line in read_proc(pid, "maps").decode(errors="replace").splitlines():
        path = line.split(maxsplit=5)[5] if len(line.split(maxsplit=5)) == 6 else ""
        if path.startswith(SHM + "/"):
            files.add(path.replace(" (deleted)", ""))
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if target.startswith(SHM + "/"):
            files.add(target.replace(" (deleted)", ""))
    return files


def sample_process(pid):
    status = read_proc(pid, "status").decode(errors="replace")
    rss_kb = int(re.search(r"^VmRSS:\s+(\d+) kB", status, re.M).group(1))
    threads = int(re.search(r"^Threads:\s+(\d+)", status, re.M).group(1))
    fds = len(os.listdir(f"/proc/{pid}/fd"))
    return {"rss_kb": rss_kb, "threads": threads, "fds": fds}


def file_size(path):
    try:
        return os.stat(path).st_size
    except OSError:
        return 0


class Sampler:
    def __init__(self, extra_roots):
        self.extra_roots = extra_roots
        # Fast DDS reuses a domain's port files: one left by an earlier run is not this run's.
        self.shm_before = set(os.path.join(SHM, f) for f in os.listdir(SHM))
        self.rows = []  # per process and sample
        self.shm_rows = []  # per sample
        self.seen = {}  # pid -> (start time, name)
        self.shm_seen = set()

    def sample(self, t, root):
        held = set()
        pids = descendants(root) + [p for r in self.extra_roots for p in descendants(r)]
        for pid in pids:
            try:
                name = process_name(pid)
                values = sample_process(pid)
                held |= shm_files_of(pid)
                self.seen.setdefault(pid, (start_time(pid), name))
            except (OSError, AttributeError, ValueError):
                continue  # exited between the listing and the reads
            self.rows.append({"t_s": round(t, 3), "pid": pid, "process": name, **values})
        self.shm_seen |= held
        self.shm_rows.append({"t_s": round(t, 3), "shm_files": len(held),
                              "shm_bytes": sum(file_size(f) for f in held),
                              "shm_all_files": len(os.listdir(SHM))})

    def left_behind(self):
        alive = []
        for pid, (started, name) in self.seen.items():
            try:
                if start_time(pid) == started:
                    alive.append({"pid": pid, "process": name})
            except (OSError, ValueError):
                pass
        files = sorted(f for f in self.shm_seen if os.path.exists(f) and f not in self.shm_before)
        return alive, files

    def reused(self):
        """Files the run used that were there before it (left by an earlier run)."""
        return sorted(self.shm_seen & self.shm_before)


def scenario_copy(args, tmp):
    text = open(args.scenario).read()
    base_step = float(re.search(r"^base_step_s:\s*([0-9.eE+-]+)", text, re.M).group(1))
    duration = args.duration if args.duration else args.steps * base_step
    text, n = re.subn(r"^duration_s:\s*[0-9.eE+-]+", f"duration_s: {duration!r}", text, count=1,
                      flags=re.M)
    if n != 1:
        sys.exit(f"soak: {args.scenario}: no top-level duration_s to replace")
    rig = None
    if "rig_bridge" in text:
        # The emulated rig on a pty of our own, with its 1 kHz design (as tests/integration/rig).
        rig = {"link": os.path.join(tmp, "rig"), "design": os.path.join(tmp, "design.json"),
               "report": os.path.join(tmp, "emulator.json")}
        text = re.sub(r'device:\s*"[^"]*"', f'device: "{rig["link"]}"', text)
        text = re.sub(r'design_file:\s*"[^"]*"', f'design_file: "{rig["design"]}"', text)
    path = os.path.join(tmp, "soak.pbtxt")
    open(path, "w").write(text)
    return path, duration, round(duration / base_step), rig


def start_emulator(rig):
    design = subprocess.run([os.path.join(BIN, "maglev-design"), "--params", "V2",
                             "--sample-rate-hz", "1000", "--out", rig["design"]],
                            capture_output=True, text=True)
    if design.returncode != 0:
        sys.exit("soak: maglev-design failed:\n" + design.stdout + design.stderr)
    emulator = subprocess.Popen([os.path.join(BIN, "maglev-rig-emulator"), "--link", rig["link"],
                                 "--report", rig["report"]], stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE, text=True)
    for _ in range(200):
        if os.path.exists(rig["link"]):
            return emulator
        time.sleep(0.05)
    emulator.kill()
    sys.exit("soak: maglev-rig-emulator did not create " + rig["link"])


def ready_at(rows):
    """When the launch was up: the first sample with every process it ever had, each with its
    DDS threads (more than one)."""
    by_time = {}
    for r in rows:
        by_time.setdefault(r["t_s"], []).append(r)
    most = max((len(v) for v in by_time.values()), default=0)
    for t in sorted(by_time):
        mine = by_time[t]
        if len(mine) == most and all(r["threads"] > 1 or r["process"] == "maglev-run"
                                     for r in mine):
            return t
    return 0.0


def growth(rows, warmup_s):
    """Per process: RSS at the end of the warm-up, its largest after, and the growth (MB)."""
    out = {}
    for name in sorted({r["process"] for r in rows}):
        mine = [r for r in rows if r["process"] == name]
        after = [r for r in mine if r["t_s"] >= warmup_s]
        if len(after) < 2:
            out[name] = {"samples": len(mine), "note": "ended before the warm-up did"}
            continue
        base = after[0]["rss_kb"]
        out[name] = {"samples": len(mine), "rss_start_mb": round(mine[0]["rss_kb"] / 1024, 1),
                     "rss_warm_mb": round(base / 1024, 1),
                     "rss_max_mb": round(max(r["rss_kb"] for r in after) / 1024, 1),
                     "rss_last_mb": round(after[-1]["rss_kb"] / 1024, 1),
                     "growth_mb": round((max(r["rss_kb"] for r in after) - base) / 1024, 2),
                     "threads": [min(r["threads"] for r in after), max(r["threads"] for r in after)],
                     "fds": [min(r["fds"] for r in after), max(r["fds"] for r in after)]}
    return out


def plot(out_dir, rows, shm_rows, title):
    """soak.png: RSS, threads and descriptors per process, the launch's /dev/shm files."""
    names = sorted({r["process"] for r in rows})
    data = os.path.join(out_dir, "soak.dat")
    with open(data, "w") as f:
        for name in names:  # one gnuplot data block per process
            f.write(f"# {name}\n")
            for r in rows:
                if r["process"] == name:
                    f.write(f'{r["t_s"]} {r["rss_kb"] / 1024:.3f} {r["threads"]} {r["fds"]}\n')
            f.write("\n\n")
        f.write("# shm\n")
        for r in shm_rows:
            f.write(f'{r["t_s"]} {r["shm_files"]} {r["shm_bytes"] / 2**20:.3f}\n')
    def series(column):
        return ", ".join(f"'{data}' index {i} using 1:{column} with linespoints pt 7 ps 0.4 "
                         f"title '{name}'" for i, name in enumerate(names))
    script = f"""set terminal pngcairo noenhanced size 1100,1100 font ',10'
set output '{os.path.join(out_dir, "soak.png")}'
set multiplot layout 4,1 title '{title}'
set grid
set key outside right
set ylabel 'RSS [MB]'
plot {series(2)}
set ylabel 'threads'
plot {series(3)}
set ylabel 'file descriptors'
plot {series(4)}
set ylabel '/dev/shm files'
set y2label 'MB'
set y2tics
set xlabel 'wall time [s]'
plot '{data}' index {len(names)} using 1:2 with linespoints pt 7 ps 0.4 title 'files held', \\
     '{data}' index {len(names)} using 1:3 axes x1y2 with linespoints pt 7 ps 0.4 title 'MB held'
unset multiplot
"""
    result = subprocess.run(["gnuplot"], input=script, capture_output=True, text=True)
    if result.returncode != 0:
        print("soak: gnuplot failed: " + result.stderr, file=sys.stderr)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "bogie_damped.pbtxt"))
    parser.add_argument("--steps", type=int, default=1_000_000)
    parser.add_argument("--duration", type=float, help="simulated seconds (instead of --steps)")
    parser.add_argument("--interval", type=float, default=10.0, help="seconds between samples")
    parser.add_argument("--warmup", type=float, default=30.0, help="wall seconds of warm-up once the launch is up")
    parser.add_argument("--limit-mb", type=float, default=5.0, help="RSS growth allowed after it")
    parser.add_argument("--no-record", action="store_true", help="no recorder in the launch")
    parser.add_argument("--domain", type=int, default=226)
    parser.add_argument("--out", help="directory for soak.csv, soak.json, soak.png")
    parser.add_argument("--smoke", action="store_true",
                        help="CI: 10^5 steps, a sample every second, growth below 20 MB")
    args = parser.parse_args()
    if args.smoke:
        args.steps, args.duration, args.interval, args.warmup = 100_000, None, 1.0, 3.0
        args.limit_mb = 20.0

    with tempfile.TemporaryDirectory(prefix="maglev-soak-") as tmp:
        scenario, duration, steps, rig = scenario_copy(args, tmp)
        emulator = start_emulator(rig) if rig else None
        summary = os.path.join(tmp, "summary.json")
        argv = [os.path.join(BIN, "maglev-run"), scenario, "--domain", str(args.domain),
                "--summary-json", summary, "--progress-interval", "10"]
        if not args.no_record:
            argv += ["--record", os.path.join(tmp, "soak.mcap")]
        sampler = Sampler([emulator.pid] if emulator else [])
        log = open(os.path.join(tmp, "run.log"), "w+")
        started = time.monotonic()
        run = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        next_sample = started
        while run.poll() is None:
            now = time.monotonic()
            if now >= next_sample:
                sampler.sample(now - started, run.pid)
                next_sample = max(next_sample + args.interval, time.monotonic())
            time.sleep(min(0.05, max(0.0, next_sample - time.monotonic())))
        code = run.wait()
        wall = time.monotonic() - started
        emulator_report = None
        if emulator:
            emulator.send_signal(signal.SIGINT)
            try:
                emulator.wait(timeout=10)
            except subprocess.TimeoutExpired:
                emulator.kill()
                emulator.wait()
            if os.path.exists(rig["report"]):
                emulator_report = json.load(open(rig["report"]))
        time.sleep(1.0)  # the kernel reaps; maglev-run's /dev/shm sweep has run
        alive, files = sampler.left_behind()
        log.seek(0)
        run_log = log.read()
        result_summary = json.load(open(summary)) if os.path.exists(summary) else None
        recording_mb = (round(os.path.getsize(os.path.join(tmp, "soak.mcap")) / 2**20, 1)
                        if os.path.exists(os.path.join(tmp, "soak.mcap")) else None)

    ready = ready_at(sampler.rows)
    grown = growth(sampler.rows, ready + args.warmup)
    over = {n: g["growth_mb"] for n, g in grown.items() if g.get("growth_mb", 0) >= args.limit_mb}
    result = {
        "scenario": os.path.relpath(args.scenario, ROOT), "steps": steps, "sim_time_s": duration,
        "exit_code": code, "wall_s": round(wall, 1),
        "status": (result_summary or {}).get("status"),
        "digest": (result_summary or {}).get("digest"),
        "steps_per_s": (result_summary or {}).get("steps_per_s"),
        "recording_mb": recording_mb,
        "interval_s": args.interval, "ready_at_s": ready, "warmup_s": args.warmup,
        "limit_mb": args.limit_mb,
        "processes": grown, "over_limit": over,
        "shm_files_held_max": max((r["shm_files"] for r in sampler.shm_rows), default=0),
        "shm_mb_held_max": round(max((r["shm_bytes"] for r in sampler.shm_rows), default=0)
                                 / 2**20, 1),
        "left_behind": {"processes": alive, "shm_files": files},
        "shm_reused_from_before": sampler.reused(),
        "machine": {"cpus": os.cpu_count(), "load_at_end": os.getloadavg()[0]},
    }
    if emulator_report:
        result["emulator"] = {k: emulator_report[k] for k in ("tick_lateness", "dropped")
                              if k in emulator_report}
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, "soak.csv"), "w", newline="") as f:
            writer = csv.DictWriter(f, ["t_s", "pid", "process", "rss_kb", "threads", "fds"])
            writer.writeheader()
            writer.writerows(sampler.rows)
        with open(os.path.join(args.out, "soak_shm.csv"), "w", newline="") as f:
            writer = csv.DictWriter(f, ["t_s", "shm_files", "shm_bytes", "shm_all_files"])
            writer.writeheader()
            writer.writerows(sampler.shm_rows)
        json.dump({**result, "samples": sampler.rows, "shm": sampler.shm_rows},
                  open(os.path.join(args.out, "soak.json"), "w"), indent=1)
        plot(args.out, sampler.rows, sampler.shm_rows,
             f"{result['scenario']}: {steps} steps distributed, sampled every {args.interval:g} s")
    print(json.dumps(result, indent=1))
    ok = code == 0 and not over and not alive and not files
    if code != 0:
        print(f"soak: maglev-run exited {code}:\n{run_log[-3000:]}", file=sys.stderr)
    for name, mb in over.items():
        print(f"soak: {name} grew {mb} MB after the warm-up (limit {args.limit_mb} MB)",
              file=sys.stderr)
    for p in alive:
        print(f"soak: left behind: process {p['process']} (pid {p['pid']})", file=sys.stderr)
    for f in files:
        print(f"soak: left behind: {f}", file=sys.stderr)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
