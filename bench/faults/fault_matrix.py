#!/usr/bin/env python3
"""The fault matrix (issue 12): SIGKILL and SIGSTOP of each process kind of a recorded
bogie_damped run, at 40 % of the run, under maglev-run or by hand (--by-hand: each command of
`maglev-run --print-commands` started as a process of its own, nobody supervising).

For each (process, signal) it measures: the detection latency (signal -> the first line of the
run's output naming the failure), the time until every process of the launch has exited,
maglev-run's exit code, whether the culprit is named, the recording's state (readable? its
last step, and the steps lost between the last step reached before the signal and the last
step recorded), and the /dev/shm files before and after. By hand, "exit code" is the clock's
(every process's code is in the JSON rows), a stopped process stays stopped (nobody is there
to end it: "all exited" is then the others) and is killed by this script afterwards.

  bench/faults/fault_matrix.py [--kinds plant,controller,...] [--signals KILL,STOP]
                               [--duration-s S] [--domain N] [--smoke] [--by-hand] [--json FILE]
                               [--liveliness-s S]

Binaries from MAGLEV_BIN_DIR (default build/bin). Prints a markdown table (docs/reliability.md).
"""
import argparse
import json
import os
import pty
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("MAGLEV_BIN_DIR", os.path.join(ROOT, "build", "bin"))
KINDS = ["plant", "sensors", "controller", "amplifier", "recorder", "clock"]
FAILURE = re.compile(r"run aborted|run failed|stopped responding|lost the clock|failed \(exit|"
                     r"killed by signal|stopped by signal|signalled")
PROGRESS = re.compile(r"step (\d+)/(\d+)[ \[]")


class Output:
    """The lines of one output stream (a pty or a pipe), time-stamped, read on a thread;
    the latest progress line's step and total."""

    def __init__(self, fd, label=""):
        self.fd, self.label = fd, label
        self.lines = []  # (monotonic time, text)
        self.step, self.total = 0, 1
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self):
        buffer = b""
        while True:
            try:
                chunk = os.read(self.fd, 4096)
            except OSError:  # EIO: every writer of the terminal has gone
                break
            if not chunk:
                break
            buffer += chunk
            parts = re.split(rb"[\r\n]", buffer)
            buffer = parts.pop()
            for part in parts:
                text = self.label + part.decode(errors="replace")
                self.lines.append((time.monotonic(), text))
                m = PROGRESS.search(text)
                if m:
                    self.step, self.total = int(m.group(1)), int(m.group(2))

    def close(self):
        self.thread.join(timeout=5)
        os.close(self.fd)


class SupervisedLaunch:
    """maglev-run, on a pseudo-terminal: it redraws its progress line at every update there
    (every 5 s only into a pipe), which is how this finds 40 % of the run."""

    def __init__(self, argv):
        master, slave = pty.openpty()
        self.run = subprocess.Popen(argv + ["--progress-interval", "0.05"], stdout=slave,
                                    stderr=slave, stdin=subprocess.DEVNULL)
        os.close(slave)
        self.outputs = [Output(master)]

    def progress(self):
        return self.outputs[0].step, self.outputs[0].total

    def finished(self):
        return self.run.poll() is not None

    def exit_codes(self):
        return {"maglev-run": self.run.wait()}

    def exit_code(self):
        return self.run.wait()


class HandLaunch:
    """Each command of `maglev-run --print-commands`, a process of its own (its own process
    group, as if started in another terminal), its output on a pipe."""

    def __init__(self, argv):
        listing = subprocess.run(argv + ["--print-commands"], capture_output=True, text=True,
                                 check=True)
        self.procs, self.outputs = {}, []
        for line in listing.stdout.splitlines():
            words = line.split()
            if not words:
                continue
            name = (words[words.index("--participant") + 1] if "--participant" in words
                    else "clock")
            if name == "clock":
                words += ["--progress-interval", "0.05"]
            read, write = os.pipe()
            self.procs[name] = subprocess.Popen(words, stdout=write, stderr=write,
                                                stdin=subprocess.DEVNULL,
                                                start_new_session=True)
            os.close(write)
            self.outputs.append(Output(read, f"[{name}] "))

    def progress(self):
        clock = self.outputs[-1]
        return clock.step, clock.total

    def finished(self):
        return all(p.poll() is not None for p in self.procs.values())

    def exit_codes(self):
        return {name: p.wait() for name, p in self.procs.items()}

    def exit_code(self):
        return self.procs["clock"].wait()


def processes_of(scenario):
    """pid -> argv of every process whose command line names the scenario file."""
    found = {}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            argv = open(f"/proc/{pid}/cmdline", "rb").read().split(b"\0")
        except OSError:
            continue
        words = [a.decode(errors="replace") for a in argv if a]
        if scenario in words and not words[0].endswith("maglev-run"):
            found[int(pid)] = words
    return found


def target_pids(scenario, kind):
    out = []
    for pid, words in processes_of(scenario).items():
        if kind == "clock" and os.path.basename(words[0]) == "maglev-clock":
            out.append(pid)
        elif "--participant" in words and words[words.index("--participant") + 1] == kind:
            out.append(pid)
    return out


def shm_files():
    return len([f for f in os.listdir("/dev/shm") if "fastrtps" in f])


def one_case(tmp, args, kind, sig):
    scenario = os.path.join(tmp, "faults.pbtxt")
    recording = os.path.join(tmp, f"{kind}-{sig}.mcap")
    if os.path.exists(recording):
        os.remove(recording)
    shm_before = shm_files()
    argv = [os.path.join(BIN, "maglev-run"), scenario, "--domain", str(args.domain), "--record",
            recording]
    start = time.monotonic()
    launch = HandLaunch(argv) if args.by_hand else SupervisedLaunch(argv)
    signalled_at = None
    step_at_signal = None
    signum = signal.SIGKILL if sig == "KILL" else signal.SIGSTOP
    stopped = []
    while not launch.finished() and signalled_at is None:
        step, total = launch.progress()
        if step >= 0.4 * total and total > 1:
            pids = target_pids(scenario, kind)
            if pids:
                step_at_signal = step
                for pid in pids:
                    os.kill(pid, signum)
                signalled_at = time.monotonic()
                stopped = pids if sig == "STOP" else []
                break
        if time.monotonic() - start > 120:
            break
        time.sleep(0.002)
    # Until every process of the launch is gone (a stopped one is killed after 20 s). By hand
    # nobody ends a stopped process: the others' exit is what counts, then it is killed here.
    all_exited_at = None
    left_stopped = False
    while True:
        alive = processes_of(scenario)
        if args.by_hand and stopped:
            if set(alive) <= set(stopped):
                all_exited_at = time.monotonic()
                left_stopped = bool(alive)
                for pid in alive:
                    os.kill(pid, signal.SIGKILL)
                stopped = []
                continue
        elif not alive and launch.finished():
            all_exited_at = all_exited_at or time.monotonic()
            break
        if signalled_at and time.monotonic() - signalled_at > 20:
            for pid in alive:
                os.kill(pid, signal.SIGKILL)
        time.sleep(0.002)
    code = launch.exit_code()
    codes = launch.exit_codes()
    for output in launch.outputs:
        output.close()
    lines = sorted(line for output in launch.outputs for line in output.lines)
    detected = next((t for t, text in lines if signalled_at and t >= signalled_at and
                     FAILURE.search(text)), None)
    after = [text for t, text in lines if signalled_at and t >= signalled_at]
    named = any(kind in text and FAILURE.search(text) for text in after)
    if args.verbose:
        for t, text in lines:
            if signalled_at and t >= signalled_at:
                print(f"  +{(t - signalled_at) * 1e3:7.1f} ms  {text}", file=sys.stderr)
    info = subprocess.run([os.path.join(BIN, "maglev-rec"), "info", recording, "--json"],
                          capture_output=True, text=True)
    rec = {"readable": info.returncode == 0}
    if info.returncode != 0:
        # A killed recorder cannot close its file: what maglev-rec recover saves of it.
        recovered = recording + ".recovered.mcap"
        subprocess.run([os.path.join(BIN, "maglev-rec"), "recover", recording, recovered],
                       capture_output=True, text=True)
        info = subprocess.run([os.path.join(BIN, "maglev-rec"), "info", recovered, "--json"],
                              capture_output=True, text=True)
        rec["recovered"] = info.returncode == 0
    if info.returncode == 0:
        d = json.loads(info.stdout)
        rec.update(last_step=d.get("last_step"), end=(d.get("end") or {}).get("reason"))
    time.sleep(0.3)  # maglev-run's shared-memory sweep has run; let the kernel settle
    row = {
        "kind": kind, "signal": sig, "by_hand": args.by_hand, "exit_code": code,
        "exit_codes": codes, "left_stopped": left_stopped,
        "step_at_signal": step_at_signal,
        "detection_ms": None if detected is None else round((detected - signalled_at) * 1e3),
        "all_exited_ms": None if signalled_at is None else round((all_exited_at - signalled_at) * 1e3),
        "named": named,
        "recording": rec,
        "steps_lost": (None if step_at_signal is None or rec.get("last_step") is None
                       else max(0, step_at_signal - rec["last_step"])),
        "shm_before": shm_before, "shm_after": shm_files(),
    }
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kinds", default=",".join(KINDS))
    parser.add_argument("--signals", default="KILL,STOP")
    parser.add_argument("--duration-s", type=float, default=3.0)
    parser.add_argument("--domain", type=int, default=218)
    parser.add_argument("--smoke", action="store_true")
    parser.add_argument("--liveliness-s", type=float,
                        help="the run's lockstep.liveliness_timeout_s (default: the scenario's)")
    parser.add_argument("--by-hand", action="store_true",
                        help="start the processes from --print-commands, without maglev-run")
    parser.add_argument("--json")
    parser.add_argument("--verbose", action="store_true", help="print the run's output after the signal")
    args = parser.parse_args()
    if args.smoke:
        args.kinds, args.signals, args.duration_s = "controller", "KILL", 1.0
    with tempfile.TemporaryDirectory(prefix="maglev-fault-matrix-") as tmp:
        text = open(os.path.join(ROOT, "scenarios", "bogie_damped.pbtxt")).read()
        text = text.replace("duration_s: 3.0", f"duration_s: {args.duration_s}", 1)
        if args.liveliness_s is not None:
            text = text.replace("lockstep {", f"lockstep {{\n  liveliness_timeout_s: {args.liveliness_s}", 1)
        open(os.path.join(tmp, "faults.pbtxt"), "w").write(text)
        rows = []
        for kind in args.kinds.split(","):
            for sig in args.signals.split(","):
                row = one_case(tmp, args, kind, sig)
                time.sleep(0.5)  # the previous case's ports and participants are gone
                rows.append(row)
                print(json.dumps(row), file=sys.stderr, flush=True)
    print("| process | signal | detected after | all exited after | exit code | culprit named |"
          " recording | steps lost | /dev/shm before → after |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        rec = r["recording"]
        if rec["readable"]:
            recording = f"readable, to step {rec.get('last_step')}, ended {rec.get('end')}"
        elif rec.get("recovered"):
            recording = f"unclosed; `maglev-rec recover` keeps steps to {rec.get('last_step')}"
        else:
            recording = "NOT readable, not recoverable"
        codes = r["exit_code"]
        if r["by_hand"]:  # each process's code: "1 clock; 2 plant, ...; -9 sensors"
            by_code = {}
            for name, c in r["exit_codes"].items():
                by_code.setdefault(c, []).append(name)
            codes = "; ".join(f"{c} {', '.join(names)}" for c, names in sorted(by_code.items()))
        print(f"| {r['kind']} | SIG{r['signal']} | {r['detection_ms']} ms | {r['all_exited_ms']} ms |"
              f" {codes} | {'yes' if r['named'] else 'NO'} | {recording} |"
              f" {r['steps_lost']} | {r['shm_before']} → {r['shm_after']} |")
    if args.json:
        json.dump(rows, open(args.json, "w"), indent=2)
    bad = [r for r in rows if r["step_at_signal"] is None or r["exit_code"] == 0 or
           any(c == 0 for n, c in r["exit_codes"].items() if n != r["kind"]) or
           not (r["recording"]["readable"] or r["recording"].get("recovered"))]
    if bad:
        sys.exit(f"fault_matrix: {len(bad)} case(s) where the signal missed, the run exited 0 or "
                 "the recording is lost")


if __name__ == "__main__":
    main()
