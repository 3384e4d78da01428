#!/usr/bin/env python3
"""Reads a solve's motion.mot and torques.sto with OpenSim's own Python package and compares
every value with trajectory.csv (angles converted to degrees). Needs `pip install opensim`.

Usage: read_with_opensim.py RESULTS_DIR   (e.g. results/spartan_circle)
Prismatic joints (the `<joint>_force` columns of torques.sto) stay in metres.
Exits 1 when a value differs by more than 1e-12 relative, or a label or the time is wrong."""
import csv
import math
import sys

import opensim

folder = sys.argv[1]
rows = list(csv.DictReader(open(folder + '/trajectory.csv')))
failed = False
with open(folder + '/torques.sto') as f:
    for line in f:
        if line.strip() == 'endheader':
            break
    prismatic = {l[:-len('_force')] for l in f.readline().split() if l.endswith('_force')}
for name, prefix, convert in [('motion.mot', 'q.', math.degrees), ('torques.sto', 'tau.', lambda v: v)]:
    storage = opensim.Storage(folder + '/' + name)
    labels = [storage.getColumnLabels().get(i) for i in range(storage.getColumnLabels().getSize())]
    print(name, 'rows', storage.getSize(), 'inDegrees', storage.isInDegrees(), 'labels', labels)
    if storage.getSize() != len(rows) or labels[0] != 'time':
        failed = True
    worst = 0.0
    for k in range(storage.getSize()):
        state = storage.getStateVector(k)
        if abs(state.getTime() - float(rows[k]['time'])) > 1e-12:
            failed = True
        values = state.getData()
        for c, label in enumerate(labels[1:]):
            joint = label.rsplit('_', 1)[0] if prefix == 'tau.' else label
            value = float(rows[k][prefix + joint])
            want = value if joint in prismatic else convert(value)
            worst = max(worst, abs(values.get(c) - want) / max(1.0, abs(want)))
    print(name, 'largest relative difference from trajectory.csv:', worst)
    failed |= worst > 1e-12
    table = opensim.TimeSeriesTable(folder + '/' + name)
    print(name, 'TimeSeriesTable', table.getNumRows(), 'x', table.getNumColumns(),
          'inDegrees', table.getTableMetaDataAsString('inDegrees'))
sys.exit(1 if failed else 0)
