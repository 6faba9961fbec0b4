# Plots run time against error from the sweep's results.jsonl (matplotlib, Agg), with the runs that
# use the engine's default settings as stars, and writes the PNGs and a markdown table into doc/
# (or the folder given second).
#   /usr/bin/python3 scripts/bench/plot_sweep.py sweep-results/results.jsonl [folder]
import json
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

TITLES = {'sphere': 'single sphere released from rest, Re_t = 50 (Schiller-Naumann)',
          'hindered': 'suspension at phi = 0.2, one sphere at random in each lattice site (DiFelice, pressure gradient)'}
# (key in results.jsonl, column name, what it measures) of the two errors of each problem
ERRORS = {'sphere': (('terminalError', 'terminal', 'terminal velocity against the analytic one'),
                     ('historyError', 'history', 'velocity at each relaxation time against the equation of motion')),
          'hindered': (('richardsonZakiError', 'against Richardson-Zaki', "settling velocity against Richardson-Zaki (Rowe's n)"),
                       ('balanceError', 'against the balance', "settling velocity against DiFelice's homogeneous balance"))}

COLUMNS = ['cellSizeRelative', 'fieldUpdateInterval', 'dt', 'method', 'integration', 'steps', 'wall time [s]']
rows = [json.loads(line) for line in open(sys.argv[1] if len(sys.argv) > 1 else 'sweep-results/results.jsonl')]
doc = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'doc')
lines = ['# Run time against error', '', 'Made by `scripts/bench/plot_sweep.py` from a `yade-batch` run of',
         '`scripts/bench/sweep.table` with `scripts/bench/sweep.py` (its header defines the problems and the',
         "errors), one job at a time on a 2-core machine. Stars and \"(default)\": the engine's default settings",
         '(cellSizeRelative 5, the field updated every step, centroid binning, explicit drag); dt is in units',
         "of the single sphere's relaxation time.", '']
settings = lambda r: f"h={r['cellSizeRelative']:g}D, every {r['fieldUpdateInterval']}, dt={r['dtFraction']:g}, {r['method']}, {r['integration']}"
for problem in ('sphere', 'hindered'):
    runs = sorted((r for r in rows if r['problem'] == problem), key=lambda r: r['wallTime'])
    if not runs:
        continue
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharex=True)
    for ax, (key, _, name) in zip(axes, ERRORS[problem]):
        for k, r in enumerate(runs):  # tab20: a colour of its own for each run
            ax.scatter(r['wallTime'], max(r[key], 1e-8), marker='*' if r['defaults'] else 'o', s=160 if r['defaults'] else 40,
                       color=plt.cm.tab20(k % 20), label=settings(r))
        ax.set_xscale('log')
        ax.set_yscale('log')
        ax.set_xlabel('wall time of the run [s]')
        ax.set_ylabel('relative error')
        ax.set_title(name, fontsize=9)
    axes[1].legend(fontsize=6, loc='best')
    fig.suptitle(TITLES[problem], fontsize=10)
    fig.tight_layout()
    png = f'bench-runtime-vs-error-{problem}.png'
    fig.savefig(os.path.join(doc, png), dpi=100)
    lines += [f'## {TITLES[problem]}', '', f'![{problem}]({png})', '',
              'Errors: ' + '; '.join(f'*{short}*, {long}' for _, short, long in ERRORS[problem]) + '.', '',
              '| ' + ' | '.join(COLUMNS + [short for _, short, _ in ERRORS[problem]]) + ' |',
              '|' + '---|' * (len(COLUMNS) + len(ERRORS[problem]))]
    lines += [f"| {r['cellSizeRelative']:g}{' (default)' if r['defaults'] else ''} | {r['fieldUpdateInterval']} | {r['dtFraction']:g} | "
              f"{r['method']} | {r['integration']} | {r['steps']} | {r['wallTime']:.3g} | "
              + ' | '.join(f'{r[key]:.2e}' for key, _, _ in ERRORS[problem]) + ' |' for r in runs]
    lines.append('')
with open(os.path.join(doc, 'bench-runtime-vs-error.md'), 'w') as f:
    f.write('\n'.join(lines))
print('wrote', os.path.normpath(os.path.join(doc, 'bench-runtime-vs-error.md')))
