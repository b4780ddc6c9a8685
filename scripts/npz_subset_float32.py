"""Copies the named float64 arrays of an .npz into a new deflated .npz as float32 (stdlib only).

Usage: npz_subset_float32.py IN.npz OUT.npz NAME...
"""
import ast
import struct
import sys
import zipfile


def read_npy(data):
    assert data[:6] == b"\x93NUMPY", "not an npy entry"
    major = data[6]
    if major == 1:
        (header_len,) = struct.unpack("<H", data[8:10])
        start = 10
    else:
        (header_len,) = struct.unpack("<I", data[8:12])
        start = 12
    header = ast.literal_eval(data[start:start + header_len].decode("latin1"))
    assert header["descr"] == "<f8" and not header["fortran_order"], header
    body = data[start + header_len:]
    return header["shape"], struct.unpack("<%dd" % (len(body) // 8), body)


def write_npy(shape, values):
    header = "{'descr': '<f4', 'fortran_order': False, 'shape': %s, }" % (repr(tuple(shape)),)
    pad = 64 - (10 + len(header) + 1) % 64
    header = header + " " * pad + "\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode("latin1") + \
        struct.pack("<%df" % len(values), *values)


def main():
    src, dst, names = sys.argv[1], sys.argv[2], sys.argv[3:]
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for name in names:
            shape, values = read_npy(zin.read(name + ".npy"))
            zout.writestr(name + ".npy", write_npy(shape, values))


if __name__ == "__main__":
    main()
