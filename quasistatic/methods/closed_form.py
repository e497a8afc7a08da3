"""LEFM's exact solution as a method: no unknowns, no error (:class:`~quasistatic.models.lefm.LefmClosedForm`)."""

from __future__ import annotations

from ..models.lefm import LefmClosedForm, LefmPressureSeries


def discretise(params, sign: float, resolution: int) -> tuple[LefmClosedForm, None]:
    """The interface of :class:`quasistatic.methods.Method`: the closed form (6.2), no system."""
    return LefmClosedForm(params.sigma, params.zeta1), None


def tangent(rep: LefmClosedForm, system, params, sign: float) -> LefmClosedForm:
    """Not needed: the LEFM energy quantities are closed form (Irwin, (6.4))."""
    raise NotImplementedError("the LEFM energy quantities are closed form")


def under_pressure(params, sign: float, resolution: int, pressure):
    """The optional interface of :class:`quasistatic.methods.Method`: LEFM under an even face pressure
    ``p(x)`` in place of the far field, as a series of ``resolution`` terms
    (:class:`~quasistatic.models.lefm.LefmPressureSeries`)."""
    return LefmPressureSeries(resolution, params.zeta1, pressure)
