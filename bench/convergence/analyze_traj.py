#!/usr/bin/python3
"""Summarises a traj CSV of the harness, one line per (label, candidate,
stop, tol): sweeps and solver time per step, corrected natural-map residual
(mean, max; engine's residual mean), steps at the sweep limit, the top-wall
ratio T/N averaged over the K steps (standard error from blocks of 30
steps), the paired error of the step's ratio and wall forces against a tight
reference solve of the same step's problem (every --ref-every steps), and
the mean top and bottom wall normal forces over sigma L.
usage: analyze_traj.py TRAJ.csv [BOX_WIDTH] [--markdown]"""
import csv, sys, math, collections

path = sys.argv[1]
L = float(sys.argv[2]) if len(sys.argv) > 2 and not sys.argv[2].startswith('--') else 40.28089
md = '--markdown' in sys.argv
rows = list(csv.DictReader(open(path)))
groups = collections.OrderedDict()
for r in rows:
    groups.setdefault((r['label'], r['candidate'], r['stop'], r['tol']), []).append(r)

def mean(x):
    return sum(x) / len(x) if x else float('nan')

hdr = ['state', 'solver', 'stop', 'tol', 'K', 'sweeps/step', 'solver ms/step', 'residual mean', 'residual max',
       'engine residual mean', 'at limit', 'ratio mean', 'ratio SE', 'ref steps', 'ratio - ref ratio (paired)',
       '|P err| mean', '|T err|/P mean', 'top N/sigmaL', 'bottom N/sigmaL', 'max overlap']
print(('| ' + ' | '.join(hdr) + ' |') if md else ','.join(hdr))
if md:
    print('|' + '---|' * len(hdr))
for (label, cand, stop, tol), g in groups.items():
    K = len(g)
    ratio = [float(r['ratio']) for r in g]
    blocks = [mean(ratio[i:i + 30]) for i in range(0, K - K % 30, 30)]
    se = (math.sqrt(sum((b - mean(blocks)) ** 2 for b in blocks) / (len(blocks) - 1) / len(blocks))
          if len(blocks) > 1 else float('nan'))
    refs = [r for r in g if r['ref_ratio'] not in ('nan', '-nan', '')]
    paired = mean([float(r['ratio']) - float(r['ref_ratio']) for r in refs])
    perr = mean([float(r['ref_P_err']) for r in refs])
    terr = mean([float(r['ref_T_err']) for r in refs])
    res = [float(r['residual']) for r in g]
    out = [label, cand, stop, tol, str(K), '%.0f' % mean([float(r['sweeps']) for r in g]),
           '%.1f' % (1e3 * mean([float(r['seconds']) for r in g])), '%.1e' % mean(res), '%.1e' % max(res),
           '%.1e' % mean([float(r['engine_residual']) for r in g]),
           str(sum(1 for r in g if r['converged'] == '0')), '%.4f' % mean(ratio), '%.4f' % se, str(len(refs)),
           '%+.4f' % paired, '%.1e' % perr, '%.1e' % terr,
           '%.4f' % (mean([float(r['top_fy']) for r in g]) / L),
           '%.4f' % (-mean([float(r['bottom_fy']) for r in g]) / L),
           '%.1e' % max(float(r['max_overlap']) for r in g)]
    print(('| ' + ' | '.join(out) + ' |') if md else ','.join(out))
