#!/usr/bin/python3
"""Writes the crafted checkpoints of issue 39 (8) and (5) into tests/fuzz/regressions/resume/:
payloads of the committed seed corpus (tests/fuzz/corpus/resume) with one counter, grid or flag of
the run's bookkeeping altered. Each must be refused with a clear error (the doctest suite replays
them, the fuzz target mutates them further); before issue 39 each ran to a result.

Usage: /usr/bin/python3 tests/fuzz/tools/craft_resume_regressions.py   (from the repository root)
"""
import math
import os
import struct

CORPUS = "tests/fuzz/corpus/resume"
OUT = "tests/fuzz/regressions/resume"


def fields(payload):
    """The payload as [name, code, element size, count, bytes] (io/checkpoint_file.cpp's layout)."""
    at, out = 0, []
    while at < len(payload):
        (length,) = struct.unpack_from("<H", payload, at)
        at += 2
        name = payload[at:at + length].decode()
        at += length
        code, size = chr(payload[at]), payload[at + 1]
        (count,) = struct.unpack_from("<Q", payload, at + 2)
        at += 10
        out.append([name, code, size, count, bytearray(payload[at:at + size * count])])
        at += size * count
    return out


def encode(fs):
    return b"".join(struct.pack("<H", len(n)) + n.encode() + c.encode() + bytes([s]) + struct.pack("<Q", k) + bytes(d)
                    for n, c, s, k, d in fs)


def field(fs, name):
    return next(f for f in fs if f[0] == name)


def get(fs, name, fmt, index=0):
    f = field(fs, name)
    return struct.unpack_from(fmt, f[4], index * f[2])[0]


def put(fs, name, fmt, value, index=0):
    f = field(fs, name)
    struct.pack_into(fmt, f[4], index * f[2], value)


def shorten(fs, name, n):
    f = field(fs, name)
    f[3] -= n
    del f[4][f[3] * f[2]:]


def lowest_set_bit(n):
    return (n & -n).bit_length() - 1


CRAFTS = {
    # (5) blocks_done whose product with the slab grid's size wraps to the empty block array's size
    "blocks-done-wraps-the-size-check": lambda fs: (
        put(fs, "profiles.blocks_done", "<Q", 1 << (64 - lowest_set_bit(field(fs, "profiles.sums")[3]))),
        shorten(fs, "profiles.blocks", field(fs, "profiles.blocks")[3])),
    "measurement-half-as-long": lambda fs: put(fs, "run.measure_end", "<Q",
                                               get(fs, "run.measure_end", "<Q") - (get(fs, "run.measure_end", "<Q") - get(fs, "run.transient_end", "<Q")) // 2),
    "measurement-not-whole-blocks": lambda fs: put(fs, "run.measure_end", "<Q", get(fs, "run.measure_end", "<Q") + 7),
    "transient-ends-after-the-step": lambda fs: (
        put(fs, "run.transient_end", "<Q", get(fs, "simulation.steps", "<Q") + 10 ** 6),
        put(fs, "run.measure_end", "<Q", get(fs, "simulation.steps", "<Q") + 10 ** 6 + get(fs, "run.measure_end", "<Q") - get(fs, "run.transient_end", "<Q"))),
    "steps-past-the-end": lambda fs: put(fs, "simulation.steps", "<Q", get(fs, "run.measure_end", "<Q") + 10),
    "nan-sample": lambda fs: put(fs, next(f[0] for f in fs if f[0].startswith("samples.")), "<d", math.nan, 1),
    "a-series-one-short": lambda fs: shorten(fs, next(f[0] for f in fs if f[0].startswith("samples.")), 1),
    "samples-in-block-beyond-the-block": lambda fs: put(fs, "profiles.samples_in_block", "<Q", 10 ** 6),
    "another-block-length": lambda fs: put(fs, "profiles.samples_per_block", "<Q", get(fs, "profiles.samples_per_block", "<Q") + 1),
    "slabs-twice-as-wide": lambda fs: put(fs, "profiles.slab_width", "<d", 2 * get(fs, "profiles.slab_width", "<d")),
    "shifted-slab-grid": lambda fs: put(fs, "profiles.z_min", "<d", get(fs, "profiles.z_min", "<d") + 1),
    "periodic-z-flipped": lambda fs: put(fs, "box.periodic_z", "<?", not get(fs, "box.periodic_z", "<?")),
    "grain-of-mass-1e-300": lambda fs: put(fs, "store.inv_mass", "<d", 1e300,
                                           next(k for k in range(field(fs, "store.kind")[3]) if field(fs, "store.kind")[4][k] == 0)),
    "negative-wall-seconds": lambda fs: put(fs, "run.wall_seconds", "<d", -5.0),
}


def main():
    for seed in sorted(os.listdir(CORPUS)):
        base = open(os.path.join(CORPUS, seed), "rb").read()
        stem = os.path.splitext(seed)[0]
        for name, craft in CRAFTS.items():
            fs = fields(base)
            craft(fs)
            path = os.path.join(OUT, f"crafted-{stem}-{name}")
            with open(path, "wb") as f:
                f.write(encode(fs))
            print(path)
    # the Lees-Edwards seed's images at another shear rate; the micro-rheometer's bands elsewhere
    fs = fields(open(os.path.join(CORPUS, "le.payload"), "rb").read())
    put(fs, "box.shear_velocity", "<d", 2 * get(fs, "box.shear_velocity", "<d"))
    open(os.path.join(OUT, "crafted-le-images-at-another-rate"), "wb").write(encode(fs))
    fs = fields(open(os.path.join(CORPUS, "micro.payload"), "rb").read())
    put(fs, "bands.layer_thickness", "<d", 1.5 * get(fs, "bands.layer_thickness", "<d"))
    open(os.path.join(OUT, "crafted-micro-bands-elsewhere"), "wb").write(encode(fs))


if __name__ == "__main__":
    main()
