#!/usr/bin/env python3
"""A small reader of the VTK XML files Carneiro writes (numpy only, no vtk).

  read_pvd(path)   the frames of a .pvd collection: [(time, absolute .vtu path)], in file order
  read_vtu(path)   one UnstructuredGrid piece: {"points", "point_data", "cell_data",
                   "connectivity", "offsets", "types"} as numpy arrays (an array of
                   NumberOfComponents > 1 has shape (n, components))

Data arrays may be format="ascii" or format="binary" (inline base64), uncompressed or
zlib-compressed (compressor="vtkZLibDataCompressor"), with header_type UInt32 or UInt64:
- uncompressed: base64 of [byte count][raw bytes];
- compressed: base64 of the header [number of blocks, uncompressed block size, uncompressed
  size of the last block, compressed size of each block], followed by a second base64 string
  of the concatenated zlib blocks.
"""
import base64
import math
import os
import xml.etree.ElementTree as ET
import zlib

import numpy as np

DTYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "Int32": "<i4", "Int16": "<i2", "Int8": "i1",
          "UInt64": "<u8", "UInt32": "<u4", "UInt16": "<u2", "UInt8": "u1"}


def read_pvd(path):
    """[(time, absolute path of the dataset file)] of a ParaView collection, in file order."""
    root = ET.parse(path).getroot()
    base = os.path.dirname(os.path.abspath(path))
    return [(float(d.get("timestep", "0")), os.path.join(base, d.get("file"))) for d in root.iter("DataSet")]


def _b64(text):
    return base64.b64decode(text + "=" * (-len(text) % 4))


def _b64_length(n_bytes):
    """Characters of the base64 text of n_bytes bytes (padded)."""
    return 4 * math.ceil(n_bytes / 3)


def _binary_bytes(text, header_type, compressed):
    """The raw bytes of one inline binary DataArray."""
    word = np.dtype(DTYPES[header_type])
    if not compressed:
        raw = _b64(text)
        n = int(np.frombuffer(raw[:word.itemsize], word)[0])
        return raw[word.itemsize:word.itemsize + n]
    n_blocks = int(np.frombuffer(_b64(text[:_b64_length(word.itemsize)])[:word.itemsize], word)[0])
    header_chars = _b64_length((3 + n_blocks) * word.itemsize)
    header = np.frombuffer(_b64(text[:header_chars])[:(3 + n_blocks) * word.itemsize], word)
    data = _b64(text[header_chars:])
    out, start = [], 0
    for size in header[3:]:
        out.append(zlib.decompress(data[start:start + int(size)]))
        start += int(size)
    raw = b"".join(out)
    expected = 0 if n_blocks == 0 else int(header[1]) * (n_blocks - 1) + int(header[2] or header[1])
    if len(raw) != expected:
        raise ValueError("compressed array: %d bytes after inflating, the header says %d" % (len(raw), expected))
    return raw


def decode_array(element, header_type="UInt64", compressed=False):
    """A DataArray element as a numpy array, shape (n, components) when components > 1."""
    dtype = np.dtype(DTYPES[element.get("type")])
    components = int(element.get("NumberOfComponents", "1"))
    text = "".join((element.text or "").split())
    fmt = element.get("format", "ascii")
    if fmt == "ascii":
        values = np.array((element.text or "").split(), dtype=dtype)
    elif fmt == "binary":
        values = np.frombuffer(_binary_bytes(text, header_type, compressed), dtype).copy()
    else:
        raise ValueError("DataArray %s: format %s is not supported" % (element.get("Name"), fmt))
    return values.reshape(-1, components) if components > 1 else values


def read_vtu(path):
    """The first piece of an UnstructuredGrid .vtu file as numpy arrays."""
    root = ET.parse(path).getroot()
    header_type = root.get("header_type", "UInt32")
    compressed = root.get("compressor") is not None
    if compressed and root.get("compressor") != "vtkZLibDataCompressor":
        raise ValueError("%s: compressor %s is not supported" % (path, root.get("compressor")))
    piece = root.find("UnstructuredGrid/Piece")

    def arrays(tag):
        node = piece.find(tag)
        return {} if node is None else {a.get("Name"): decode_array(a, header_type, compressed)
                                        for a in node.findall("DataArray")}

    cells = arrays("Cells")
    points = arrays("Points")
    points = next(iter(points.values())) if points else np.zeros((0, 3))
    if len(points) != int(piece.get("NumberOfPoints")):
        raise ValueError("%s: %d points, NumberOfPoints says %s" % (path, len(points), piece.get("NumberOfPoints")))
    return {"points": points,
            "point_data": arrays("PointData"), "cell_data": arrays("CellData"),
            "connectivity": cells.get("connectivity", np.zeros(0, np.int64)),
            "offsets": cells.get("offsets", np.zeros(0, np.int64)),
            "types": cells.get("types", np.zeros(0, np.uint8))}


def cell_point_lists(grid):
    """The point indices of each cell, from connectivity and offsets."""
    starts = np.concatenate([[0], grid["offsets"][:-1]]).astype(int)
    return [grid["connectivity"][s:e] for s, e in zip(starts, grid["offsets"].astype(int))]


def last_frame(directory, collection):
    """read_vtu of the last dataset of directory/collection.pvd, None without it."""
    pvd = os.path.join(directory, collection + ".pvd")
    if not os.path.exists(pvd):
        return None
    frames = read_pvd(pvd)
    return read_vtu(frames[-1][1]) if frames and os.path.exists(frames[-1][1]) else None
