"""Numerics that know no model: dense systems and their condition numbers
(:mod:`~quasistatic.numerics.linalg`, compiled kernels in :mod:`~quasistatic.numerics.lukernels`),
BLAS threads (:mod:`~quasistatic.numerics.blas`), Legendre functions of the second kind
(:mod:`~quasistatic.numerics.legendre`) and the on-disk cache of parameter-free parts
(:mod:`~quasistatic.numerics.partscache`).

Importing this package imports nothing: :mod:`~quasistatic.numerics.blas` must stay importable
before numpy.
"""
