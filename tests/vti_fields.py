"""Reads the cell arrays of a fictio fields_*.vti (VTK XML ImageData, inline binary, zlib) with
the Python standard library only, for the shell tests.

    import vti_fields
    f = vti_fields.read("fields_final.vti")
    f.n            # cells (nx, ny, nz)
    f.h            # cell size (spacing) [m]
    f.cell["p"]    # flat list, cell (i, j, k) at i + nx (j + ny k)
    f.plane_mean("void_fraction", k)
"""
import base64
import struct
import xml.etree.ElementTree as ET
import zlib


class Fields:
    def __init__(self, n, h, origin, cell):
        self.n, self.h, self.origin, self.cell = n, h, origin, cell

    def plane_mean(self, name, k):
        nx, ny, _ = self.n
        a = self.cell[name]
        base = nx * ny * k
        return sum(a[base:base + nx * ny]) / (nx * ny)


def _decode(text, header_type, dtype, compressed):
    hfmt, hsize = {"UInt32": ("I", 4), "UInt64": ("Q", 8)}[header_type]
    vfmt, vsize = {"Float64": ("d", 8), "Float32": ("f", 4), "Int32": ("i", 4),
                   "UInt8": ("B", 1), "Int64": ("q", 8)}[dtype]
    text = "".join(text.split())
    if not compressed:
        raw = base64.b64decode(text)
        nbytes = struct.unpack("<" + hfmt, raw[:hsize])[0]
        data = raw[hsize:hsize + nbytes]
    else:
        # header [blocks, block size, last block size, compressed sizes...], base64 on its own
        first = base64.b64decode(text[:4 * ((3 * hsize + 2) // 3)])
        nblocks = struct.unpack("<" + hfmt, first[:hsize])[0]
        hlen = (3 + nblocks) * hsize
        hchars = 4 * ((hlen + 2) // 3)
        header = struct.unpack("<%d%s" % (3 + nblocks, hfmt), base64.b64decode(text[:hchars])[:hlen])
        body = base64.b64decode(text[hchars:])
        data, pos = b"", 0
        for size in header[3:]:
            data += zlib.decompress(body[pos:pos + size])
            pos += size
    count = len(data) // vsize
    return list(struct.unpack("<%d%s" % (count, vfmt), data[:count * vsize]))


def read(path):
    root = ET.parse(path).getroot()
    if root.get("byte_order", "LittleEndian") != "LittleEndian":
        raise ValueError(path + ": big-endian file")
    header_type = root.get("header_type", "UInt32")
    compressed = root.get("compressor") is not None
    image = root.find("ImageData")
    e = [int(v) for v in image.get("WholeExtent").split()]
    n = (e[1] - e[0], e[3] - e[2], e[5] - e[4])
    h = float(image.get("Spacing").split()[0])
    origin = [float(v) for v in image.get("Origin").split()]
    cell = {}
    for a in image.find("Piece").find("CellData").findall("DataArray"):
        if a.get("format") != "binary":
            raise ValueError(path + ": array " + a.get("Name") + " is not inline binary")
        cell[a.get("Name")] = _decode(a.text or "", header_type, a.get("type"), compressed)
    return Fields(n, h, origin, cell)
