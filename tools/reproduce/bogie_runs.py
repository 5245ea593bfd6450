"""Runs the bogie reproduction scenarios (scenarios/paper/bogie_*.pbtxt and the shipped
bogie_passive / bogie_damped) with the product and computes every number the bogie report
puts beside the paper's. Results: out/reproduce/bogie/results.json (used by bogie_report.py).
"""

import json
import math
import os

import common as C

OUT = os.path.join(C.OUT, 'bogie')
DEG = 180.0 / math.pi

# name -> scenario file (relative to the repository root)
PAPER = [
    'bogie_step1_physical', 'bogie_step1_physical_linear', 'bogie_step1_paper_eq20',
    'bogie_step1_down_physical', 'bogie_step1_down_paper_eq20',
    'bogie_step2_physical', 'bogie_step2_physical_linear', 'bogie_step2_paper_eq20',
    'bogie_step3_physical', 'bogie_step3_paper_eq20',
    'bogie_ball_centre_physical', 'bogie_ball_centre_paper_eq20', 'bogie_ball_centre_damped',
    'bogie_ball_poles_physical', 'bogie_ball_poles_paper_eq20',
    'bogie_ball_poles_placed_physical', 'bogie_ball_poles_placed_paper_eq20',
]
SHIPPED = ['bogie_passive', 'bogie_damped']

SIGNALS = ['z', 'alpha', 'beta', 'g1', 'g2', 'g3', 'g4']


class Run:
    """One product run: its summary (maglev-rec summary --json), its exit status and its
    bogie/truth samples in report units (mm, degrees, N, N·m)."""

    def __init__(self, name, scenario):
        self.name = name
        self.scenario = scenario
        self.mcap = os.path.join(OUT, name + '.mcap')
        if os.path.exists(self.mcap):
            os.remove(self.mcap)
        code, out, err = C.run([C.tool('maglev-run'), scenario, '--fused', '--record', self.mcap],
                               check=False)
        self.exit_code = code
        self.failure = None
        if code != 0:
            lines = [l for l in (err + out).splitlines() if 'error' in l]
            self.failure = lines[-1].split('maglev-run: ')[-1] if lines else f'exit code {code}'
        _, s, _ = C.run([C.tool('maglev-rec'), 'summary', self.mcap, '--json'])
        self.summary = json.loads(s)
        t = C.export(self.mcap, 'bogie/truth', os.path.join(OUT, name + '.truth.csv'))
        self.table = t
        self.t = t.t
        self.s = {
            'z': [v * 1e3 for v in t['z_m']],
            'alpha': [v * DEG for v in t['alpha_rad']],
            'beta': [v * DEG for v in t['beta_rad']],
        }
        for i in range(4):
            self.s[f'g{i + 1}'] = [v * 1e3 for v in t[f'pole_gap_m[{i}]']]
            self.s[f'F{i + 1}'] = t[f'pole_force_n[{i}]']
            self.s[f'L{i + 1}'] = t[f'disturbance.pole_load_n[{i}]']
            self.s[f'coil{i + 1}'] = t[f'coil_force_n[{i}]']
        self.s['fz'] = t['disturbance.force_z_n']
        self.s['ta'] = t['disturbance.torque_alpha_nm']
        self.s['tb'] = t['disturbance.torque_beta_nm']
        self.end_s = self.t[-1]

    def idx(self, t):
        return self.table.index(t)

    def w(self, sig, t0, t1):
        i0, i1 = self.idx(t0), self.idx(t1)
        return self.t[i0:i1], self.s[sig][i0:i1]

    def at(self, sig, t):
        return self.s[sig][min(self.idx(t), len(self.t) - 1)]

    def mean(self, sig, t0, t1):
        _, xs = self.w(sig, t0, t1)
        return sum(xs) / len(xs)

    def window(self, t0, t1, settle_from=None):
        """Statistics of every signal over [t0, t1): value before, min/max with times, the
        static value at the end (mean of the last 20 ms), the signed peak deviation from the
        value before, the direction of the first move, 2 % and 5 % settling after t0 about the
        end value, and the oscillation frequency about it."""
        out = {}
        for sig in SIGNALS:
            ts, xs = self.w(sig, t0, t1)
            pre = self.at(sig, t0)
            end = self.mean(sig, t1 - 0.02, t1)
            lo, tlo = C.extremum(ts, xs, 'min')
            hi, thi = C.extremum(ts, xs, 'max')
            dev, tdev = C.peak_deviation(ts, xs, pre)
            osc = C.oscillation(ts, xs, end)
            out[sig] = {
                'pre': pre, 'end': end, 'min': lo, 't_min': tlo, 'max': hi, 't_max': thi,
                'peak_dev': dev, 't_peak_dev': tdev, 'amplitude': abs(dev),
                'first_move': C.first_move_sign(xs, pre),
                'settle_2pct_s': C.settling(ts, xs, end, 0.02, settle_from),
                'settle_5pct_s': C.settling(ts, xs, end, 0.05, settle_from),
                'frequency_hz': osc['frequency_hz'] if osc else None,
            }
        return out


def order(stats, poles=(1, 2, 3, 4)):
    """Poles by oscillation amplitude (peak |deviation| from the value before), largest
    first, e.g. 'z1, z3, z2, z4' (strict, whatever the margin: the report shows the
    amplitudes)."""
    amps = sorted(((stats[f'g{p}']['amplitude'], p) for p in poles), reverse=True)
    return ', '.join(f'z{p}' for _, p in amps)


def directions(stats):
    names = {1: 'up', -1: 'down', 0: '0'}
    return {sig: names[stats[sig]['first_move']] for sig in SIGNALS}


def linear_modes(m, ja, jb, c1, c2, c3, a, b, k_pole, paper_eq20):
    """Poles of the three decoupled second-order rows (Eq. 14 / Eq. 20): for each DOF the
    natural frequency, damping ratio, damped frequency and the two poles."""
    kz = 4.0 * k_pole
    if paper_eq20:
        kpaper = 4.0 * k_pole  # F'_Z of Eq. (20): four times the per-pole stiffness
        rows = {'z': (1.0, c1 / m, 4.0 * kpaper / m),
                'alpha': (1.0, c2 / ja, 1000.0 * 4.0 * a * a * kpaper / m),
                'beta': (1.0, c3 / jb, 1000.0 * 4.0 * b * b * kpaper / m)}
    else:
        rows = {'z': (m, c1, kz), 'alpha': (ja, c2, 4.0 * a * a * k_pole),
                'beta': (jb, c3, 4.0 * b * b * k_pole)}
    out = {}
    for dof, (mass, damp, stiff) in rows.items():
        wn = math.sqrt(stiff / mass)
        zeta = damp / (2.0 * math.sqrt(stiff * mass))
        disc = damp * damp - 4 * mass * stiff
        if disc < 0:
            re = -damp / (2 * mass)
            im = math.sqrt(-disc) / (2 * mass)
            poles = [complex(re, im), complex(re, -im)]
            fd = im / (2 * math.pi)
        else:
            r = math.sqrt(disc)
            poles = [(-damp + r) / (2 * mass), (-damp - r) / (2 * mass)]
            fd = None
        out[dof] = {'wn_rad_s': wn, 'fn_hz': wn / (2 * math.pi), 'zeta': zeta,
                    'fd_hz': fd, 'poles': [[p.real, p.imag] if isinstance(p, complex) else [p, 0.0] for p in poles],
                    'decay_rate_1_s': damp / (2 * mass)}
    return out


def eq2_force(z, g_cal=1000.0):
    """Seed 000 Eq. (2) per pole with Table 2 (SI) times the calibration, computed here
    independently of the product."""
    k1, br, w, l, d, k2, n = 0.04935, 1.35, 0.012, 0.100, 0.020, 0.4424, 4
    mu0 = 4e-7 * math.pi
    k = 2 * math.pi / (n * w)
    return g_cal * 10 * k1 ** 2 * br ** 2 * w * l * (1 - math.exp(-k * d)) ** 2 * math.exp(-2 * k * k2 * z) / (math.pi ** 2 * mu0)


def eq2_equilibrium(m=64.379, g=9.81):
    k = 2 * math.pi / 0.048
    return math.log(4 * eq2_force(0.0) / (m * g)) / (2 * k * 0.4424)


def main():
    C.ensure_dirs()
    os.makedirs(OUT, exist_ok=True)
    runs = {}
    for name in PAPER:
        runs[name] = Run(name, f'scenarios/paper/{name}.pbtxt')
    for name in SHIPPED:
        runs[name] = Run(name, f'scenarios/{name}.pbtxt')
    R = {'runs': {}}
    for name, r in runs.items():
        R['runs'][name] = {'scenario': r.scenario, 'exit_code': r.exit_code, 'failure': r.failure,
                           'end_s': r.end_s, 'digest': r.summary.get('digest')}

    # ---- equilibrium and stiffness (physical) from the product's own samples
    p1 = runs['bogie_step1_physical']
    lin = runs['bogie_step2_physical_linear']
    z0 = p1.at('z', 0.0)
    F0 = p1.at('F1', 0.0)
    # The linearised run's pole force is F0 + F'(g - g0) exactly: F' from a sample with a gap change.
    i = lin.idx(1.2)
    k_pole = (lin.s['F1'][i] - lin.s['F1'][0]) / ((lin.s['g1'][i] - lin.s['g1'][0]) * 1e-3)
    # The nonlinear run's local slope at the equilibrium (central difference over ±1 µm would need
    # samples there; the 16 N pole load moves pole 1 by < 1 mm: use the secant and the exponent).
    R['equilibrium'] = {
        'z0_physical_mm': z0, 'z0_paper_eq20_mm': runs['bogie_step1_paper_eq20'].at('z', 0.0),
        'pole_force_n': F0, 'weight_per_pole_n': 64.379 * 9.81 / 4,
        'pole_stiffness_n_per_m': k_pole,
        'eq2_z0_g981_mm': eq2_equilibrium(g=9.81) * 1e3, 'eq2_z0_g980_mm': eq2_equilibrium(g=9.80) * 1e3,
        'eq2_z0_strict_si_force_n': eq2_force(0.02723, 1.0),
        'eq2_force_at_27_23_n': eq2_force(0.02723),
        'eq2_stiffness_n_per_m': -2 * (2 * math.pi / 0.048) * 0.4424 * eq2_force(z0 * 1e-3),
    }
    par = dict(m=64.379, ja=5.9199, jb=2.1441, c1=654.1872, c2=676.4173, c3=733.8691, a=0.300, b=0.185)
    kp = abs(k_pole)
    R['modes'] = {'physical': linear_modes(k_pole=kp, paper_eq20=False, **par),
                  'paper_eq20': linear_modes(k_pole=kp, paper_eq20=True, **par)}

    # ---- modes measured from the runs
    meas = {}
    pl = runs['bogie_step1_physical_linear']
    for conv, run_lin in (('physical', pl), ('paper_eq20', runs['bogie_step1_paper_eq20'])):
        ts, xs = run_lin.w('z', 1.5, 3.0)
        osc = C.oscillation(ts, xs, run_lin.at('z', 0.0))
        zeta = C.damping_from_decrement(osc['decrement_ratio'][0]) if osc and osc['decrement_ratio'] else None
        meas[conv] = {'z_fd_hz': osc['frequency_hz'] if osc else None, 'z_zeta': zeta}
    # physical pitch / roll: overdamped, the slow pole from the decay after the torque ends
    ts, xs = pl.w('alpha', 3.6, 4.4)
    meas['physical']['alpha_slow_pole'] = C.fit_exponential_rate(ts, xs)
    ts, xs = pl.w('beta', 5.8, 6.9)
    meas['physical']['beta_slow_pole'] = C.fit_exponential_rate(ts, xs)
    osc_a = C.oscillation(*runs['bogie_step1_paper_eq20'].w('alpha', 3.0, 3.5),
                          runs['bogie_step1_paper_eq20'].mean('alpha', 3.45, 3.5))
    osc_b = C.oscillation(*runs['bogie_step1_paper_eq20'].w('beta', 5.0, 5.5),
                          runs['bogie_step1_paper_eq20'].mean('beta', 5.45, 5.5))
    meas['paper_eq20']['alpha_fd_hz'] = osc_a['frequency_hz'] if osc_a else None
    meas['paper_eq20']['beta_fd_hz'] = osc_b['frequency_hz'] if osc_b else None
    meas['paper_eq20']['alpha_zeta'] = C.damping_from_decrement(osc_a['decrement_ratio'][0]) if osc_a else None
    meas['paper_eq20']['beta_zeta'] = C.damping_from_decrement(osc_b['decrement_ratio'][0]) if osc_b and osc_b['decrement_ratio'] else None
    # nonlinear physical: the vertical frequency while loaded (160 N up) and after release
    for name in ('bogie_step1_physical', 'bogie_step1_physical_linear', 'bogie_step1_down_physical'):
        r = runs[name]
        o_load = C.oscillation(*r.w('z', 1.0, 1.5), r.mean('z', 1.45, 1.5))
        o_free = C.oscillation(*r.w('z', 1.5, 3.0), r.at('z', 0.0))
        meas.setdefault('step1_vertical', {})[name] = {
            'loaded_hz': o_load['frequency_hz'] if o_load else None,
            'free_hz': o_free['frequency_hz'] if o_free else None,
            'loaded_static_mm': r.mean('z', 1.45, 1.5) - r.at('z', 0.0)}
    R['measured_modes'] = meas

    # ---- Step 1
    st1 = {}
    for name in ('bogie_step1_physical', 'bogie_step1_physical_linear', 'bogie_step1_paper_eq20',
                 'bogie_step1_down_physical', 'bogie_step1_down_paper_eq20'):
        r = runs[name]
        z_ref = r.at('z', 0.0)
        st1[name] = {
            'z0': z_ref,
            'win_z': r.window(1.0, 3.0), 'win_alpha': r.window(3.0, 5.0), 'win_beta': r.window(5.0, 7.0),
            # coupling: the largest excursion of the DOFs that are not driven
            'coupling': {
                'alpha_during_z_deg': max(abs(v) for v in r.w('alpha', 1.0, 3.0)[1]),
                'beta_during_z_deg': max(abs(v) for v in r.w('beta', 1.0, 3.0)[1]),
                'z_during_alpha_mm': max(abs(v - z_ref) for v in r.w('z', 3.0, 5.0)[1]),
                'beta_during_alpha_deg': max(abs(v) for v in r.w('beta', 3.0, 5.0)[1]),
                'z_during_beta_mm': max(abs(v - z_ref) for v in r.w('z', 5.0, 7.0)[1]),
                'alpha_during_beta_deg': max(abs(v) for v in r.w('alpha', 5.0, 7.0)[1]),
            },
            'alpha_static_deg': r.mean('alpha', 3.45, 3.5), 'beta_static_deg': r.mean('beta', 5.45, 5.5),
            'alpha_peak_deg': max(r.w('alpha', 3.0, 5.0)[1]), 'beta_peak_deg': max(r.w('beta', 5.0, 7.0)[1]),
            'pole_dev_alpha_um': max(abs(v - z_ref) for v in r.w('g1', 3.0, 5.0)[1]) * 1e3,
            'pole_dev_beta_um': max(abs(v - z_ref) for v in r.w('g1', 5.0, 7.0)[1]) * 1e3,
        }
    R['step1'] = st1

    # ---- Step 2: per pole window, loaded part and whole window
    st2 = {}
    for name in ('bogie_step2_physical', 'bogie_step2_physical_linear', 'bogie_step2_paper_eq20'):
        r = runs[name]
        per = {}
        for n in range(1, 5):
            t0 = 1.0 + 2 * (n - 1)
            whole = r.window(t0, t0 + 2.0)
            loaded = r.window(t0, t0 + 0.5)
            per[n] = {'whole': whole, 'loaded': loaded, 'order': order(whole),
                      'order_loaded_static': order_static(loaded), 'directions': directions(whole),
                      'alpha_amp_deg': whole['alpha']['amplitude'], 'beta_amp_deg': whole['beta']['amplitude'],
                      'alpha_hz': loaded['alpha']['frequency_hz'], 'beta_hz': loaded['beta']['frequency_hz']}
        st2[name] = per
    R['step2'] = st2

    # ---- Step 3
    st3 = {}
    for name in ('bogie_step3_physical', 'bogie_step3_paper_eq20'):
        r = runs[name]
        w1 = r.window(1.0, 2.0)
        w2 = r.window(2.0, 3.0)
        w3 = r.window(3.0, 5.0)
        st3[name] = {'w1': w1, 'w2': w2, 'w3': w3,
                     'order_w1': order(w1), 'order_w2': order(w2), 'order_w3': order(w3),
                     'w5': r.window(5.0, 6.0), 'w6': r.window(6.0, 7.0), 'w7': r.window(7.0, 9.0),
                     # z settled into 26.9 "at about 2.8 s": the time z last leaves ±0.01 mm of its end value
                     'z_w2_within_10um_s': last_outside(r, 'z', 2.0, 3.0, 0.01)}
    R['step3'] = st3

    # ---- Experiment
    ex = {}
    for name in ('bogie_ball_centre_physical', 'bogie_ball_centre_paper_eq20', 'bogie_ball_centre_damped'):
        r = runs[name]
        wc = r.window(0.1, 2.0)
        ex[name] = {'w': wc, 'z_min_mm': wc['z']['min'], 'z_drop_mm': wc['z']['min'] - wc['z']['pre'],
                    'settle_2pct_s': wc['z']['settle_2pct_s'], 'settle_5pct_s': wc['z']['settle_5pct_s'],
                    'freq_hz': wc['z']['frequency_hz'], 'directions': directions(wc),
                    'spread_pole_min_mm': max(wc[f'g{i}']['min'] for i in range(1, 5)) - min(wc[f'g{i}']['min'] for i in range(1, 5))}
    for name in ('bogie_ball_poles_physical', 'bogie_ball_poles_paper_eq20',
                 'bogie_ball_poles_placed_physical', 'bogie_ball_poles_placed_paper_eq20'):
        r = runs[name]
        per = {}
        for n in range(1, 5):
            t0 = 1.0 + 3 * (n - 1)
            if r.end_s < t0 + 1.5:
                per[n] = None
                continue
            loaded = r.window(t0, t0 + 1.5)
            removed = r.window(t0 + 1.5, t0 + 3.0)
            per[n] = {'loaded': loaded, 'removed': removed, 'order': order(loaded),
                      'directions': directions(loaded),
                      'settle_2pct_s': max(loaded[f'g{i}']['settle_2pct_s'] for i in range(1, 5)),
                      'settle_5pct_s': max(loaded[f'g{i}']['settle_5pct_s'] for i in range(1, 5)),
                      'freqs_hz': [loaded[f'g{i}']['frequency_hz'] for i in range(1, 5)],
                      'removal_amp_mm': max(removed[f'g{i}']['amplitude'] for i in range(1, 5))}
        ex[name] = {'per_pole': per, 'failure': r.failure, 'end_s': r.end_s,
                    'min_gap_mm': min(min(r.s[f'g{i}']) for i in range(1, 5))}
    R['experiment'] = ex

    # ---- hybrid (damped) vs passive: the product's own summary metrics
    hyb = {}
    for name in ('bogie_passive', 'bogie_damped', 'bogie_ball_centre_physical', 'bogie_ball_centre_damped'):
        r = runs[name]
        m = r.summary['metrics']
        z = m['bogie']['dof']['z']
        hyb[name] = {'peak_deviation_mm': z['peak_deviation'] * 1e3, 'peak_time_s': z['peak_time_s'],
                     'overshoot_pct': z['overshoot_pct'], 'settling_time_s': z['settling_time_s'],
                     'settled_at_s': z['settled_at_s'], 'rms_deviation_mm': z['rms_deviation'] * 1e3,
                     'final_mm': z['final'] * 1e3, 'reference_mm': z['reference'] * 1e3,
                     'coil_energy_j': m.get('coils', {}).get('energy_j', 0.0),
                     'peak_current_a': m.get('coils', {}).get('peak_current_a', 0.0),
                     'rms_current_a': m.get('coils', {}).get('rms_current_a', 0.0),
                     'peak_voltage_v': m.get('coil_commands', {}).get('peak_voltage_v', 0.0),
                     'min_gap_mm': min(m['bogie']['pole_gaps']['min']) * 1e3}
    R['hybrid'] = hyb

    # ---- the impulse paper_eq20 would survive: the linear model's pole response per unit impulse
    R['eq20_impulse_limit'] = eq20_impulse_limit()

    path = os.path.join(OUT, 'results.json')
    with open(path, 'w') as f:
        json.dump(R, f, indent=1, default=str)
    with open(path) as f:  # the report reads what was stored (string keys, as JSON has them)
        R = json.load(f)
    return runs, R


def order_static(stats):
    amps = sorted(((abs(stats[f'g{p}']['end'] - stats[f'g{p}']['pre']), p) for p in (1, 2, 3, 4)), reverse=True)
    return ', '.join(f'z{p}' for _, p in amps)


def last_outside(r, sig, t0, t1, tol):
    ts, xs = r.w(sig, t0, t1)
    end = r.mean(sig, t1 - 0.02, t1)
    last = t0
    for t, x in zip(ts, xs):
        if abs(x - end) > tol:
            last = t
    return last


def eq20_impulse_limit():
    """paper_eq20 is linear: run the pole-1 ball contact alone at 1/100 of its amplitude and
    scale, to find the largest contact impulse it survives (pole gap > 0 from 27 mm)."""
    src = open(os.path.join(C.ROOT, 'scenarios/paper/bogie_ball_poles_paper_eq20.pbtxt')).read()
    # Keep the first disturbance (the pole-1 contact) at 1/100 and drop the rest.
    head, rest = src.split('    disturbance {', 1)
    first, _ = rest.split('    }\n', 1)
    first = first.replace('amplitude: 241.02', 'amplitude: 2.4102')
    text = head + '    disturbance {' + first + '    }\n  }\n}\n'
    text = text.replace('duration_s: 13.0 ', 'duration_s: 2.0 ')
    text = text.replace('name: "bogie_ball_poles_paper_eq20"', 'name: "eq20_contact_scaled"')
    path = os.path.join(OUT, 'eq20_contact_scaled.pbtxt')
    with open(path, 'w') as f:
        f.write(text)
    mcap = os.path.join(OUT, 'eq20_contact_scaled.mcap')
    C.run([C.tool('maglev-run'), path, '--fused', '--record', mcap])
    t = C.export(mcap, 'bogie/truth', os.path.join(OUT, 'eq20_contact_scaled.truth.csv'))
    g = [v * 1e3 for v in t['pole_gap_m[0]']]
    dev = 27.0 - min(g)
    # at full amplitude the deviation is 100 x dev; the gap stays positive while 100 dev x s < 27
    return {'scenario': C.rel(path), 'pole1_drop_per_1pct_mm': dev,
            'full_contact_pole1_drop_mm': 100 * dev, 'surviving_fraction': 27.0 / (100 * dev),
            'surviving_impulse_n_s': 1.5344 * 27.0 / (100 * dev)}


if __name__ == '__main__':
    main()
