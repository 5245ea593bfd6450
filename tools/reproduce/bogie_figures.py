"""Figures of the bogie report in the paper's layout (inputs; z; alpha and beta; the four pole
gaps), one column per convention, drawn by gnuplot from the bogie/truth CSV exports. The
paper's reported values are dashed segments over the interval they refer to."""

import os

import common as C

OUT = os.path.join(C.OUT, 'bogie')
POLE_COLOURS = ['#8e44ad', '#27ae60', '#2980b9', '#e67e22']
PAPER_COLOUR = '#c0392b'


def dat(run, every):
    """Writes the decimated series gnuplot reads: t, f_z [N], tau_alpha, tau_beta [N·mm],
    loads 1..4 [N], z [mm], alpha, beta [deg], gaps 1..4 [mm], coil currents 1..4 [A]."""
    path = os.path.join(OUT, run.name + '.dat')
    s = run.s
    cols = [s['fz'], [v * 1e3 for v in s['ta']], [v * 1e3 for v in s['tb']],
            s['L1'], s['L2'], s['L3'], s['L4'], s['z'], s['alpha'], s['beta'],
            s['g1'], s['g2'], s['g3'], s['g4']] + [[f / 40.0 for f in s[f'coil{i}']] for i in range(1, 5)]
    C.write_dat(path, run.t, cols, every)
    return C.rel(path)


def q(text):
    return '"' + text.replace('"', '\\"') + '"'


def marks_file(name, c, row, marks):
    """The paper's values as dashed segments, in a data file (so gnuplot clips them to the
    panel): 't y colour' rows, one blank line between segments."""
    path = os.path.join(OUT, f'{name}.marks.{c}.{row}.dat')
    with open(path, 'w') as f:
        for t0, t1, y, colour in marks:
            rgb = int(colour.lstrip('#'), 16)
            f.write(f'{t0} {y} {rgb}\n{t1} {y} {rgb}\n\n')
    return C.rel(path)


def yrange(series, t_range, run, marks, include_marks):
    i0, i1 = run.idx(t_range[0]), run.idx(t_range[1])
    lo = min(min(run.s[k][i0:i1]) for k in series)
    hi = max(max(run.s[k][i0:i1]) for k in series)
    if include_marks:
        for _, _, y, _ in marks:
            lo, hi = min(lo, y), max(hi, y)
    if hi - lo < 1e-12:
        lo, hi = lo - 1, hi + 1
    pad = 0.06 * (hi - lo)
    return lo - pad, hi + pad


ROWS = {1: ('z', ['z']), 2: ('ab', ['alpha', 'beta']), 3: ('gaps', ['g1', 'g2', 'g3', 'g4'])}


def figure(name, title, columns, t_range, inputs='dof', marks=None, size=(1000, 1100)):
    """columns: [(run, column title, every, show the paper's values in full)]; marks: the
    paper's values {'z': [(t0, t1, y, colour)], 'ab': [...], 'gaps': [...]} (the same for
    every column; a column whose flag is False keeps its own range and clips them)."""
    marks = marks or {}
    files = [dat(run, every) for run, _, every, _ in columns]
    png = os.path.join(C.FIG, name + '.png')
    ncol = len(columns)
    g = [f'set terminal pngcairo noenhanced size {size[0]},{size[1]} font "DejaVu Sans,9"',
         f'set output {q(C.rel(png))}',
         f'set multiplot layout 4,{ncol} title {q(title)} margins 0.08,0.98,0.05,0.93 spacing 0.08,0.05',
         'set grid lc rgb "#dddddd"', 'set key top right font ",8" samplen 2',
         f'set xrange [{t_range[0]}:{t_range[1]}]']
    panels = []
    for row in range(4):
        for c, ((run, ctitle, _, full), f) in enumerate(zip(columns, files)):
            p = []
            if row == 0:
                p.append(f'set title {q(ctitle)}')
                if inputs == 'dof':
                    p += ['set ylabel "f_z [N], τ [N·mm]"', 'set yrange [*:*]',
                          f'plot {q(f)} u 1:2 w l lw 1.5 lc rgb "#333333" t "f_z", '
                          f'"" u 1:3 w l lw 1.5 lc rgb "{POLE_COLOURS[0]}" t "τ_α", '
                          f'"" u 1:4 w l lw 1.5 lc rgb "{POLE_COLOURS[2]}" t "τ_β"']
                else:
                    p += ['set ylabel "load [N]"', 'set yrange [*:*]',
                          f'plot {q(f)} u 1:5 w l lw 1.5 lc rgb "{POLE_COLOURS[0]}" t "pole 1", '
                          f'"" u 1:6 w l lw 1.5 lc rgb "{POLE_COLOURS[1]}" t "pole 2", '
                          f'"" u 1:7 w l lw 1.5 lc rgb "{POLE_COLOURS[2]}" t "pole 3", '
                          f'"" u 1:8 w l lw 1.5 lc rgb "{POLE_COLOURS[3]}" t "pole 4", '
                          f'"" u 1:(-$2) w l lw 1.5 lc rgb "#333333" t "centre (−f_z)"']
                panels.append('\n'.join(p))
                continue
            key, series = ROWS[row]
            m = marks.get(key, [])
            lo, hi = yrange(series, t_range, run, m, full)
            p += ['unset title', f'set yrange [{lo}:{hi}]']
            extra = ''
            if m:
                extra = f', {q(marks_file(name, c, row, m))} u 1:2:3 w l dt (6,4) lw 2 lc rgb variable t "paper"'
            if row == 1:
                p += ['set ylabel "z [mm]"', f'plot {q(f)} u 1:9 w l lw 1.5 lc rgb "#333333" t "z"' + extra]
            elif row == 2:
                p += ['set ylabel "angle [deg]"',
                      f'plot {q(f)} u 1:10 w l lw 1.5 lc rgb "{POLE_COLOURS[0]}" t "α (pitch)", '
                      f'"" u 1:11 w l lw 1.5 lc rgb "{POLE_COLOURS[2]}" t "β (roll)"' + extra]
            else:
                p += ['set ylabel "pole gap [mm]"', 'set xlabel "time [s]"',
                      'plot ' + ', '.join(
                          f'{q(f) if i == 0 else chr(34) * 2} u 1:{12 + i} w l lw 1.2 lc rgb "{POLE_COLOURS[i]}" t "z{i + 1}"'
                          for i in range(4)) + extra]
            panels.append('\n'.join(p))
    script = '\n'.join(g) + '\n' + '\n'.join(panels) + '\nunset multiplot\n'
    C.gnuplot(os.path.join(OUT, name + '.gp'), script)
    return C.rel(png)


def force_law_figure(runs):
    """Nonlinear vs linearised pole force (physical): Step 1's 160 N up and down, and Step 2's
    16 N on pole 1."""
    files = {n: dat(runs[n], 5) for n in ('bogie_step1_physical', 'bogie_step1_physical_linear',
                                          'bogie_step1_down_physical', 'bogie_step2_physical',
                                          'bogie_step2_physical_linear')}
    png = os.path.join(C.FIG, 'bogie_force_law.png')
    # the linearised run of the downward step: run it here (a variant of the shipped file)
    g = f'''set terminal pngcairo noenhanced size 1000,420 font "DejaVu Sans,9"
set output {q(C.rel(png))}
set multiplot layout 1,2 title "Physical convention: nonlinear Eq. (2) vs linearised Eq. (3) pole force"
set grid lc rgb "#dddddd"
set key bottom right font ",8"
set xlabel "time [s]"
set title "Step 1: 160 N up at 1 s for 0.5 s (z)"
set ylabel "z [mm]"
set xrange [0.9:2.6]
plot {q(files['bogie_step1_physical'])} u 1:9 w l lw 1.5 lc rgb "#333333" t "nonlinear", {q(files['bogie_step1_physical_linear'])} u 1:9 w l lw 1.5 dt 2 lc rgb "{PAPER_COLOUR}" t "linearised"
set title "Step 2: 16 N on pole 1 at 1 s for 0.5 s (gaps)"
set ylabel "pole gap [mm]"
set xrange [0.9:2.6]
plot {q(files['bogie_step2_physical'])} u 1:12 w l lw 1.5 lc rgb "{POLE_COLOURS[0]}" t "z1 nonlinear", "" u 1:15 w l lw 1.5 lc rgb "{POLE_COLOURS[3]}" t "z4 nonlinear", {q(files['bogie_step2_physical_linear'])} u 1:12 w l lw 1.5 dt 2 lc rgb "#333333" t "z1 linearised", "" u 1:15 w l lw 1.5 dt 2 lc rgb "#777777" t "z4 linearised"
unset multiplot
'''
    C.gnuplot(os.path.join(OUT, 'bogie_force_law.gp'), g)
    return C.rel(png)


def hybrid_figure(runs):
    f = {n: dat(runs[n], 5) for n in ('bogie_passive', 'bogie_damped', 'bogie_ball_centre_physical',
                                      'bogie_ball_centre_damped')}
    png = os.path.join(C.FIG, 'bogie_hybrid.png')
    g = f'''set terminal pngcairo noenhanced size 1000,640 font "DejaVu Sans,9"
set output {q(C.rel(png))}
set multiplot layout 2,2 title "Hybrid suspension (damping coils + PD, bogie_damped) vs passive bogie, same disturbance"
set grid lc rgb "#dddddd"
set key top right font ",8"
set title "160 N up at 1 s for 0.5 s: z"
set ylabel "z [mm]"
set xrange [0.8:3]
plot {q(f['bogie_passive'])} u 1:9 w l lw 1.5 lc rgb "#333333" t "passive (bogie_passive)", {q(f['bogie_damped'])} u 1:9 w l lw 1.5 lc rgb "{PAPER_COLOUR}" t "damped (bogie_damped)"
set title "2 kg ball on the centre at 0.1 s: z"
set xrange [0:1.5]
plot {q(f['bogie_ball_centre_physical'])} u 1:9 w l lw 1.5 lc rgb "#333333" t "passive", {q(f['bogie_ball_centre_damped'])} u 1:9 w l lw 1.5 lc rgb "{PAPER_COLOUR}" t "damped"
set title "coil 1 current (the four are nearly equal: the controller damps z only)"
set ylabel "current [A]"
set xlabel "time [s]"
set xrange [0.8:3]
plot {q(f['bogie_damped'])} u 1:16 w l lw 1.2 lc rgb "{PAPER_COLOUR}" t "coil 1, bogie_damped"
set xrange [0:1.5]
plot {q(f['bogie_ball_centre_damped'])} u 1:16 w l lw 1.2 lc rgb "{PAPER_COLOUR}" t "coil 1, bogie_ball_centre_damped"
unset multiplot
'''
    C.gnuplot(os.path.join(OUT, 'bogie_hybrid.gp'), g)
    return C.rel(png)


def all_figures(runs):
    figs = {}
    pe = PAPER_COLOUR
    figs['step1'] = figure(
        'bogie_step1', 'Step 1 (Fig. 5): 160 N vertical at 1 s, 30 N·mm pitch at 3 s, 30 N·mm roll at 5 s',
        [(runs['bogie_step1_physical'], 'physical (bogie_step1_physical)', 10, False),
         (runs['bogie_step1_paper_eq20'], 'paper_eq20 (bogie_step1_paper_eq20)', 5, True)],
        (0, 7), 'dof', {'z': [(1, 3, 26.42, pe), (0, 1, 27.0, pe)]})
    p1 = {'gaps': [(1, 3, 23.39, POLE_COLOURS[0]), (1, 3, 25.34, POLE_COLOURS[1]),
                   (1, 3, 30.42, POLE_COLOURS[2]), (1, 3, 28.47, POLE_COLOURS[3])]}
    figs['step2'] = figure(
        'bogie_step2', 'Step 2 (Fig. 6): 16 N on pole 1, 2, 3, 4 at 1, 3, 5, 7 s for 0.5 s (dashed: the paper\'s pole-1 extremes)',
        [(runs['bogie_step2_physical'], 'physical (bogie_step2_physical)', 10, False),
         (runs['bogie_step2_paper_eq20'], 'paper_eq20 (bogie_step2_paper_eq20)', 5, True)],
        (0, 9), 'poles', p1)
    m3 = {'z': [(1, 2, 26.95, pe), (2, 3, 26.9, pe), (3, 5, 27.0, pe)],
          'ab': [(1, 2, 0.1, POLE_COLOURS[0]), (1, 2, -0.5, POLE_COLOURS[2]), (2, 3, 0.0, POLE_COLOURS[0]),
                 (2, 3, -1.0, POLE_COLOURS[2]), (3, 5, 0.0, pe)],
          'gaps': [(1, 2, 23.39, POLE_COLOURS[0]), (1, 2, 25.35, POLE_COLOURS[1]), (1, 2, 30.42, POLE_COLOURS[2]),
                   (1, 2, 28.47, POLE_COLOURS[3]), (2, 3, 23.72, '#555555'), (2, 3, 30.10, '#555555'),
                   (2, 3, 23.08, POLE_COLOURS[0]), (2, 3, 22.35, POLE_COLOURS[1]), (2, 3, 30.63, POLE_COLOURS[2]),
                   (2, 3, 31.36, POLE_COLOURS[3]), (3, 5, 27.0, '#555555')]}
    figs['step3'] = figure(
        'bogie_step3', 'Step 3 (Fig. 7): pole 1 at 1 s, + pole 2 at 2 s, released at 3 s; 5–9 s assumed (mirror on poles 3, 4)',
        [(runs['bogie_step3_physical'], 'physical (bogie_step3_physical)', 10, False),
         (runs['bogie_step3_paper_eq20'], 'paper_eq20 (bogie_step3_paper_eq20)', 5, True)],
        (0, 9), 'poles', m3)
    figs['ball_centre'] = figure(
        'bogie_ball_centre', 'Experiment, Fig. 9: 2 kg ball from 30 mm on the centre at 0.1 s (dashed: 27 mm, stable at 0.8 s)',
        [(runs['bogie_ball_centre_physical'], 'physical (bogie_ball_centre_physical)', 5, True),
         (runs['bogie_ball_centre_paper_eq20'], 'paper_eq20 (bogie_ball_centre_paper_eq20)', 2, True)],
        (0, 2), 'poles',
        {'gaps': [(0, 0.1, 27.0, pe), (0.8, 2.0, 27.0, pe)]}, size=(1000, 1000))
    m10 = {'gaps': [(1, 2.5, 24.00, POLE_COLOURS[0]), (1, 2.5, 28.40, POLE_COLOURS[3])]}
    figs['ball_poles'] = figure(
        'bogie_ball_poles', 'Experiment, Fig. 10: the ball on pole 1, 2, 3, 4 at 1, 4, 7, 10 s (dashed: the paper\'s z1 min and z4 max)',
        [(runs['bogie_ball_poles_physical'], 'physical, impact + weight (bogie_ball_poles_physical)', 10, False),
         (runs['bogie_ball_poles_placed_paper_eq20'], 'paper_eq20, weight only (bogie_ball_poles_placed_paper_eq20)', 5, True)],
        (0, 13), 'poles', m10)
    figs['force_law'] = force_law_figure(runs)
    figs['hybrid'] = hybrid_figure(runs)
    return figs
