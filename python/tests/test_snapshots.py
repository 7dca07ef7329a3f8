"""The snapshots a run writes open in the tools people read them with: ASE (extended XYZ: positions,
the per-grain arrays, the cell and its periodicity), VTK (final.vtp: points and point data), and the
package's own readers; OVITO's convention (species as the particle type, pos/velo/force columns) kept."""
from __future__ import annotations

import os
import subprocess

import numpy as np
import pytest

from dem2d import read_run

SMOKE = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "tests", "smoke.toml")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> str:
    binary = os.environ.get("DEM2D_BINARY")
    if not binary or not os.path.exists(binary):
        pytest.skip("DEM2D_BINARY (the built dem2d) is not set: run through ctest")
    out = str(tmp_path_factory.mktemp("snapshots") / "run")
    subprocess.run([binary, "run", SMOKE, "--out", out, "--quiet", "--set", "output.plots=false"], check=True)
    return out


def test_ase_reads_the_extended_xyz(run_dir: str) -> None:
    ase_io = pytest.importorskip("ase.io")
    atoms = ase_io.read(os.path.join(run_dir, "final.xyz"))
    run = read_run(run_dir)
    assert len(atoms) == run.number("grains")
    assert set(atoms.get_chemical_symbols()) <= {"H", "He"}  # free grains H, wall grains He
    assert set(atoms.arrays["kind"]) <= {"grain", "wall"}
    assert np.all(atoms.arrays["radius"] > 0)
    assert atoms.arrays["velo"].shape == (len(atoms), 3) and atoms.arrays["force"].shape == (len(atoms), 3)
    assert list(atoms.pbc) == [True, True, False]  # the smoke run's box is periodic in x and z (model z is y)
    assert np.allclose(atoms.positions[:, 2], 0.0)


def test_vtk_reads_the_polydata(run_dir: str) -> None:
    vtk = pytest.importorskip("vtk")
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(os.path.join(run_dir, "final.vtp"))
    reader.Update()
    data = reader.GetOutput()
    run = read_run(run_dir)
    assert data.GetNumberOfPoints() == run.number("grains")
    names = {data.GetPointData().GetArrayName(k) for k in range(data.GetPointData().GetNumberOfArrays())}
    assert names == {"id", "kind", "radius", "velocity", "omega", "force", "torque"}
    # the points and a field equal the extended XYZ's (two writers of one state)
    from vtk.util.numpy_support import vtk_to_numpy  # type: ignore[import]
    ase_io = pytest.importorskip("ase.io")
    atoms = ase_io.read(os.path.join(run_dir, "final.xyz"))
    order = np.argsort(vtk_to_numpy(data.GetPointData().GetArray("id")))
    assert np.array_equal(vtk_to_numpy(data.GetPoints().GetData())[order][:, :2], atoms.positions[np.argsort(atoms.arrays["id"])][:, :2])
    assert np.array_equal(vtk_to_numpy(data.GetPointData().GetArray("radius"))[order], atoms.arrays["radius"][np.argsort(atoms.arrays["id"])])


def test_the_package_reads_the_run(run_dir: str) -> None:
    run = read_run(run_dir)
    profiles = run.profiles
    assert profiles.z.size > 0 and np.isfinite(profiles["phi"]).any()
    assert run.blocks.blocks >= 2
    assert run.blocks["phi"].shape == (run.blocks.blocks, profiles.z.size)
    # the block means average to the profile (the same numbers, two files)
    assert np.allclose(np.nanmean(run.blocks["phi"], axis=0), profiles["phi"], equal_nan=True, rtol=1e-12)
    with pytest.raises(Exception, match="no profile column 'nothing'"):
        profiles["nothing"]


def test_the_manuals_lines_load_a_run_and_plot_its_profile(run_dir: str, tmp_path: object) -> None:
    """The manual's plotting example (docs/howto/python.md) on a fresh run of this build (the manual's
    tutorials run it on the committed one)."""
    import re
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    with open(os.path.join(root, "docs", "howto", "python.md")) as f:
        blocks = [b for b in re.findall(r"```python\n(.*?)```", f.read(), re.S) if "savefig" in b]
    assert blocks, "docs/howto/python.md has no plotting example"
    code = blocks[0].replace('"docs/results/shear_cell_Yb0.9"', repr(run_dir)).replace('"ux.png"', repr(os.path.join(str(tmp_path), "ux.png")))
    assert repr(run_dir) in code, "the example no longer reads docs/results/shear_cell_Yb0.9"
    exec(compile(code, "docs/howto/python.md", "exec"), {})
    assert os.path.getsize(os.path.join(str(tmp_path), "ux.png")) > 1000
