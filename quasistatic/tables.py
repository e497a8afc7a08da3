"""The dissertation's printed tables (nu = 0.33), the ground truth for its methods.

``TABLE_3_1[(gamma, sigma)] = u2,1(1, 0)`` of the constant-tension model (Section 3.3.4);
``TABLE_3_2[(gamma0, gamma1)] = (phi'(1) at sigma = 0.01, 0.02, 0.04)`` of the
curvature model by spline collocation with the printed shear sign (Section 3.4.1).
"""

TABLE_3_1 = {
    (0.05, 0.01): -0.0694, (0.05, 0.02): -0.1388, (0.05, 0.04): -0.2776,
    (0.1, 0.01): -0.0463, (0.1, 0.02): -0.0927, (0.1, 0.04): -0.1853,
    (0.2, 0.01): -0.0297, (0.2, 0.02): -0.0595, (0.2, 0.04): -0.1190,
}

TABLE_3_2 = {
    (0.05, 0.9): (0.0600, 0.1199, 0.2398), (0.05, 1.0): (0.0503, 0.1006, 0.2012),
    (0.05, 1.1): (0.0433, 0.0866, 0.1732), (0.1, 0.9): (0.0789, 0.1577, 0.3154),
    (0.1, 1.0): (0.0631, 0.1262, 0.2525), (0.1, 1.1): (0.0526, 0.1051, 0.2102),
    (0.2, 0.9): (0.2021, 0.4042, 0.8084), (0.2, 1.0): (0.1251, 0.2501, 0.5003),
    (0.2, 1.1): (0.0902, 0.1803, 0.3607),
}

TABLE_3_2_SIGMAS = (0.01, 0.02, 0.04)

#: the spline resolution N that reproduces Table 3.2 (found by the tests; the text does not say)
TABLE_3_2_NODES = 30
