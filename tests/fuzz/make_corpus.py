#!/usr/bin/env python3
"""Writes the seed corpora in corpus/<target>/: small valid inputs of every kind each reader
takes. Usage: make_corpus.py BUILD_DIR (a build with the tables, for the cube tables; ncgen
from netcdf-bin for the NetCDF files). Plain Python, no numpy."""
import gzip, os, shutil, struct, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
build = sys.argv[1]

def put(target, name, data):
    d = os.path.join(here, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())

# NRRD: a 5x4x3 short volume, attached and detached (the target writes what follows
# "@@DATA@@" to d.raw), raw and gzip, both byte orders, skips, geometry fields.
vals = [(i * 37) % 200 - 100 for i in range(60)]
le = struct.pack("<60h", *vals)
be = struct.pack(">60h", *vals)
base = "NRRD0004\ntype: short\ndimension: 3\nsizes: 5 4 3\n"
put("nrrd", "raw_le.nrrd", base.encode() + b"endian: little\nencoding: raw\n\n" + le)
put("nrrd", "raw_be.nrrd", base.encode() + b"endian: big\nencoding: raw\nspacings: 0.5 1 2\n\n" + be)
put("nrrd", "gzip.nrrd", base.encode() + b"endian: little\nencoding: gzip\n\n" + gzip.compress(le, mtime=0))
put("nrrd", "gzip_skip.nrrd", base.encode() + b"endian: little\nencoding: gzip\nbyte skip: 7\n\n" + gzip.compress(b"1234567" + le, mtime=0))
put("nrrd", "skips.nrrd", base.encode() + b"endian: little\nencoding: raw\nline skip: 2\nbyte skip: 3\n\nfirst\nsecond\nxyz" + le)
put("nrrd", "detached.nhdr", base.encode() + b"endian: little\nencoding: raw\ndata file: d.raw\n\n@@DATA@@\n" + le)
put("nrrd", "detached_end.nhdr", base.encode() + b"endian: little\nencoding: raw\nbyte skip: -1\ndatafile: d.raw\n\n@@DATA@@\nJUNK" + le)
put("nrrd", "detached_gz.nhdr", base.encode() + b"endian: little\nencoding: gz\ndata file: d.raw\n\n@@DATA@@\n" + gzip.compress(le, mtime=0))
put("nrrd", "float2d.nrrd", b"NRRD0005\n# comment\ntype: float\ndimension: 2\nsizes: 3 2\nspace directions: (0.5,0) (0,2)\nspace origin: (1,-1)\n"
    b"kinds: domain domain\nkey:=value\nencoding: raw\nendian: little\n\n" + struct.pack("<6f", 0, 1, 2, 3, 4, 5))
put("nrrd", "uchar4d.nrrd", b"NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 2 2 2\nencoding: raw\n\n" + bytes(range(16)))

# .npy: C and Fortran order, several dtypes, versions 1 and 2.
def npy(descr, shape, fortran, payload, version=1):
    header = "{'descr': '%s', 'fortran_order': %s, 'shape': (%s), }" % (descr, "True" if fortran else "False", shape)
    pre = 10 if version == 1 else 12
    header += " " * ((64 - (pre + len(header) + 1) % 64) % 64) + "\n"
    size = struct.pack("<H", len(header)) if version == 1 else struct.pack("<I", len(header))
    return b"\x93NUMPY" + bytes([version, 0]) + size + header.encode() + payload

put("npy", "f4_c.npy", npy("<f4", "3, 4, 2", False, struct.pack("<24f", *range(24))))
put("npy", "f4_f.npy", npy("<f4", "3, 4, 2", True, struct.pack("<24f", *range(24))))
put("npy", "u2_be.npy", npy(">u2", "6,", False, struct.pack(">6H", *range(6))))
put("npy", "f8_v2.npy", npy("<f8", "2, 2", False, struct.pack("<4d", 0.5, -1, 2, 3), version=2))
put("npy", "u1_4d.npy", npy("|u1", "2, 2, 2, 2", False, bytes(range(16))))
put("npy", "i4.npy", npy("<i4", "2, 3", False, struct.pack("<6i", -3, -2, -1, 0, 1, 2)))

# Tables: the generator's cube 1 and 2 tables (default and pure hull) and cube 3.
os.makedirs(os.path.join(here, "corpus", "table"), exist_ok=True)
for name in ["cube1-default", "cube2-default", "cube2-pure", "cube3-default"]:
    shutil.copy(os.path.join(build, "tables", name + ".ihtb"), os.path.join(here, "corpus", "table", name + ".ihtb"))

# Expressions: the first byte is the grid (fuzz_expression.cpp), the rest the expression.
for i, (shape, expr) in enumerate([
        (0b10111110, "sin(2*_pi*x)*cos(2*_pi*y)+sin(2*_pi*y)*cos(2*_pi*z)+sin(2*_pi*z)*cos(2*_pi*x)"),
        (0b00101101, "x^2+y^2+z^2-0.5"), (0b01011001, "x<0 ? -1/0 : 1/0"), (0b11010101, "sqrt(abs(x*y))-min(x,y,0.2)"),
        (0b00011100, "a=x*2, a+y"), (0b10010010, "exp(-x*x)*log(2+y)+rint(3*x)"), (0b00111111, "sum(x,y,z)/avg(1,2,3)+_e"),
        (0b01100110, "(x+1)*(y-1)/(z+3)"), (0b00001000, "x>0 && y<0 || z==0")]):
    put("expression", "e%d" % i, bytes([shape]) + expr.encode())

# NetCDF: classic, 64-bit offset and CDF-5 files from ncgen: a variable with coordinates,
# fill values and packing, an unlimited dimension.
cdl = """netcdf t {
dimensions:
  x = 4 ; y = 3 ; time = UNLIMITED ;
variables:
  float x(x) ; double y(y) ;
  double time(time) ;
  short temp(time, y, x) ;
    temp:_FillValue = -1s ; temp:scale_factor = 0.5f ; temp:add_offset = 1.f ;
  int other(y, x) ;
data:
  x = 0, 1, 2, 3 ; y = 0, 0.5, 2 ; time = 0, 1 ;
  temp = 1, 2, 3, 4, 5, -1, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24 ;
  other = 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12 ;
}
"""
single = "netcdf s {\ndimensions:\n  x = 3 ; y = 2 ;\nvariables:\n  %s v(y, x) ;\ndata:\n  v = 1, 2, 3, 4, 5, 6 ;\n}\n"
with tempfile.TemporaryDirectory() as tmp:
    jobs = [("temp", cdl, "nc3"), ("temp64", cdl, "nc6"), ("temp5", cdl, "nc5")] + \
           [("single_" + t, single % t, k) for t, k in [("float", "nc3"), ("byte", "nc3"), ("double", "nc6"), ("ushort", "nc5"), ("int64", "nc5")]]
    for name, text, kind in jobs:
        src = os.path.join(tmp, name + ".cdl")
        out = os.path.join(tmp, name + ".nc")
        with open(src, "w") as f:
            f.write(text)
        subprocess.run(["ncgen", "-k", kind, "-o", out, src], check=True)
        with open(out, "rb") as f:
            put("netcdf", name + ".nc", f.read())

# Polytopes: byte 0 is dimension (bit 0: 3D), variant (bit 1: pure hull) and points - 1 (bits
# 2-4), then coordinates c as bytes c + 8, then labelings, a byte each, at most 16 an input
# (fuzz_polytope.cpp): every labeling of each polytope, over as many inputs as that takes.
def polytope(name, flags, points):
    n = len(points)
    head = bytes([flags | (n - 1) << 2] + [c + 8 for p in points for c in p])
    for k in range(0, 1 << n, 16):
        put("polytope", "%s_%d" % (name, k // 16), head + bytes(range(k, min(k + 16, 1 << n))))
polytope("square", 0, [(0, 0), (2, 0), (0, 2), (2, 2)])
polytope("pentagon", 0, [(0, 0), (3, 0), (4, 2), (1, 4), (-1, 2)])
polytope("hexagon_pure", 2, [(2, 0), (1, 2), (-1, 2), (-2, 0), (-1, -2), (1, -2)])
polytope("cube", 1, [(0, 0, 0), (2, 0, 0), (0, 2, 0), (2, 2, 0), (0, 0, 2), (2, 0, 2), (0, 2, 2), (2, 2, 2)])
polytope("octahedron", 1, [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)])
polytope("bipyramid", 3, [(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, 3), (1, 1, -3)])
polytope("tetrahedron", 1, [(0, 0, 0), (3, 0, 0), (0, 3, 0), (0, 0, 3)])
# The checker's parity points at a vertex with one long edge (fuzz_polytope found it; now also
# Patches.CustomPolytopes).
polytope("regress-long-edge", 3, [(0, 4, 0), (0, 0, 4), (0, 0, -7), (-8, -8, -8), (-4, -8, -7), (1, 1, 3), (1, 1, -3)])
