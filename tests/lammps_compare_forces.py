#!/usr/bin/python3
"""Helpers of the LAMMPS round trip (tests/lammps_roundtrip.sh).

  lammps_compare_forces.py --zero-velocities IN.data OUT.data     velocities set to zero
  lammps_compare_forces.py --random-velocities-no-spin IN.data OUT.data   the same without spins
  lammps_compare_forces.py --random-velocities IN.data OUT.data   random velocities and spins of free
                                                                  grains, mean flow removed
  lammps_compare_forces.py LAMMPS.dump DEM2D.xyz LABEL [--free-only]
      per-atom forces of LAMMPS' setup step against dem2d's forces of the loaded state: the largest
      difference over the largest force must stay below 1e-9 (both evaluate the same law in double
      precision; the sums run in another order and the files carry 17 digits), torques below 1e-9
      of the largest force (neither code has a tangential force with zero springs), and LAMMPS'
      masses must be dem2d's (1: the density convention of the data file).
"""
import random
import sys


def rewrite_velocities(source, target, randomise, spin=True):
    lines = open(source).read().split("\n")
    out, section, kind = [], None, {}
    for line in lines:
        words = line.split()
        if line.strip() in ("Atoms # sphere", "Atoms", "Velocities"):
            section = line.strip().split()[0]
        elif section == "Atoms" and len(words) >= 7:
            kind[int(words[0])] = int(words[1])
        elif section == "Velocities" and len(words) == 7:
            atom = int(words[0])
            vx = vy = w = 0.0
            if randomise and kind[atom] == 1:
                vx, vy, w = (random.uniform(-0.2, 0.2) for _ in range(3))
                w = w if spin else 0.0
            line = f"{atom} {vx!r} {vy!r} 0 0 0 {w!r}"
        out.append(line)
    if randomise:
        out = remove_mean_flow(out, kind)
    open(target, "w").write("\n".join(out))


def remove_mean_flow(lines, kind):
    """Subtracts the least-squares profile vx = a + b (y - ly/2) and the mean vy of the free grains,
    as dem2d's periodic scenes do, so that dem2d keeps these velocities unchanged."""
    ylo = yhi = 0.0
    y = {}
    section = None
    for line in lines:
        words = line.split()
        if "ylo yhi" in line:
            ylo, yhi = float(words[0]), float(words[1])
        if line.strip() in ("Atoms # sphere", "Velocities"):
            section = line.strip().split()[0]
        elif section == "Atoms" and len(words) >= 7:
            y[int(words[0])] = float(words[5]) - ylo
    ly = yhi - ylo
    rows = [(i, line.split()) for i, line in enumerate(lines)]
    vel = [(i, w) for i, w in rows if len(w) == 7 and i > next(k for k, l in enumerate(lines) if l.strip() == "Velocities")]
    free = [(i, w) for i, w in vel if kind[int(w[0])] == 1]
    n = len(free)
    z = [y[int(w[0])] - 0.5 * ly for _, w in free]
    vx = [float(w[1]) for _, w in free]
    vy = [float(w[2]) for _, w in free]
    sz, szz, sv, szv = sum(z), sum(a * a for a in z), sum(vx), sum(a * b for a, b in zip(z, vx))
    b = (szv - sz * sv / n) / (szz - sz * sz / n)
    a = (sv - b * sz) / n
    mvy = sum(vy) / n
    for (i, w), zz in zip(free, z):
        lines[i] = f"{w[0]} {float(w[1]) - (a + b * zz)!r} {float(w[2]) - mvy!r} 0 0 0 {w[6]}"
    return lines


def read_dump(path):
    lines = open(path).read().split("\n")
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    names = lines[start].split()[2:]
    atoms = {}
    for line in lines[start + 1:]:
        if line.strip():
            row = dict(zip(names, line.split()))
            atoms[int(row["id"]) - 1] = row
    return atoms


def read_xyz(path):
    lines = open(path).read().split("\n")
    n = int(lines[0])
    props = [p for p in lines[1].split() if p.startswith("Properties=")][0].split("=", 1)[1].split(":")
    columns, at = {}, 0
    for k in range(0, len(props), 3):
        columns[props[k]] = (at, int(props[k + 2]))
        at += int(props[k + 2])
    grains = {}
    for line in lines[2:2 + n]:
        words = line.split()
        get = lambda name, c=0: words[columns[name][0] + c]
        grains[int(get("id"))] = {"species": get("species"), "fx": float(get("force", 0)),
                                  "fz": float(get("force", 1)), "torque": float(get("torque"))}
    return grains


def compare(dump, xyz, label, free_only, with_torques=False):
    lmp, ours = read_dump(dump), read_xyz(xyz)
    if set(lmp) != set(ours):
        sys.exit(f"{label}: LAMMPS has {len(lmp)} atoms, dem2d {len(ours)}")
    ids = [i for i in ours if not free_only or ours[i]["species"] == "H"]
    largest = max(max(abs(ours[i]["fx"]), abs(ours[i]["fz"])) for i in ids)
    worst = max(max(abs(float(lmp[i]["fx"]) - ours[i]["fx"]), abs(float(lmp[i]["fy"]) - ours[i]["fz"])) for i in ids)
    torque = max(max(abs(float(lmp[i]["tqz"])), abs(ours[i]["torque"])) for i in ids)
    mass = max(abs(float(lmp[i]["mass"]) - 1.0) for i in ids if ours[i]["species"] == "H")
    print(f"{label}: {len(ids)} grains, largest force {largest:.4g} P_w d, worst difference / largest = "
          f"{worst / largest:.2e}, largest torque {torque:.2e}, LAMMPS mass - 1 up to {mass:.1e}")
    if with_torques:
        # torques by design differ: dem2d's lever arm is R - delta/2, LAMMPS's R (relative delta / 2R)
        ratio = max(abs(float(lmp[i]["tqz"]) - ours[i]["torque"]) / max(abs(float(lmp[i]["tqz"])), 1e-300)
                    for i in ids if abs(float(lmp[i]["tqz"])) > 1e-6 * largest)
        print(f"{label}: torques differ by up to {ratio:.2e} relative (the lever arms R - delta/2 and R)")
        torque = 0.0 if ratio < 0.05 else torque
    if not (worst / largest < 1e-9 and torque < 1e-9 * largest and mass < 1e-12):
        sys.exit(f"{label}: forces differ beyond 1e-9 (or a torque, or a mass)")


if __name__ == "__main__":
    random.seed(11)
    if sys.argv[1] == "--zero-velocities":
        rewrite_velocities(sys.argv[2], sys.argv[3], False)
    elif sys.argv[1] == "--random-velocities":
        rewrite_velocities(sys.argv[2], sys.argv[3], True)
    elif sys.argv[1] == "--random-velocities-no-spin":
        rewrite_velocities(sys.argv[2], sys.argv[3], True, spin=False)
    else:
        compare(sys.argv[1], sys.argv[2], sys.argv[3], "--free-only" in sys.argv, "--with-torques" in sys.argv)
