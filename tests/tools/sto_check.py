#!/usr/bin/env python3
"""Checks OpenSim storage files (.sto, .mot) against the format OpenSim documents for them
(Storage / STOFileAdapter): a name line, key=value header lines among which version, nRows,
nColumns and inDegrees (yes or no), free text, `endheader`, then a tab-separated label line
starting with `time` and nRows rows of nColumns numbers, times not decreasing. Written here from
that description, independently of the product's own reader. Prints one JSON object per file
(name, rows, columns, labels) and exits 1 naming the first file and line that break the format.
usage: sto_check.py FILE..."""
import json
import math
import sys


def fail(path, line, why):
    print(f"sto_check: {path}:{line}: {why}", file=sys.stderr)
    sys.exit(1)


def check(path):
    with open(path, encoding="ascii") as f:
        lines = f.read().split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    if "endheader" not in lines:
        fail(path, len(lines), "no endheader line")
    end = lines.index("endheader")
    keys = {}
    for n, text in enumerate(lines[1:end], start=2):
        if "=" in text:
            k, v = text.split("=", 1)
            keys[k.strip()] = v.strip()
    for k in ("version", "nRows", "nColumns", "inDegrees"):
        if k not in keys:
            fail(path, end + 1, f"header has no {k}")
    if keys["inDegrees"] not in ("yes", "no"):
        fail(path, end + 1, f"inDegrees={keys['inDegrees']}")
    rows, cols = int(keys["nRows"]), int(keys["nColumns"])
    labels = lines[end + 1].split("\t")
    if labels[0] != "time":
        fail(path, end + 2, f"first label is '{labels[0]}', not time")
    if len(labels) != cols or len(set(labels)) != cols:
        fail(path, end + 2, f"{len(labels)} labels ({len(set(labels))} distinct) for nColumns={cols}")
    data = lines[end + 2:]
    if len(data) != rows:
        fail(path, end + 3, f"{len(data)} rows for nRows={rows}")
    last = -math.inf
    for n, text in enumerate(data, start=end + 3):
        cells = text.split("\t")
        if len(cells) != cols:
            fail(path, n, f"{len(cells)} values for {cols} columns")
        try:
            values = [float(c) for c in cells]
        except ValueError as e:
            fail(path, n, str(e))
        if not values[0] >= last:
            fail(path, n, f"time {values[0]} after {last}")
        last = values[0]
    return {"file": path, "name": lines[0], "rows": rows, "columns": cols, "labels": labels[1:]}


for p in sys.argv[1:]:
    print(json.dumps(check(p)))
