#!/usr/bin/python3
"""Checks that two candidates of a traj CSV took the same sweeps and gave the
same wall forces at every step (engine vs its copy gs_list; the harness's
nesterov_up vs proposed_solver.c without the residual check)."""
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
by = {}
for r in rows:
    by.setdefault(r['candidate'], []).append(r)
for a, b in (('engine', 'gs_list'), ('nesterov_up', 'proposed_nocheck')):
    same = all(x['sweeps'] == y['sweeps'] and x['top_fx'] == y['top_fx'] and x['top_fy'] == y['top_fy']
               for x, y in zip(by[a], by[b]))
    print('%s vs %s: per-step sweeps and wall forces identical over %d steps: %s' % (a, b, len(by[a]), same))
