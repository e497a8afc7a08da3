"""Several cracks on one line, or a periodic row: the static solve (issue 27, docs/collinear.md).

>>> from quasistatic.collinear import solve_collinear
>>> sol = solve_collinear("constant", centres=[-1.5, 1.5], half_lengths=[1, 1], nu=0.3,
...                       sigma=0.01, gamma0=0.05)
>>> [(t.side, t.energy_release_rate) for t in sol.tips]          # doctest: +SKIP

The resolution climbs until every tip's ``G`` meets ``tol`` (relative), by the estimates of
:mod:`quasistatic.numerics.estimates`: LEFM doubles the Chebyshev terms per crack
(:mod:`quasistatic.methods.collinear_lefm`), constant tension steps the hp degree by 4
(:mod:`quasistatic.methods.collinear_hp`).
"""

from __future__ import annotations

import math
import time

from .collinear_solution import CollinearSolution, constant_tip_values, lefm_tip_values, tip_key
from .methods import collinear_hp, collinear_hpload, collinear_lefm, hp
from .models.cracks import Collinear, collinear
from .models.line_loads import LineLoad
from .models.parameters import check_scaled
from .numerics.estimates import TAIL, Ladder, Problem, at_fixed, refine

MODELS = ("lefm", "constant")
DEFAULT_TOL = 1e-8
#: the ladders: LEFM's terms per crack double (exponential convergence, whose rate falls like
#: sqrt(gap) as two tips approach), the hp degree steps by 4 as for one crack
LEFM_LADDER = Ladder(first=16, cap=2048, minimum=4)
HP_LADDER = Ladder(first=8, cap=40, minimum=4, step=4)
#: a condition number this many times the healthy one (LEFM: ~ terms; hp: as for one crack) is
#: reported as near-singular
NEAR_SINGULAR_FACTOR = 1e6


def solve_collinear(model: str, *, centres=None, half_lengths=None, cracks: Collinear | None = None,
                    period: float | None = None, nu: float, sigma: float, gamma0: float = 0.0,
                    pressures=None, load: LineLoad | None = None, tol: float | None = None,
                    resolution: int | None = None) -> CollinearSolution:
    """Solve the static problem of several cracks on one line.

    Parameters
    ----------
    model : {"lefm", "constant"}
        No surface; constant surface tension (3.41) on every face.
    centres, half_lengths : sequences of float
        The cracks ``|x - c_k| <= a_k``, scaled by one reference length ``L``; or ``cracks``, a
        checked :class:`~quasistatic.models.cracks.Collinear`.
    period : float, optional
        A periodic row: the cracks repeat with period ``W``, larger than the span of the given cracks.
    nu, sigma : float
        Poisson's ratio; the far-field tension over ``E``.
    gamma0 : float
        The surface tension over ``E L`` (``constant`` only).
    pressures : sequence of float, optional
        A uniform pressure over ``E`` on each crack's faces in place of the far field (for
        reciprocity and superposition); by default ``sigma`` on every crack.
    load : LineLoad, optional
        A face load in body coordinates (:mod:`quasistatic.models.line_loads`) in place of the far
        field and of ``pressures`` (``sigma`` must then be 0), not for a row: LEFM by each crack's
        isolated closed form plus a Chebyshev correction (docs/collinear_loads.md, (Q17)), constant
        tension by hp on meshes graded to the load's breakpoints (Q20).
    tol : float, optional
        Relative tolerance on every tip's ``G`` (default ``1e-8``); or ``resolution``, the terms per
        crack (LEFM) or the degree (constant), with the estimate from two coarser ones.

    Returns
    -------
    CollinearSolution
    """
    start = time.perf_counter()
    if model not in MODELS:
        raise ValueError(f"model must be one of {', '.join(MODELS)} for several cracks; got {model!r}")
    nu, sigma, surface = check_scaled(nu, sigma, gamma0=gamma0)
    gamma0 = surface["gamma0"]
    if model == "lefm" and gamma0:
        raise ValueError("model 'lefm' has no surface properties: gamma0 must be 0")
    if model == "constant" and gamma0 <= 0.0:
        raise ValueError("model 'constant' needs gamma0 > 0 (gamma0 = 0 is model 'lefm')")
    if cracks is None:
        if centres is None or half_lengths is None:
            raise ValueError("give centres and half_lengths, or cracks")
        cracks = collinear(centres, half_lengths, period, names=("centre", "half_length"))
    if load is not None and (pressures is not None or sigma):
        raise ValueError("give a face load, or pressures, or the far field sigma: not two of them")
    far = pressures is None and load is None
    pressures = tuple(float(p) for p in (pressures if pressures is not None else [sigma] * cracks.count))
    if len(pressures) != cracks.count:
        raise ValueError(f"pressures: one per crack ({cracks.count}), got {len(pressures)}")
    zeta1 = 1.0 / (2.0 * (1.0 - nu * nu))
    if load is not None and model == "lefm":
        discretise = lambda r: collinear_lefm.solve_loaded(cracks, r, zeta1, load, nu)
        values = lambda rep, system: lefm_tip_values(rep, nu)
        ladder, order, rounding, method = LEFM_LADDER, 0, None, "chebyshev"
    elif load is not None:
        discretise = lambda r: collinear_hpload.solve(cracks, r, gamma0, zeta1, load)
        values = lambda rep, system: constant_tip_values(rep, gamma0)
        ladder, order, rounding, method = HP_LADDER, TAIL, hp.estimate_floor, "hp"
    elif model == "lefm":
        discretise = lambda r: collinear_lefm.solve(cracks, r, zeta1, pressures)
        values = lambda rep, system: lefm_tip_values(rep, nu)
        ladder, order, rounding, method = LEFM_LADDER, 0, None, "chebyshev"
    else:
        discretise = lambda r: collinear_hp.solve(cracks, r, gamma0, zeta1, pressures)
        values = lambda rep, system: constant_tip_values(rep, gamma0)
        ladder, order, rounding, method = HP_LADDER, TAIL, hp.estimate_floor, "hp"
    keys = [tip_key("G", k, s) for k, s, _ in cracks.tips()]
    problem = Problem(discretise, values, lambda rep: values(rep, None)[keys[0]], keys[0])
    notes = []
    if resolution is None:
        tol = DEFAULT_TOL if tol is None else tol
        if not 0.0 < tol < 1.0:
            raise ValueError(f"tol must be in (0, 1), got {tol!r}")
    if model == "constant" and tol is not None:
        # where the single crack's measured convergence puts tol (docs/hp.md): the same elements
        ladder = Ladder(min(ladder.cap, hp.start_degree(tol)), ladder.cap, ladder.minimum, ladder.step)
    if resolution is not None:
        if not isinstance(resolution, int) or not ladder.minimum <= resolution <= ladder.cap:
            raise ValueError(f"resolution must be an integer in [{ladder.minimum}, {ladder.cap}], got {resolution!r}")
        adapted = at_fixed(problem, ladder, resolution, order, rounding)
    else:
        adapted = refine(problem, ladder, tol, order, also=tuple(keys[1:]), rounding=rounding)
        notes += adapted.notes
    est = {k: adapted.estimates[k] for k in adapted.values}
    cond = adapted.system.condition_number
    healthy = adapted.rep.resolution * (1.0 if model == "lefm" else 1e4)
    if cond > NEAR_SINGULAR_FACTOR * healthy:
        notes.append(f"operator near-singular: condition number {cond:.2e} at resolution "
                     f"{adapted.rep.resolution}; tip quantities are not reliable")
    bad = [k for k, v in adapted.values.items() if math.isnan(v)]
    if bad:
        notes.append(f"NaN in {', '.join(bad)} (condition number {cond:.2e}): not a solution")
    resolver = (lambda r: discretise(max(r, ladder.minimum))[0])
    sol = CollinearSolution(model, method, nu, gamma0, cracks, pressures, adapted.rep, cond,
                            adapted.values, est, notes,
                            [(f"method {method} ({'Chebyshev terms per crack' if model == 'lefm' else 'hp degree'} "
                             f"{adapted.rep.resolution})")], far_field=sigma if far else 0.0, resolver=resolver,
                            face_load=load)
    why = sol.interpenetration()
    if why:
        sol.notes.append(why)
    sol.elapsed_s = time.perf_counter() - start
    return sol
