#!/usr/bin/env python3
"""Writes the binary cubes of this corpus (the ASCII ones are hand-written): a binary STL
whose 80-byte header starts with "solid" (as some exporters write it) and big-endian and
little-endian binary PLY with extra properties. Same cube as cube.obj / cube.off."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
Q = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]

tris = [t for q in Q for t in ([q[0], q[1], q[2]], [q[0], q[2], q[3]])]
stl = b"solid cube (binary, header text as some exporters write it)".ljust(80, b" ")
stl += struct.pack("<I", len(tris))
for t in tris:
    stl += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *V[i]) for i in t) + struct.pack("<H", 0)
open(os.path.join(HERE, "cube_binary.stl"), "wb").write(stl)

for order, name in (("<", "binary_little_endian"), (">", "binary_big_endian")):
    head = (f"ply\nformat {name} 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
            "property uchar red\nelement face 6\nproperty list uchar uint vertex_indices\nproperty short flags\n"
            "end_header\n").encode()
    body = b"".join(struct.pack(order + "3fB", *v, 7) for v in V)
    body += b"".join(struct.pack(order + "B4Ih", 4, *q, -1) for q in Q)
    open(os.path.join(HERE, f"cube_{name}.ply"), "wb").write(head + body)
