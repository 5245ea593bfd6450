"""The bogie half of scripts/reproduce: runs (bogie_runs), figures (bogie_figures), report
(bogie_report). Usage: python3 tools/reproduce/reproduce_bogie.py"""

import sys
import time

import bogie_figures
import bogie_report
import bogie_runs
import common as C


def main():
    t0 = time.monotonic()
    runs, results = bogie_runs.main()
    figs = bogie_figures.all_figures(runs)
    doc = bogie_report.write(results, figs, reproduce_seconds=None)
    print(f'reproduce: wrote {doc} and {len(figs)} figures in {time.monotonic() - t0:.0f} s '
          f'({len(C.COMMANDS)} product commands)')


if __name__ == '__main__':
    sys.exit(main())
