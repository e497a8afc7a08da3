"""The physics of growth: propagation criteria (5.24)-(5.25), (6.5), Griffith
(:mod:`~propagate.physics.criteria`), the tip's equation of motion
(:mod:`~propagate.physics.kinetics`), elastic wave speeds (:mod:`~propagate.physics.waves`) and the
static tip states along a growth path, with their interpolants in ``a``
(:mod:`~propagate.physics.tipstates`)."""
