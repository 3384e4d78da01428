#!/usr/bin/env python3
"""Writes a copy of an animation page with the optional series a later evasolve may add: a base
reaction force and asymmetric per-joint capacities, so that the browser check sees the page draw
them. Usage: add_optional.py IN.html OUT.html"""
import base64
import json
import math
import struct
import sys

source, target = sys.argv[1], sys.argv[2]
page = open(source, encoding='utf-8').read()
start_tag = '<script type="application/json" id="evasolve-data">'
start = page.index(start_tag) + len(start_tag)
end = page.index('</script>', start)
data = json.loads(page[start:end])


def series(shape, values):
    raw = b''.join(struct.pack('<f', v) for v in values)
    return {'shape': shape, 'dtype': 'f32', 'encoding': 'base64-le', 'data': base64.b64encode(raw).decode()}


n, nv = data['task']['samples'], len(data['model']['dofs'])
force = []
for k in range(n):
    a = 2 * math.pi * k / max(1, n - 1)
    force += [40 * math.cos(a), 40 * math.sin(a), 10.0]
data['optional']['base_force'] = series([n, 3], force)
# Constant capacities, tight enough that some joint passes 100 %.
data['optional']['capacity'] = {
    'positive': series([1, nv], [2.0] * nv),
    'negative': series([1, nv], [5.0] * nv),
}
# Without the verdict's shares, so that the page colours by these capacities itself.
data['optional'].pop('share', None)
block = json.dumps(data).replace('<', '\\u003c')
open(target, 'w', encoding='utf-8').write(page[:start] + block + page[end:])
