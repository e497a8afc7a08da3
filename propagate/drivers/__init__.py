"""Drivers: the loops that grow a crack, which only ask tip states and solutions questions.

:mod:`~propagate.drivers.levels` (quasi-static: the load-level loop, Chapters V-VI),
:mod:`~propagate.drivers.dynamic` (the crack-tip equation of motion in time, Chapter V),
both stepping through :mod:`~propagate.drivers.stepping`, and :mod:`~propagate.drivers.run`,
which picks one of them for a scene and runs it to a history.
"""
