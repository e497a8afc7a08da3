"""``propagate field`` (issue 28): the field of a stored step on a grid, to NetCDF and VTK, against
Griffith's dimensional closed form, its symmetries, and bad input answered in one line."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from propagate.drivers.run import simulate
from propagate.scene import load_scene

ROOT = Path(__file__).resolve().parents[3]


def cli(*args):
    return subprocess.run([sys.executable, "-m", "propagate.cli", *args], capture_output=True, text=True,
                          check=False, timeout=300)


@pytest.fixture(scope="module")
def griffith(tmp_path_factory):
    out = tmp_path_factory.mktemp("field") / "lefm.h5"
    simulate(load_scene(str(ROOT / "runs" / "lefm_griffith.toml")), out=str(out))
    return out


def griffith_field(x, y, a, sigma):
    """Dimensional Griffith crack, E = 1: ``Z = sigma z / sqrt(z^2 - a^2)`` with the far field in it,
    ``sigma22 = Re Z + y Im Z'``, ``sigma11 = Re Z - y Im Z' - sigma``, ``sigma12 = -y Re Z'``."""
    z = x + 1j * np.where(y == 0.0, 1e-300, y)
    root = np.sqrt(z - a) * np.sqrt(z + a)
    zf = sigma * z / root
    dz = -sigma * a * a / root**3
    return zf.real - y * dz.imag - sigma, zf.real + y * dz.imag, -y * dz.real


def test_the_netcdf_field_of_a_lefm_step_is_griffiths_in_the_scenes_units(griffith, tmp_path):
    import xarray as xr
    out = tmp_path / "f.nc"
    p = cli("field", str(griffith), "--step", "40", "--netcdf", str(out), "--points", "60")
    assert p.returncode == 0, p.stderr
    ds = xr.open_dataset(out, engine="h5netcdf")
    a, load = float(ds.attrs["half_length"]), float(ds.attrs["load"])
    assert ds.x.attrs["units"] == "nm" and ds.sigma22.dims == ("y", "x")
    gx, gy = np.meshgrid(ds.x.values, ds.y.values)
    s11, s22, s12 = griffith_field(gx, gy, a, load)
    finite = np.isfinite(ds.sigma22.values)
    assert finite.mean() > 0.99
    for got, want in ((ds.sigma11, s11), (ds.sigma22, s22), (ds.sigma12, s12)):
        assert np.allclose(got.values[finite], want[finite], rtol=1e-9, atol=1e-12 * load)
    # mode I: u2 and sigma12 odd in y, the rest even (the line's row once, in the middle)
    mid = ds.y.size // 2
    assert ds.y.values[mid] == 0.0
    assert np.allclose(ds.u2.values[mid + 1:], -ds.u2.values[mid - 1::-1]) and np.allclose(
        ds.sigma22.values[mid + 1:], ds.sigma22.values[mid - 1::-1])


def test_the_vtk_field_parts_the_faces_where_the_crack_opens(tmp_path):
    import meshio
    hist = tmp_path / "patch.h5"
    simulate(load_scene(str(ROOT / "runs" / "patch_constant.toml")), out=str(hist))
    out = tmp_path / "f.vtu"
    p = cli("field", str(hist), "--step", "30", "--vtk", str(out), "--points", "40")
    assert p.returncode == 0, p.stderr
    assert "constant by hp" in p.stdout
    mesh = meshio.read(out)
    assert set(mesh.point_data) >= {"u", "sigma", "von_mises", "hydrostatic", "sigma_error"}
    pts, u = mesh.points, mesh.point_data["u"]
    on_line = (pts[:, 1] == 0.0) & (np.abs(pts[:, 0]) < 0.5)
    upper = u[on_line][u[on_line][:, 1] > 0]
    lower = u[on_line][u[on_line][:, 1] < 0]
    assert upper.size and lower.size and np.allclose(np.sort(upper[:, 1]), np.sort(-lower[:, 1]))


@pytest.mark.parametrize("args, flag", [
    (["--step", "9999", "--vtk", "x.vtu"], "--step"),
    (["--step", "1"], "--vtk"),
    (["--step", "1", "--vtk", "x.vtu", "--netcdf", "x.nc"], "--vtk"),
    (["--vtk", "x.vtu"], "--step"),
    (["--time", "1.0", "--vtk", "x.vtu"], "--time"),
    (["--step", "1", "--vtk", "x.vtu", "--points", "100000"], "--points"),
    (["--step", "1", "--vtk", "x.vtu", "--extent", "0.5"], "--extent"),
    (["--step", "1", "--vtk", "x.txt"], "--vtk"),
])
def test_bad_field_arguments_exit_2_with_one_line_naming_the_flag(griffith, tmp_path, args, flag):
    args = [str(tmp_path / a) if a.endswith((".vtu", ".nc", ".txt")) else a for a in args]
    p = cli("field", str(griffith), *args)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and flag in p.stderr, p.stderr
    assert not list(tmp_path.iterdir())


def test_an_existing_output_is_kept_without_force(griffith, tmp_path):
    out = tmp_path / "f.nc"
    out.write_text("keep")
    p = cli("field", str(griffith), "--step", "1", "--netcdf", str(out))
    assert p.returncode == 2 and "--force" in p.stderr and out.read_text() == "keep"


@pytest.mark.parametrize("name", ["nano_ccts", "nano_so"])
def test_the_field_of_a_curvature_or_steigmann_ogden_step_is_its_solutions_in_the_scenes_units(tmp_path, name):
    """Faces with shear (docs/planefield.md (F13)): the step solved again at its half-length and
    load, its field at grid points, dimensional (``sigma E``, lengths ``x a``)."""
    import xarray as xr

    from propagate.views.bodyfield import step_solution
    scene = load_scene(str(ROOT / "runs" / f"{name}.toml")).replace({"load.steps": 3, "load.stop": 0.001})
    hist = simulate(scene, out=str(tmp_path / "h.h5"))
    p = cli("field", str(tmp_path / "h.h5"), "--step", "2", "--netcdf", str(tmp_path / "f.nc"), "--points", "40")
    assert p.returncode == 0, p.stderr
    a, load = float(hist.steps["half_length"][2]), float(hist.steps["load"][2])
    sol = step_solution(scene, a, load)
    with xr.open_dataset(tmp_path / "f.nc", engine="h5netcdf") as ds:
        ix, iy = [3, 20, 36], [50, 60, 70]
        x, y = ds["x"].values[ix], ds["y"].values[iy]
        want = sol.field(x / a, y / a, estimate=False).sigma * scene.E
        np.testing.assert_allclose(ds["sigma12"].values[iy, ix], want[..., 0, 1], rtol=1e-12, atol=1e-15 * scene.E)
        np.testing.assert_allclose(ds["sigma22"].values[iy, ix], want[..., 1, 1], rtol=1e-12)


def test_the_field_of_a_body_force_step_is_its_solution_in_the_scenes_units(tmp_path):
    """A history of the curvature model with the mutual body force (Section 3.5): ``propagate field``
    writes the field of the step's solution (quasistatic.gapfield), in the scene's units, with the
    faces' opening on the line behind the tips."""
    import xarray as xr

    from propagate.files.history import load
    from propagate.scene import parse_scene
    from propagate.views.bodyfield import step_solution
    from tests.propagate.scene.test_scene_potentials import EXPO
    from tests.propagate.scenes import CCTS
    text = CCTS.replace('kind = "ccts"\nsigma_crit = 0.003', 'kind = "ccts"\nstress = "face"\nsigma_crit = 0.003')
    text = text.replace("[crack]", f"[body_force]\npotential = {EXPO}\n[crack]").replace("tol = 1e-8", "tol = 1e-6")
    scene = parse_scene(text.replace("stop = 0.02\nsteps = 21", "stop = 0.004\nsteps = 2"))
    simulate(scene, out=str(tmp_path / "b.h5"))
    p = cli("field", str(tmp_path / "b.h5"), "--step", "1", "--netcdf", str(tmp_path / "g.nc"), "--points", "40")
    assert p.returncode == 0, p.stderr
    hist = load(str(tmp_path / "b.h5"))
    a, load_ = float(hist.steps["half_length"][1]), float(hist.steps["load"][1])
    sol = step_solution(scene, a, load_)
    assert sol.body_force is not None
    with xr.open_dataset(tmp_path / "g.nc", engine="h5netcdf") as ds:
        ix, iy = [3, 20, 36], [30, 35, 40]
        x, y = ds["x"].values[ix], ds["y"].values[iy]
        want = sol.field(x / a, y / a, estimate=False)
        np.testing.assert_allclose(ds["sigma22"].values[iy, ix], want.sigma[..., 1, 1] * scene.E, rtol=1e-12)
        np.testing.assert_allclose(ds["u1"].values[iy, ix], want.u[..., 0] * a, rtol=1e-12)
        mid = ds.y.size // 2
        faces = np.abs(ds["x"].values) < 0.9 * a
        np.testing.assert_allclose(ds["u2"].values[mid, faces], sol.opening(ds["x"].values[faces] / a) * a,
                                   rtol=1e-10, atol=1e-15 * a)


def test_the_field_of_a_step_of_several_cracks_is_their_solution_in_the_scenes_units(tmp_path):
    """``propagate field`` of a history of two cracks (runs/pair_coalescence_lefm.toml, nm): the
    stored tips of the step solved again, its sigma22 at the grid points against the static solution
    of the same cracks at the same load (issue 27); and a periodic row's, against the row's own solve."""
    import xarray as xr

    from propagate.physics.collinear_tips import cracks_of
    from quasistatic.collinear import solve_collinear
    hist = simulate(load_scene(str(ROOT / "runs" / "pair_coalescence_lefm.toml")), out=str(tmp_path / "p.h5"))
    step = int(hist.first_event("initiation").step) + 3
    p = cli("field", str(tmp_path / "p.h5"), "--step", str(step), "--netcdf", str(tmp_path / "f.nc"), "--points", "60")
    assert p.returncode == 0, p.stderr
    s = hist.steps
    pos = s["tip_position"][step]
    ends = [(pos[lo], pos[hi]) for lo, hi in cracks_of(s["tip_active"][step])]
    sol = solve_collinear("lefm", centres=[0.5 * (lo + hi) for lo, hi in ends],
                          half_lengths=[0.5 * (hi - lo) for lo, hi in ends], nu=0.33, sigma=float(s["load"][step]))
    with xr.open_dataset(tmp_path / "f.nc") as ds:
        assert ds["sigma22"].dims == ("y", "x") and ds["x"].attrs["units"] == "nm"
        ix, iy = [5, 25, 45], [70, 90, 110]
        x, y = ds["x"].values[ix], ds["y"].values[iy]
        want = sol.field(x, y, estimate=False).sigma[..., 1, 1]
        np.testing.assert_allclose(ds["sigma22"].values[iy, ix], want, rtol=1e-9)
    # a periodic row (runs/row_strip.toml, constant tension, W = 4 nm): the row's field (Q12)
    row = simulate(load_scene(str(ROOT / "runs" / "row_strip.toml")).replace({"load.steps": 3}),
                   out=str(tmp_path / "r.h5"))
    p = cli("field", str(tmp_path / "r.h5"), "--step", "1", "--netcdf", str(tmp_path / "r.nc"), "--points", "60")
    assert p.returncode == 0, p.stderr
    load = float(row.steps["load"][1])
    cell = solve_collinear("constant", centres=[0.0], half_lengths=[1.0], period=4.0, nu=0.33, sigma=load,
                           gamma0=0.1, tol=1e-8)
    with xr.open_dataset(tmp_path / "r.nc") as ds:
        ix, iy = [3, 30, 55], [65, 90, 115]
        x, y = ds["x"].values[ix], ds["y"].values[iy]
        want = cell.field(x, y, estimate=False).sigma[..., 1, 1]
        np.testing.assert_allclose(ds["sigma22"].values[iy, ix], want, rtol=1e-7)


def test_the_field_of_a_wedge_loaded_lefm_step_is_the_closed_form_ahead_and_on_the_faces(tmp_path):
    """runs/wedge_lefm.toml: ``propagate field`` of a step under wedge forces fixed in the body
    (docs/planefield.md (F16)-(F18)): ``sigma22`` ahead of the tip is (L12) at the step's half-length
    and force, and ``u2`` on the faces the opening (L7), dimensional."""
    import xarray as xr

    scene = load_scene(str(ROOT / "runs" / "wedge_lefm.toml"))
    hist = simulate(scene, out=str(tmp_path / "w.h5"))
    step = int(hist.first_event("arrest").step) - 3
    p = cli("field", str(tmp_path / "w.h5"), "--step", str(step), "--netcdf", str(tmp_path / "f.nc"), "--points", "60")
    assert p.returncode == 0, p.stderr
    a, force = float(hist.steps["half_length"][step]), float(hist.steps["load"][step])
    unit, scale = scene.face_load.scaled(a)
    with xr.open_dataset(tmp_path / "f.nc", engine="h5netcdf") as ds:
        mid = ds.y.size // 2
        x = ds.x.values
        ahead = x > 1.001 * a
        want = scale * force * unit.stress_ahead(1.0, x[ahead] / a)
        np.testing.assert_allclose(ds.sigma22.values[mid, ahead], want, rtol=1e-10)
        faces = np.abs(x) < 0.999 * a
        opening = scale * force / scene.E * unit.opening(1.0, x[faces] / a, scene.nu) * a
        np.testing.assert_allclose(ds.u2.values[mid, faces], opening, rtol=1e-9, atol=1e-15 * a)
