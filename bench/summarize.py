#!/usr/bin/env python3
"""Summary of a side-by-side benchmark: one table, one JSON line per engine/case/cores, and
the ratio sandflow / peer at equal core count (sandflow's threads against the peer's MPI ranks).

Input: the CSV the bench scripts write, columns
  bench,engine,case,size,cores,rep,steps,loop_s,wall_s,other_cpu_s
size x steps is the work (grain-steps or cell-steps); rate = work / loop_s. The median over
repetitions is reported with its range. other_cpu_s is the CPU time the rest of the machine
used during the run: a run that shared its cores is slower than the engine is.
Usage: summarize.py RESULTS.csv
"""
import csv
import json
import statistics
import sys

UNIT = {'dem': 'particle_steps_per_s', 'fluid': 'cell_steps_per_s'}
OURS = 'sandflow'


def main(path):
    groups = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            key = (row['bench'], row['engine'], row['case'], int(row['cores']))
            groups.setdefault(key, []).append(row)
    if not groups:
        print('no results in %s' % path)
        return
    medians = {}
    print('%-6s %-9s %-10s %5s %4s %7s %10s %12s %21s %9s' % (
        'bench', 'engine', 'case', 'cores', 'runs', 'steps', 'loop_s', 'rate', '[min, max]',
        'other_cpu'))
    lines = []
    for key, rows in groups.items():
        bench, engine, case, cores = key
        rates = [int(r['size']) * int(r['steps']) / float(r['loop_s']) for r in rows]
        loops = [float(r['loop_s']) for r in rows]
        other = max(float(r['other_cpu_s']) for r in rows)
        med = statistics.median(rates)
        medians[key] = med
        print('%-6s %-9s %-10s %5d %4d %7s %10.3f %12.4g [%9.3g, %9.3g] %8.1fs' % (
            bench, engine, case, cores, len(rows), rows[0]['steps'], statistics.median(loops),
            med, min(rates), max(rates), other))
        lines.append({'bench': bench, 'engine': engine, 'case': case,
                      'size': int(rows[0]['size']), 'cores': cores,
                      'parallel': 'threads' if engine == OURS else 'mpi_ranks',
                      'runs': len(rows), 'steps': int(rows[0]['steps']),
                      'loop_s_median': statistics.median(loops),
                      UNIT[bench]: med, 'min': min(rates), 'max': max(rates),
                      'other_cpu_s_max': other})
    ratios = []
    for (bench, engine, case, cores), ours in medians.items():
        if engine != OURS:
            continue
        for (b2, peer, c2, n2), theirs in medians.items():
            if (b2, c2, n2) == (bench, case, cores) and peer != OURS:
                ratios.append({'bench': bench, 'ratio': '%s/%s' % (OURS, peer), 'case': case,
                               'cores': cores, 'value': ours / theirs})
    if ratios:
        print()
        for r in ratios:
            print('ratio %-20s %-10s cores=%d  %.3f' % (r['ratio'], r['case'], r['cores'],
                                                      r['value']))
    else:
        print('\nno ratio: sandflow was not run (see above)')
    print()
    for obj in lines + ratios:
        print(json.dumps(obj))


if __name__ == '__main__':
    main(sys.argv[1])
