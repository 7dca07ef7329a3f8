"""The LAMMPS rheology comparison's own arithmetic: the rescaled state and the judgement."""
from __future__ import annotations

import math
import os

import pytest

from studies.lammps_rheology.lammps_rheology import rescale, row_of
from dem2d.stats import mean_se

DATA = """LAMMPS data file (a test)

2 atoms
1 atom types

0 4.0 xlo xhi
0 2.0 ylo yhi
-0.5 0.5 zlo zhi
0.25 0 0 xy xz yz

Atoms # sphere

1 1 1.0 1.27 1.0 0.5 0
2 1 1.0 1.27 3.0 1.5 0

Velocities

1 -0.05 0.01 0 0 0 0.3
2 0.05 -0.02 0 0 0 0.1
"""


def test_rescale_scales_the_height_to_the_packing_fraction_and_keeps_the_streaming_profile(tmp_path: os.PathLike[str]) -> None:
    source, target = os.path.join(tmp_path, "a.data"), os.path.join(tmp_path, "b.data")
    with open(source, "w") as f:
        f.write(DATA)
    now = 2 * math.pi / 4 / (4.0 * 2.0)
    scale = rescale(source, target, now / 1.01, shear_rate=0.1)  # 1 % looser: the height grows by 1 %
    assert scale == pytest.approx(1.01)
    text = open(target).read().split("\n")
    heights = [line.split() for line in text if line.endswith("ylo yhi")]
    assert float(heights[0][0]) == 0.0 and float(heights[0][1]) == pytest.approx(2.02)
    atoms = {line.split()[0]: line.split() for line in text[text.index("Atoms # sphere") + 2:][:2]}
    assert float(atoms["1"][5]) == pytest.approx(0.505) and float(atoms["2"][5]) == pytest.approx(1.515)
    assert float(atoms["1"][4]) == 1.0  # x kept
    velocities = {line.split()[0]: line.split() for line in text[text.index("Velocities") + 2:][:2]}
    # vx - 0.1 (y - y_centre) is kept: grain 1 at y - y_c = -0.5 -> -0.505, so vx -> -0.05 - 0.0005
    assert float(velocities["1"][1]) == pytest.approx(-0.0505)
    assert float(velocities["2"][1]) == pytest.approx(0.0505)
    assert float(velocities["1"][2]) == 0.01 and "0.25 0 0 xy xz yz" in text  # vz and the tilt kept


def test_mean_error_is_the_standard_error_of_the_blocks() -> None:
    mean, error = mean_se([1.0, 2.0, 3.0, 4.0])
    assert mean == 2.5
    assert error == pytest.approx(math.sqrt(5 / 3 / 4))


def test_a_row_judges_pressure_and_mu_in_combined_errors(tmp_path: os.PathLike[str]) -> None:
    work = str(tmp_path)
    for tag, text in (("P0.1", "mu = 0.37\nmu_err = 0.01\npacking_fraction = 0.79\npacking_fraction_err = 0.001\n"),
                      ("V0.1", "mu = 0.38\nmu_err = 0.003\npressure_box_Pw = 1.2\npressure_box_Pw_err = 0.04\n"
                               "packing_fraction = 0.79\ninertial_number = 0.09\nstrain_measured = 30.0\n")):
        os.makedirs(os.path.join(work, tag))
        with open(os.path.join(work, tag, "summary.toml"), "w") as f:
            f.write(text)
    with open(os.path.join(work, "L0.1.blocks"), "w") as f:
        f.write("# Time-averaged data\n# TimeStep v_p v_mu\n" + "".join(f"{k} {p} {m}\n" for k, (p, m) in
                enumerate([(1.0, 0.37), (1.1, 0.375), (0.9, 0.365), (1.0, 0.37)])))
    r = row_of(work, 0.1)
    p_err = math.sqrt(0.02 / 3 / 4)
    assert r["lammps_P_Pw"] == pytest.approx(1.0)
    assert r["P_difference_sigmas"] == pytest.approx(0.2 / math.hypot(0.04, p_err))
    assert r["lammps_I"] == pytest.approx(0.09 * math.sqrt(1.2))  # the same gammadot: I ~ P^(-1/2)
    assert r["mu_difference_sigmas"] > 1
