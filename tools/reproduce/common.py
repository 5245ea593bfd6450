"""Shared helpers of the reproduction scripts (python3, standard library only).

Everything a report says comes from a real run of the product: these helpers run the
product's executables (and log every command, so the reports can cite it), read the CSV that
`maglev-rec export` writes (one column per IDL field, "name [unit]" headers, SI units) and
compute the few signal statistics the reports need.
"""

import csv
import json
import math
import os
import shlex
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
OUT = os.path.join(ROOT, 'out', 'reproduce')
# scripts/reproduce runs the product from a snapshot of build/bin (hard links taken under the build
# lock), so that a rebuild by someone else during the run cannot swap binaries half-way; the
# reports show the commands as build/bin/… all the same.
BUILD_BIN = os.path.join(ROOT, 'build', 'bin')
BIN = os.environ.get('MAGLEV_REPRODUCE_BIN', BUILD_BIN)
FIG = os.path.join(ROOT, 'docs', 'reproduction')

COMMANDS = []  # every product command run, in order: (argv as shown, seconds)


def rel(path):
    """A path as the reports show it: relative to the repository root."""
    p = os.path.abspath(path)
    return os.path.relpath(p, ROOT) if p.startswith(ROOT) else p


def shown(argv):
    out = []
    for a in argv:
        if a.startswith(BIN + os.sep) or a.startswith(BUILD_BIN + os.sep):
            a = 'build/bin/' + os.path.basename(a)
        elif os.path.isabs(a):
            a = rel(a)
        out.append(a)
    return ' '.join(shlex.quote(a) for a in out)


def run(argv, check=True, capture=True):
    """Runs a product command from the repository root; returns (exit code, stdout, stderr)."""
    t0 = time.monotonic()
    r = subprocess.run(argv, cwd=ROOT, capture_output=capture, text=True)
    COMMANDS.append((shown(argv), time.monotonic() - t0, r.returncode))
    if check and r.returncode != 0:
        sys.stderr.write(f'command failed ({r.returncode}): {shown(argv)}\n{r.stdout}\n{r.stderr}\n')
        raise SystemExit(1)
    return r.returncode, r.stdout, r.stderr


def tool(name):
    return os.path.join(BIN, name)


def model_json(*args):
    """`maglev-model ARGS` parsed."""
    _, out, _ = run([tool('maglev-model')] + list(args))
    return json.loads(out)


def ensure_dirs():
    os.makedirs(OUT, exist_ok=True)
    os.makedirs(FIG, exist_ok=True)


class Table:
    """Columns of one `maglev-rec export` CSV: t (s) and each field by its IDL path."""

    def __init__(self, path):
        with open(path, newline='') as f:
            reader = csv.reader(f)
            header = next(reader)
            self.names = [h.split(' [')[0] for h in header]
            cols = [[] for _ in header]
            for row in reader:
                for i, v in enumerate(row):
                    cols[i].append(float(v))
        self.cols = dict(zip(self.names, cols))
        self.t = self.cols['time_s']
        self.path = path

    def __getitem__(self, name):
        return self.cols[name]

    def index(self, t):
        """Index of the first sample at or after t (s)."""
        lo, hi = 0, len(self.t)
        while lo < hi:
            mid = (lo + hi) // 2
            if self.t[mid] < t - 1e-9:
                lo = mid + 1
            else:
                hi = mid
        return lo

    def at(self, name, t):
        return self.cols[name][min(self.index(t), len(self.t) - 1)]

    def window(self, name, t0, t1):
        i0, i1 = self.index(t0), self.index(t1)
        return self.t[i0:i1], self.cols[name][i0:i1]


KEEP_CSV = os.environ.get('MAGLEV_REPRODUCE_KEEP_CSV', '') not in ('', '0')


def export(mcap, topic, csv_path):
    """`maglev-rec export` of one topic, read back. The CSV (tens of MB per bogie run) is deleted
    once read unless MAGLEV_REPRODUCE_KEEP_CSV=1: the recording stays, and the same command
    regenerates it."""
    run([tool('maglev-rec'), 'export', mcap, '--topic', topic, '--csv', csv_path])
    table = Table(csv_path)
    if not KEEP_CSV:
        os.remove(csv_path)
    return table


def extremum(ts, xs, kind):
    """(value, time) of the min or max."""
    best = min if kind == 'min' else max
    i = best(range(len(xs)), key=lambda k: xs[k])
    return xs[i], ts[i]


def peak_deviation(ts, xs, ref):
    """The largest |x - ref| with its sign and time."""
    i = max(range(len(xs)), key=lambda k: abs(xs[k] - ref))
    return xs[i] - ref, ts[i]


def first_move_sign(xs, ref, fraction=0.05):
    """Sign of the first deviation from ref larger than `fraction` of the largest one."""
    peak = max(abs(x - ref) for x in xs)
    if peak == 0.0:
        return 0
    for x in xs:
        if abs(x - ref) > fraction * peak:
            return 1 if x > ref else -1
    return 0


def settling(ts, xs, final, band=0.02, start=None):
    """Time after `start` (default: the first sample) of the last sample outside the band
    ±band·(largest |x - final|) around `final`; 0 when never outside."""
    peak = max(abs(x - final) for x in xs)
    if peak == 0.0:
        return 0.0
    tol = band * peak
    last = None
    for t, x in zip(ts, xs):
        if abs(x - final) > tol:
            last = t
    t0 = ts[0] if start is None else start
    return 0.0 if last is None else last - t0


def oscillation(ts, xs, centre, min_fraction=0.005):
    """Frequency (Hz) from the extrema of x - centre that alternate in sign, and the ratio of
    successive same-sign extrema (for the logarithmic decrement); None when it does not
    oscillate (fewer than three alternating extrema above min_fraction of the largest)."""
    d = [x - centre for x in xs]
    peak = max(abs(v) for v in d) if d else 0.0
    if peak == 0.0:
        return None
    ext = []  # (t, value) of local extrema, alternating in sign
    for k in range(1, len(d) - 1):
        if (d[k] >= d[k - 1] and d[k] > d[k + 1]) or (d[k] <= d[k - 1] and d[k] < d[k + 1]):
            if abs(d[k]) < min_fraction * peak:
                continue
            if ext and (ext[-1][1] > 0) == (d[k] > 0):
                if abs(d[k]) > abs(ext[-1][1]):
                    ext[-1] = (ts[k], d[k])
                continue
            ext.append((ts[k], d[k]))
    if len(ext) < 3:
        return None
    half_periods = [ext[i + 1][0] - ext[i][0] for i in range(len(ext) - 1)]
    # Use the first few half periods (where the signal is far above rounding and noise).
    use = half_periods[:6]
    f = 1.0 / (2.0 * sum(use) / len(use))
    ratios = [abs(ext[i + 2][1] / ext[i][1]) for i in range(min(4, len(ext) - 2)) if ext[i][1] != 0]
    return {'frequency_hz': f, 'extrema': len(ext), 'decrement_ratio': ratios}


def damping_from_decrement(ratio):
    """ζ from the ratio of successive same-sign peaks (one period apart)."""
    if ratio <= 0 or ratio >= 1:
        return None
    delta = -math.log(ratio)
    return delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)


def fit_exponential_rate(ts, xs):
    """Least-squares slope of ln|x| against t (1/s)."""
    pts = [(t, math.log(abs(x))) for t, x in zip(ts, xs) if x != 0.0]
    n = len(pts)
    mt = sum(p[0] for p in pts) / n
    my = sum(p[1] for p in pts) / n
    sxx = sum((p[0] - mt) ** 2 for p in pts)
    sxy = sum((p[0] - mt) * (p[1] - my) for p in pts)
    return sxy / sxx


def decimate(ts, cols, every):
    return [ts[i] for i in range(0, len(ts), every)], [[c[i] for i in range(0, len(ts), every)] for c in cols]


def write_dat(path, ts, cols, every=1):
    with open(path, 'w') as f:
        for i in range(0, len(ts), every):
            f.write(' '.join(repr(c[i]) for c in [ts] + cols) + '\n')


def gnuplot(script_path, text):
    with open(script_path, 'w') as f:
        f.write(text)
    r = subprocess.run(['gnuplot', script_path], cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(f'gnuplot failed on {rel(script_path)}:\n{r.stderr}\n')
        raise SystemExit(1)


def fmt(x, digits=3):
    if x is None:
        return '—'
    if isinstance(x, str):
        return x
    return f'{x:.{digits}f}'


def sig(x, digits=4):
    if x is None:
        return '—'
    return f'{x:.{digits}g}'


# --- 2x2 eigen-decomposition (the rig's linearisation splits into 2x2 stiffness blocks).

def eig2(m):
    """Eigenvalues and eigenvectors of a real 2x2 matrix [[a, b], [c, d]] (real case only)."""
    (a, b), (c, d) = m
    tr, det = a + d, a * d - b * c
    disc = tr * tr / 4 - det
    if disc < 0:
        raise ValueError('complex eigenvalues')
    r = math.sqrt(disc)
    out = []
    for mu in (tr / 2 + r, tr / 2 - r):
        # (a - mu) v0 + b v1 = 0
        if abs(b) > abs(c):
            v = (b, mu - a) if abs(b) + abs(mu - a) > 0 else (1.0, 0.0)
        else:
            v = (mu - d, c) if abs(c) + abs(mu - d) > 0 else (0.0, 1.0)
        n = math.hypot(*v)
        v = (v[0] / n, v[1] / n)
        if v[0] < 0 or (v[0] == 0 and v[1] < 0):
            v = (-v[0], -v[1])
        out.append((mu, v))
    return out
