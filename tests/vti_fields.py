"""Reads the cell arrays of a fictio fields_*.vti (VTK XML ImageData, inline binary, zlib), and
the points and point arrays of a particles_*.vtp / spheres_*.vtp (PolyData), with the Python
standard library only, for the shell tests.

    import vti_fields
    f = vti_fields.read("fields_final.vti")
    f.n            # cells (nx, ny, nz)
    f.h            # cell size (spacing) [m]
    f.cell["pressure"]    # flat list, cell (i, j, k) at i + nx (j + ny k)
    f.plane_mean("void_fraction", k)
    p = vti_fields.read_points("particles_final.vtp")
    p["Points"]    # flat list x0, y0, z0, x1, ...; p["kind"], p["radius"], ... likewise
    vti_fields.array_info("particles_final.vtp")  # [(name, type, components)] in file order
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


def _root(path):
    root = ET.parse(path).getroot()
    if root.get("byte_order", "LittleEndian") != "LittleEndian":
        raise ValueError(path + ": big-endian file")
    return root, root.get("header_type", "UInt32"), root.get("compressor") is not None


def _arrays(path, parent, header_type, compressed):
    out = {}
    for a in parent.findall("DataArray"):
        if a.get("format") != "binary":
            raise ValueError(path + ": array " + a.get("Name") + " is not inline binary")
        out[a.get("Name")] = _decode(a.text or "", header_type, a.get("type"), compressed)
    return out


def read_points(path):
    root, header_type, compressed = _root(path)
    piece = root.find("PolyData").find("Piece")
    out = _arrays(path, piece.find("PointData"), header_type, compressed)
    out.update(_arrays(path, piece.find("Points"), header_type, compressed))
    out["NumberOfPoints"] = int(piece.get("NumberOfPoints"))
    return out


def read(path):
    root, header_type, compressed = _root(path)
    image = root.find("ImageData")
    e = [int(v) for v in image.get("WholeExtent").split()]
    n = (e[1] - e[0], e[3] - e[2], e[5] - e[4])
    h = float(image.get("Spacing").split()[0])
    origin = [float(v) for v in image.get("Origin").split()]
    return Fields(n, h, origin, _arrays(path, image.find("Piece").find("CellData"), header_type, compressed))


def array_info(path):
    """(name, VTK type, components) of each point array of a .vtp or cell array of a .vti."""
    root, _, _ = _root(path)
    poly = root.find("PolyData")
    piece = (poly if poly is not None else root.find("ImageData")).find("Piece")
    arrays = piece.find("PointData" if poly is not None else "CellData")
    return [(a.get("Name"), a.get("type"), int(a.get("NumberOfComponents", "1")))
            for a in arrays.findall("DataArray")]
