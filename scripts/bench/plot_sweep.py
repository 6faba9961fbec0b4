# Plots run time against error from the sweep's results.jsonl (matplotlib, Agg), marks the
# defaults, and writes the PNGs and a markdown table into doc/.
#   /usr/bin/python3 scripts/bench/plot_sweep.py sweep-results/results.jsonl
import json
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

DEFAULTS = {'sphere': dict(cellSizeRelative=5, fieldUpdateInterval=1, method='centroid'),
            'hindered': dict(cellSizeRelative=3, fieldUpdateInterval=1, method='centroid')}
TITLES = {'sphere': 'single sphere, Re_t = 50: error against the analytic terminal velocity',
          'hindered': 'suspension, phi = 0.2: error against Richardson-Zaki (Rowe)'}

rows = [json.loads(line) for line in open(sys.argv[1] if len(sys.argv) > 1 else 'sweep-results/results.jsonl')]
doc = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'doc')
lines = ['# Run time against error', '', 'Made by `scripts/bench/plot_sweep.py` from a `yade-batch` run of',
         '`scripts/bench/sweep.table` with `scripts/bench/sweep.py`, on a 2-core machine.', '']
for problem in ('sphere', 'hindered'):
    runs = sorted((r for r in rows if r['problem'] == problem), key=lambda r: r['wallTime'])
    if not runs:
        continue
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for r in runs:
        isDefault = all(r[k] == v for k, v in DEFAULTS[problem].items()) and r['dtFraction'] == min(x['dtFraction'] for x in runs)
        label = f"h={r['cellSizeRelative']:g}D, every {r['fieldUpdateInterval']}, dt={r['dtFraction']:g}tau, {r['method']}"
        ax.scatter(r['wallTime'], max(r['error'], 1e-8), marker='*' if isDefault else 'o', s=160 if isDefault else 40,
                   label=label + (' (default)' if isDefault else ''))
    ax.set_xscale('log')
    ax.set_yscale('log')
    ax.set_xlabel('wall time of the run [s]')
    ax.set_ylabel('relative error')
    ax.set_title(TITLES[problem], fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    png = os.path.join(doc, f'bench-runtime-vs-error-{problem}.png')
    fig.savefig(png, dpi=110)
    lines += [f'## {TITLES[problem]}', '', f'![{problem}](bench-runtime-vs-error-{problem}.png)', '',
              '| cellSizeRelative | fieldUpdateInterval | dt / tau | method | steps | particles | wall time [s] | error |',
              '|---|---|---|---|---|---|---|---|']
    lines += [f"| {r['cellSizeRelative']:g} | {r['fieldUpdateInterval']} | {r['dtFraction']:g} | {r['method']} | {r['steps']} | "
              f"{r['particles']} | {r['wallTime']:.2f} | {r['error']:.2e} |" for r in runs]
    lines.append('')
with open(os.path.join(doc, 'bench-runtime-vs-error.md'), 'w') as f:
    f.write('\n'.join(lines))
print('wrote', os.path.normpath(os.path.join(doc, 'bench-runtime-vs-error.md')))
