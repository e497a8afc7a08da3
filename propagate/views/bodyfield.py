"""The field of a stored step on a grid around the crack, for ParaView (VTK) and xarray (NetCDF):
``propagate field`` (issue 28; docs/planefield.md).

A history stores the half-length and the load of every step, not the field.  The static problem at
that configuration is solved again (:func:`step_solution`, the scene's model, method and ``tol``),
and :meth:`quasistatic.Solution.field` evaluates it on a grid refined toward the tips and the
crack line (:func:`grid_axes`).  Everything written is dimensional, in the scene's units: lengths
``x a``, displacements ``u a``, stresses ``sigma E``.  The upper half is evaluated and the lower
half is its mirror image (mode I: ``u1``, ``sigma11``, ``sigma22`` even in ``y``; ``u2``,
``sigma12`` odd); on ``y = 0`` behind the tips the upper face's values.  A dynamic step gets the
static field at its half-length and load (the bulk's inertia is not in the field).
"""

from __future__ import annotations

import numpy as np

#: the largest grid (points per side): beyond, the evaluation's arrays pass a few GB
MAX_POINTS = 1500
#: how close to the tips and the line the grid is refined (scaled by a)
NEAREST = 1e-3


class FieldError(ValueError):
    """A step or a scene whose field is not available, or a grid outside the limits; names the flag."""


def check_single_load(scene) -> None:
    """Refuse (:class:`FieldError`) the field of a load made of parts (``[[load.parts]]``): a step's
    stored load is its lead part's factor, and a held residual part is known on the crack's line
    only (docs/loads.md (L17)), so the field of the lead part alone would be another problem's."""
    if scene.load_parts is not None:
        raise FieldError("the field of a load made of parts (load.parts) is not built: the stored load is the "
                         "lead part's factor, and a residual part's stress off the crack's line is not given")


def step_solution(scene, a: float, load: float):
    """The static solution (scaled) at half-length ``a`` under the load factor ``load``: what
    :class:`~propagate.physics.tipstates.StaticTips` solves, at the actual load."""
    from quasistatic import solve
    check_single_load(scene)
    fl = scene.face_load
    remote = fl is None or fl.kind == "remote"
    if scene.layout is not None:
        raise FieldError("this takes one crack's solution at a half-length; the field of several cracks "
                         "or of a periodic row is evaluate_cracks (propagate field)")
    if scene.model in ("curvature", "steigmann-ogden"):
        return _shear_face_solution(scene, a, load)
    if scene.model == "lefm":
        if not remote:
            from quasistatic.loadfield import FaceLoadedGriffith
            unit, scale = fl.scaled(a)
            return FaceLoadedGriffith(nu=scene.nu, load=unit, factor=scale * load / scene.E)
        return solve("lefm", nu=scene.nu, sigma=load / scene.E)
    gamma0 = scene.gamma0 / (scene.E * a)
    kw = {"nu": scene.nu, "gamma0": gamma0, "tol": scene.tol, "terms": scene.terms}
    if remote:
        return solve("constant", sigma=load / scene.E, method="hp", **kw)
    unit, scale = fl.scaled(a)
    return solve("constant", sigma=scale * load / scene.E, load=unit, **kw)


def _shear_face_solution(scene, a: float, load: float):
    """The curvature or Steigmann-Ogden solution at ``a`` under the far field ``load`` (these
    models take no face load), with the scene's body force if it has one: the scene's method, ``tol``
    and resolution, as :class:`~propagate.physics.tipstates.StaticTips` solves them."""
    from quasistatic import solve
    from quasistatic.solve import solve_steigmann_ogden
    E, sigma = scene.E, load / scene.E
    if scene.model == "steigmann-ogden":
        return solve_steigmann_ogden(nu=scene.nu, sigma=sigma, gamma0=scene.gamma0 / (E * a),
                                     stretching=scene.stretching / (E * a), bending=scene.bending / (E * a**3),
                                     terms=scene.terms, tol=scene.tol)
    kw = {}
    if scene.body_force is not None:
        from quasistatic.models.bodyforce import from_potential
        kw["body_force"] = from_potential(scene.body_force, scene.nu, E, a)
    return solve("curvature", nu=scene.nu, sigma=sigma, gamma0=scene.gamma0 / (E * a),
                 gamma1=scene.gamma1 / (E * a * a), formulation=scene.formulation, method=scene.method,
                 tol=scene.tol, terms=scene.terms, nodes=scene.nodes, **kw)


def grid_axes(extent: float, points: int) -> tuple[np.ndarray, np.ndarray]:
    """Scaled axes: ``x`` on ``[-extent, extent]`` with nodes graded geometrically toward both tips
    (down to :data:`NEAREST`), ``y`` on ``[0, extent]`` graded toward the line; about ``points``
    each, sorted, no node exactly at a tip."""
    grade = np.geomspace(NEAREST, extent - 1.0, max(points // 4, 2))
    base = np.linspace(-extent, extent, max(points - 4 * grade.size, 2))
    x = np.unique(np.concatenate([base, 1.0 + grade, 1.0 - np.clip(grade, None, 1.0 - NEAREST),
                                  -1.0 - grade, -1.0 + np.clip(grade, None, 1.0 - NEAREST)]))
    x = x[np.abs(np.abs(x) - 1.0) > 0.5 * NEAREST]
    y = np.concatenate([[0.0], np.geomspace(NEAREST, extent, points - 1)])
    return x, y


def _check_grid(extent: float, points: int) -> None:
    if not 1.0 < extent <= 1e3:
        raise FieldError(f"--extent {extent:g}: must be above 1 (the grid reaches beyond the tips) and at most 1000")
    if not 10 <= points <= MAX_POINTS:
        raise FieldError(f"--points {points}: must be in 10..{MAX_POINTS} per side (larger grids need more memory "
                         "than the evaluation should take)")


def _full_grid(upper: dict, xs: np.ndarray, ys: np.ndarray, length: float) -> dict:
    """The upper half's dimensional values mirrored to the whole grid (``u2``, ``sigma12`` odd in y)."""
    odd = {"u2", "sigma12"}
    out = {}
    for name, v in upper.items():
        lower = (-v[:0:-1] if name in odd else v[:0:-1])
        out[name] = np.concatenate([lower, v], axis=0)
    out["x"], out["y"] = xs * length, np.concatenate([-ys[:0:-1], ys]) * length
    return out


def _dimensional(f, scene, length: float) -> dict:
    E = scene.E
    return {"u1": f.u[..., 0] * length, "u2": f.u[..., 1] * length, "sigma11": f.sigma[..., 0, 0] * E,
            "sigma22": f.sigma[..., 1, 1] * E, "sigma12": f.sigma[..., 0, 1] * E,
            "sigma33": scene.nu * (f.sigma[..., 0, 0] + f.sigma[..., 1, 1]) * E, "von_mises": f.von_mises * E,
            "hydrostatic": f.hydrostatic * E, "sigma_error": f.sigma_error * E, "u_error": f.u_error * length}


def row_period(scene, length: float) -> float | None:
    """A periodic row's period over ``length`` (the solve's unit), or None for cracks in the plane."""
    period = scene.layout.period
    return None if period is None else period / length


def check_cracks_field(scene) -> None:
    """Refuse (:class:`FieldError`) the field of several cracks where it is not built: under a load
    made of parts (:func:`check_single_load`).  Every face load is built, on cracks in the plane and
    on rows (docs/collinear_loads.md (Q25))."""
    check_single_load(scene)


def cracks_solution(scene, ends: list, load: float, length: float):
    """The static solution of the cracks ``ends = [(left, right), ...]`` (scene units) under the
    scene's load at factor ``load``, lengths over ``length``: the far field ``load/E``, or the face
    load fixed at the initial centres times ``load/E`` (:mod:`quasistatic.models.line_loads`)."""
    from quasistatic.collinear import solve_collinear
    from quasistatic.models.line_loads import from_pattern
    check_cracks_field(scene)
    fl, L = scene.face_load, length
    face = None if fl is None or fl.kind == "remote" else from_pattern(fl, scene.layout.centres, L).scaled(load / scene.E)
    return solve_collinear(scene.model, centres=[0.5 * (lo + hi) / L for lo, hi in ends],
                           half_lengths=[0.5 * (hi - lo) / L for lo, hi in ends], nu=scene.nu,
                           sigma=load / scene.E if face is None else 0.0, load=face,
                           gamma0=scene.gamma0 / (scene.E * L), tol=scene.tol if scene.terms is None else None,
                           resolution=scene.terms, period=row_period(scene, L))


def evaluate_cracks(scene, ends: list, load: float, extent: float, points: int) -> dict:
    """The field of several cracks ``ends = [(left, right), ...]`` (scene units) under ``load``, as
    :func:`evaluate`: ``x`` from ``extent - 1`` largest half-lengths before the first tip to as many
    after the last, graded toward every tip, ``y`` up to ``extent`` of them, graded toward the line
    (:meth:`quasistatic.collinear_solution.CollinearSolution.field`)."""
    check_cracks_field(scene)
    _check_grid(extent, points)
    L = max(0.5 * (hi - lo) for lo, hi in ends)
    sol = cracks_solution(scene, ends, load, L)
    first, last = ends[0][0] / L, ends[-1][1] / L
    grade = np.geomspace(NEAREST, extent - 1.0, max(points // (4 * len(ends)), 2))
    base = np.linspace(first - (extent - 1.0), last + (extent - 1.0), max(points - 4 * grade.size * len(ends), 2))
    tips = [t / L for pair in ends for t in pair]
    if sol.cracks.period is not None:                  # a row's images in the window are graded too
        w = sol.cracks.period
        tips = [t + n * w for t in tips for n in range(-int(extent) - 2, int(extent) + 3)
                if base[0] <= t + n * w <= base[-1]]
    xs = np.unique(np.concatenate([base, *[t + sign * grade for t in tips for sign in (-1.0, 1.0)]]))
    xs = xs[(xs >= base[0]) & (xs <= base[-1])]
    xs = xs[np.min(np.abs(xs[:, None] - np.array(tips)[None, :]), axis=1) > 0.5 * NEAREST]
    ys = np.concatenate([[0.0], np.geomspace(NEAREST, extent, points - 1)])
    gx, gy = np.meshgrid(xs, ys)
    out = _full_grid(_dimensional(sol.field(gx, gy), scene, L), xs, ys, L)
    out["solution"] = sol
    return out


def evaluate_step(scene, steps: dict, row: int, extent: float, points: int) -> dict:
    """The field of stored step ``row`` of a history's ``steps``: one crack at its half-length
    (:func:`evaluate`), or several cracks and a row at their stored tips (:func:`evaluate_cracks`)."""
    load = float(steps["load"][row])
    if scene.layout is None:
        return evaluate(scene, float(steps["half_length"][row]), load, extent, points)
    from ..physics.collinear_tips import cracks_of
    pos = np.asarray(steps["tip_position"][row], float)
    ends = [(float(pos[lo]), float(pos[hi])) for lo, hi in cracks_of(steps["tip_active"][row])]
    return evaluate_cracks(scene, ends, load, extent, points)


def evaluate(scene, a: float, load: float, extent: float, points: int) -> dict:
    """The dimensional field of one configuration on the full grid: ``x``, ``y`` (1-D axes,
    ``y`` from ``-extent a`` to ``extent a`` with the line once, the upper face's limit there) and
    ``(y, x)`` arrays ``u1``, ``u2``, ``sigma11``, ``sigma22``, ``sigma12``, ``sigma33``, ``von_mises``,
    ``hydrostatic``, ``sigma_error``, ``u_error``; and ``solution``."""
    _check_grid(extent, points)
    sol = step_solution(scene, a, load)
    xs, ys = grid_axes(extent, points)
    gx, gy = np.meshgrid(xs, ys)
    out = _full_grid(_dimensional(sol.field(gx, gy), scene, a), xs, ys, a)
    out["solution"] = sol
    return out


UNITS = {"u1": "length", "u2": "length", "sigma11": "stress", "sigma22": "stress", "sigma12": "stress",
         "sigma33": "stress", "von_mises": "stress", "hydrostatic": "stress", "sigma_error": "stress", "u_error": "length"}
LONG_NAMES = {"u1": "u1", "u2": "u2", "sigma11": "sigma11", "sigma22": "sigma22", "sigma12": "sigma12",
              "sigma33": "sigma33", "von_mises": "von Mises stress", "hydrostatic": "hydrostatic stress",
              "sigma_error": "stress error estimate", "u_error": "displacement error estimate"}
COMMENTS = {"sigma33": "plane strain: sigma33 = nu (sigma11 + sigma22)",
            "von_mises": "with sigma33 = nu (sigma11 + sigma22) (plane strain)",
            "hydrostatic": "(sigma11 + sigma22 + sigma33) / 3",
            "sigma_error": "largest component; the difference from the next coarser degree",
            "u_error": "largest component; the difference from the next coarser degree"}


def to_xarray(values: dict, units: dict, attrs: dict):
    """An ``xarray.Dataset`` with dimensions ``y``, ``x``, units and long names."""
    import xarray as xr
    data = {k: (("y", "x"), values[k], {"units": units[UNITS[k]], "long_name": LONG_NAMES[k],
                                        **({"comment": COMMENTS[k]} if k in COMMENTS else {})}) for k in UNITS}
    coords = {"x": ("x", values["x"], {"units": units["length"], "long_name": "X1",
                                       "comment": "reference configuration"}),
              "y": ("y", values["y"], {"units": units["length"], "long_name": "X2",
                                       "comment": "reference configuration; y = 0 behind the tips holds the upper face"})}
    return xr.Dataset(data, coords=coords, attrs=dict(attrs, Conventions="CF-1.8"))


def vtk_mesh(values: dict):
    """A ``meshio.Mesh`` of quads in two blocks, the halves above and below the line (the faces
    part where the crack opens), with point data ``u`` (3 components, ``u3 = 0``), ``sigma`` (the
    3 x 3 tensor of plane strain), von Mises, hydrostatic stress and the error estimates."""
    import meshio
    x, y = values["x"], values["y"]
    ny, nx = y.size, x.size
    middle = ny // 2                                       # the row y = 0
    blocks = [slice(0, middle + 1), slice(middle, ny)]      # lower half with the line, upper half with it
    points, cells, data = [], [], {k: [] for k in ("u", "sigma", "von_mises", "hydrostatic", "sigma_error", "u_error")}
    offset = 0
    for rows in blocks:
        gx, gy = np.meshgrid(x, y[rows])
        m = gx.shape[0]
        points.append(np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=-1))
        idx = offset + np.arange(m * nx).reshape(m, nx)
        cells.append(np.stack([idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]], axis=-1).reshape(-1, 4))
        pick = {k: values[k][rows].ravel() for k in UNITS}
        if rows.start == 0:                                 # the lower block's line row: the lower face
            line = (m - 1) * nx + np.arange(nx)
            for k in ("u2", "sigma12"):
                pick[k] = pick[k].copy()
                pick[k][line] = -values[k][middle]
        zeros = np.zeros(pick["u1"].size)
        data["u"].append(np.stack([pick["u1"], pick["u2"], zeros], axis=-1))
        data["sigma"].append(np.stack([pick["sigma11"], pick["sigma12"], zeros, pick["sigma12"], pick["sigma22"],
                                       zeros, zeros, zeros, pick["sigma33"]], axis=-1))
        for k in ("von_mises", "hydrostatic", "sigma_error", "u_error"):
            data[k].append(pick[k])
        offset += gx.size
    return meshio.Mesh(np.concatenate(points), [("quad", np.concatenate(cells))],
                       point_data={k: np.concatenate(v) for k, v in data.items()})
