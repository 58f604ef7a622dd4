#!/usr/bin/python3
"""Aggregates curve CSVs over all their problems: per candidate, the median
(over problems) sweeps to reach a threshold, a problem that does not reach it
within the run's sweep limit counting as infinite, and how many reach it.
Also: the residual and top-wall errors at the sweep where the change criterion
first passes 1e-4.
usage: aggregate_curves.py CURVES.csv... [--markdown]"""
import csv, gzip, sys, collections, statistics, math

files = [a for a in sys.argv[1:] if not a.startswith('--')]
md = '--markdown' in sys.argv
by = collections.OrderedDict()
for f in files:
    for r in csv.DictReader(gzip.open(f, 'rt') if f.endswith('.gz') else open(f)):
        by.setdefault(r['candidate'], collections.OrderedDict()).setdefault((f, r['problem']), []).append(r)

def first(seq, key, thr):
    for r in seq:
        if float(r[key]) <= thr:
            return int(r['sweep'])
    return math.inf

tests = [('residual', 1e-4), ('residual', 1e-5), ('residual', 1e-6), ('P_err', 1e-3), ('T_err', 1e-2), ('T_err', 1e-3)]
names = {'residual': 'res', 'P_err': 'P err', 'T_err': 'T err'}
hdr = ['candidate', 'problems'] + ['%s<=%g median (reached)' % (names[k], t) for k, t in tests] + \
      ['at change 1e-4: res median', 'P err median', 'T err median', 'passes/sweep']
print(('| ' + ' | '.join(hdr) + ' |') if md else ','.join(hdr))
if md:
    print('|' + '---|' * len(hdr))
for cand, probs in by.items():
    out = [cand, str(len(probs))]
    for k, t in tests:
        v = [first(seq, k, t) for seq in probs.values()]
        med = statistics.median(v)
        reached = sum(1 for x in v if x < math.inf)
        out.append('%s (%d)' % ('>max' if med == math.inf else '%.0f' % med, reached))
    at = []
    for seq in probs.values():
        for r in seq:
            if float(r['change']) <= 1e-4:
                at.append(r)
                break
    if at:
        out += ['%.1e' % statistics.median([float(r['residual']) for r in at]),
                '%.1e' % statistics.median([float(r['P_err']) for r in at]),
                '%.1e' % statistics.median([float(r['T_err']) for r in at])]
    else:
        out += ['-', '-', '-']
    out.append('%.2f' % statistics.mean([float(s[-1]['passes']) / float(s[-1]['sweep']) for s in probs.values()]))
    print(('| ' + ' | '.join(out) + ' |') if md else ','.join(out))
