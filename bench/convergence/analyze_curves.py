#!/usr/bin/python3
"""Summarises a curve CSV of the harness: per problem and candidate, the first
sweep at which the natural-map residual, the top-wall force errors (against
the reference) and the disk velocity error fall below thresholds, and what
the change criterion would have stopped at.
usage: analyze_curves.py CURVES.csv [--markdown]"""
import csv, gzip, sys, collections, math

path = sys.argv[1]
md = '--markdown' in sys.argv
rows = list(csv.DictReader(gzip.open(path, 'rt') if path.endswith('.gz') else open(path)))
by = collections.OrderedDict()
for r in rows:
    by.setdefault((r['problem'], r['candidate']), []).append(r)

def first(seq, key, thr):
    for r in seq:
        v = float(r[key])
        if v <= thr:
            return r
    return None

def fmt(r):
    return '-' if r is None else r['sweep']

res_thr = [1e-4, 1e-5, 1e-6]
P_thr = [1e-2, 1e-3]
hdr = (['problem', 'candidate'] + ['res<=%g' % t for t in res_thr] + ['Perr<=%g' % t for t in P_thr] +
       ['Terr<=%g' % t for t in P_thr] + ['verr<=1e-2', 'passes/sweep', 'ms/sweep',
        'res@chg1e-4', 'Perr@chg1e-4', 'Terr@chg1e-4', 'res@chg2e-5', 'Perr@chg2e-5', 'final res'])
if md:
    print('| ' + ' | '.join(hdr) + ' |')
    print('|' + '---|' * len(hdr))
else:
    print(','.join(hdr))
for (p, c), seq in by.items():
    out = [p, c]
    out += [fmt(first(seq, 'residual', t)) for t in res_thr]
    out += [fmt(first(seq, 'P_err', t)) for t in P_thr]
    out += [fmt(first(seq, 'T_err', t)) for t in P_thr]
    out += [fmt(first(seq, 'velocity_err', 1e-2))]
    last = seq[-1]
    out += ['%.2f' % (float(last['passes']) / float(last['sweep'])),
            '%.3f' % (1e3 * float(last['seconds']) / float(last['sweep']))]
    for tol in (1e-4, 2e-5):
        r = first(seq, 'change', tol)
        if r is None:
            out += ['(not reached)', '', ''] if tol == 1e-4 else ['(not reached)', '']
        else:
            out += ['%.1e@%s' % (float(r['residual']), r['sweep']), '%.1e' % float(r['P_err'])]
            if tol == 1e-4:
                out += ['%.1e' % float(r['T_err'])]
    out += ['%.1e' % float(last['residual'])]
    print(('| ' + ' | '.join(out) + ' |') if md else ','.join(out))
