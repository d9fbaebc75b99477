#!/usr/bin/env python3
"""Converts the ASCII STL files of the OpenSim JAM Lenhart 2015 knee to binary STL, and proves
the conversion loses nothing: every number of the ASCII file must be the decimal rendering of a
float32 (re-printing the float32 in the file's own format gives back the same value), so the
binary file's float32 values are exactly the ASCII file's values rounded to float32, which is
all the precision the ASCII file carried. Exits non-zero (and writes nothing) otherwise.

usage: ascii_to_binary_stl.py IN.stl OUT.stl "80-byte header text"
"""
import struct
import sys


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def carried_by_float32(token):
    value = float(token)
    single = f32(value)
    mantissa = token.lower().split("e")[0].lstrip("+-")
    digits = len(mantissa.replace(".", "").lstrip("0")) or 1
    # The float32, printed with as many significant digits as the token has, is the token.
    return float(f"{single:.{max(digits, 1) - 1}e}") == value


def main():
    src, dst, header = sys.argv[1], sys.argv[2], sys.argv[3].encode("ascii")
    if len(header) > 80 or header.lower().startswith(b"solid"):
        sys.exit("header must be at most 80 bytes and must not start with 'solid'")
    words = open(src, encoding="ascii").read().split()
    facets, bad, i = [], 0, 0
    while i < len(words):
        if words[i] == "facet":
            normal = words[i + 2:i + 5]
            j = i + 5
            verts = []
            while words[j] != "endfacet":
                if words[j] == "vertex":
                    verts.append(words[j + 1:j + 4])
                    j += 4
                else:
                    j += 1
            if len(verts) != 3:
                sys.exit(f"{src}: facet with {len(verts)} vertices")
            for t in normal + [c for v in verts for c in v]:
                bad += 0 if carried_by_float32(t) else 1
            facets.append((normal, verts))
            i = j + 1
        else:
            i += 1
    if bad:
        sys.exit(f"{src}: {bad} numbers carry more precision than float32: keep the ASCII file")
    with open(dst, "wb") as out:
        out.write(header.ljust(80, b" "))
        out.write(struct.pack("<I", len(facets)))
        for normal, verts in facets:
            vals = [float(x) for x in normal] + [float(c) for v in verts for c in v]
            out.write(struct.pack("<12fH", *vals, 0))
    print(f"{src}: {len(facets)} facets, every number exactly a float32; wrote {dst}")


if __name__ == "__main__":
    main()
