#!/usr/bin/env python3
"""Writes the synthetic VTP files of this corpus (run from anywhere; files land next to it).

Every file holds the same small PolyData, encoded a different way, so that vtp_test.cpp can
check one expected result against every layout of VTK's XML format specification:

  points   0..7 the unit cube's corners, 8 the apex (0.5, 0.5, 2)
  Verts    [0]             Lines  [0 1]           (skipped by the reader)
  Polys    [0 3 2 1] quad, [4 5 6 7 8] pentagon, [0 1 5] triangle
  Strips   [1 2 5 6 7]     (three triangles)
  PointData  temp (1 component) = 0.5 * i;  vec (3 components) = (i, -i, 2i)
  CellData   cellid (1 component) = 10 + cell index (verts, lines, polys, strips order)

Encodings are written here, independently of the C++ writer: header and data base64-encoded
together or separately, UInt32 or UInt64 headers, both byte orders, zlib blocks.
"""
import base64
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))

POINTS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1), (0.5, 0.5, 2)]
VERTS = [[0]]
LINES = [[0, 1]]
POLYS = [[0, 3, 2, 1], [4, 5, 6, 7, 8], [0, 1, 5]]
STRIPS = [[1, 2, 5, 6, 7]]
TEMP = [0.5 * i for i in range(len(POINTS))]
VEC = [c for i in range(len(POINTS)) for c in (i, -i, 2 * i)]
CELLID = [10 + i for i in range(len(VERTS) + len(LINES) + len(POLYS) + len(STRIPS))]

FMT = {"Float32": "f", "Float64": "d", "Int8": "b", "UInt8": "B", "Int16": "h", "UInt16": "H",
       "Int32": "i", "UInt32": "I", "Int64": "q", "UInt64": "Q"}


def cells(lists):
    conn = [v for c in lists for v in c]
    offs, n = [], 0
    for c in lists:
        n += len(c)
        offs.append(n)
    return conn, offs


class Layout:
    """How arrays are stored: format, header width, byte order, compression, block size."""

    def __init__(self, fmt, header="UInt32", order="<", zlib_block=0, separate=True):
        self.fmt, self.header, self.order, self.zlib_block, self.separate = fmt, header, order, zlib_block, separate
        self.appended = b""

    def word(self, values):
        return struct.pack(self.order + ("Q" if self.header == "UInt64" else "I") * len(values), *values)

    def binary_parts(self, vtype, values):
        data = struct.pack(self.order + FMT[vtype] * len(values), *values)
        if not self.zlib_block:
            return self.word([len(data)]), data
        bs = self.zlib_block
        blocks = [data[i:i + bs] for i in range(0, len(data), bs)]
        comp = [zlib.compress(b, 6) for b in blocks]
        last = len(data) % bs
        return self.word([len(blocks), bs, last] + [len(c) for c in comp]), b"".join(comp)

    def array(self, vtype, name, comps, values, indent):
        head = f'{indent}<DataArray type="{vtype}" Name="{name}" NumberOfComponents="{comps}"'
        if self.fmt == "ascii":
            text = " ".join(repr(v) if isinstance(v, float) else str(v) for v in values)
            return f'{head} format="ascii">\n{indent}  {text}\n{indent}</DataArray>\n'
        header, data = self.binary_parts(vtype, values)
        if self.separate:
            enc = base64.b64encode(header) + base64.b64encode(data)
        else:
            enc = base64.b64encode(header + data)
        if self.fmt == "binary":
            return f'{head} format="binary">\n{indent}  {enc.decode()}\n{indent}</DataArray>\n'
        offset = len(self.appended)
        self.appended += enc if self.fmt == "base64" else header + data
        return f'{head} format="appended" offset="{offset}"/>\n'


def piece(lay, pts_type="Float32", idx_type="Int32"):
    vc, vo = cells(VERTS)
    lc, lo = cells(LINES)
    pc, po = cells(POLYS)
    sc, so = cells(STRIPS)
    i4, i6 = "        ", "          "
    s = (f'    <Piece NumberOfPoints="{len(POINTS)}" NumberOfVerts="{len(VERTS)}" NumberOfLines="{len(LINES)}" '
         f'NumberOfStrips="{len(STRIPS)}" NumberOfPolys="{len(POLYS)}">\n')
    s += '      <PointData Scalars="temp">\n' + lay.array("Float64", "temp", 1, TEMP, i4)
    s += lay.array("Float32", "vec", 3, [float(v) for v in VEC], i4) + "      </PointData>\n"
    s += "      <CellData>\n" + lay.array("UInt8", "cellid", 1, CELLID, i4) + "      </CellData>\n"
    s += "      <Points>\n" + lay.array(pts_type, "Points", 3, [float(c) for p in POINTS for c in p], i4) + "      </Points>\n"
    for tag, conn, offs in (("Verts", vc, vo), ("Lines", lc, lo), ("Polys", pc, po), ("Strips", sc, so)):
        s += f"      <{tag}>\n"
        s += lay.array(idx_type, "connectivity", 1, conn, i6)
        s += lay.array(idx_type, "offsets", 1, offs, i6)
        s += f"      </{tag}>\n"
    return s + "    </Piece>\n"


def write(name, lay, pts_type="Float32", idx_type="Int32", version="0.1", pieces=1):
    attrs = f'type="PolyData" version="{version}" byte_order="{"BigEndian" if lay.order == ">" else "LittleEndian"}"'
    if lay.header == "UInt64":
        attrs += ' header_type="UInt64"'
    if lay.zlib_block:
        attrs += ' compressor="vtkZLibDataCompressor"'
    body = "".join(piece(lay, pts_type, idx_type) for _ in range(pieces))
    out = f'<?xml version="1.0"?>\n<VTKFile {attrs}>\n  <PolyData>\n{body}  </PolyData>\n'.encode()
    if lay.fmt in ("raw", "base64"):
        out += f'  <AppendedData encoding="{lay.fmt}">\n   _'.encode() + lay.appended + b"\n  </AppendedData>\n"
    out += b"</VTKFile>\n"
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(out)


def write_bomb():
    """A malformed file: one zlib-compressed polygon of 2M points (a fan of ~2M triangles)
    carrying one cell tuple of 4096 components, which repeated per triangle would need 64 GB.
    Lands in ../vtp_malformed/ (not a valid shape)."""
    lay = Layout("raw", zlib_block=1 << 20)
    n = 2_000_000
    s = ('    <Piece NumberOfPoints="3" NumberOfPolys="1">\n      <CellData>\n'
         '        <DataArray type="Float32" Name="wide" NumberOfComponents="4096" format="ascii">\n'
         + " ".join(["1"] * 4096) + "\n        </DataArray>\n      </CellData>\n      <Points>\n")
    s += lay.array("Float32", "Points", 3, [0.0, 0, 0, 1, 0, 0, 0, 1, 0], "        ") + "      </Points>\n      <Polys>\n"
    s += lay.array("UInt8", "connectivity", 1, [i % 3 for i in range(n)], "        ")
    s += lay.array("Int32", "offsets", 1, [n], "        ") + "      </Polys>\n    </Piece>\n"
    out = ('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian" '
           f'compressor="vtkZLibDataCompressor">\n  <PolyData>\n{s}  </PolyData>\n').encode()
    out += b'  <AppendedData encoding="raw">\n   _' + lay.appended + b"\n  </AppendedData>\n</VTKFile>\n"
    os.makedirs(os.path.join(HERE, "..", "vtp_malformed"), exist_ok=True)
    with open(os.path.join(HERE, "..", "vtp_malformed", "celldata_bomb.vtp"), "wb") as f:
        f.write(out)


if __name__ == "__main__":
    write_bomb()
    write("shape_ascii.vtp", Layout("ascii"))
    write("shape_two_pieces.vtp", Layout("raw"), pieces=2)
    write("shape_binary_u32_joint.vtp", Layout("binary", separate=False))
    write("shape_binary_u64_zlib.vtp", Layout("binary", "UInt64", zlib_block=16), "Float64", "Int64", "1.0")
    write("shape_appended_raw_be.vtp", Layout("raw", order=">"), "Float64", "Int16")
    write("shape_appended_raw_u64_zlib_be.vtp", Layout("raw", "UInt64", order=">", zlib_block=24), "Float32", "UInt32", "1.0")
    write("shape_appended_base64_zlib.vtp", Layout("base64", zlib_block=20), "Float32", "Int8")
    write("shape_appended_base64.vtp", Layout("base64", "UInt64"), "Float64", "UInt64", "1.0")
