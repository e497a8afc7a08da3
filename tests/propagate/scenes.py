"""Scene texts for the growth tests (small, fast)."""

CCTS = """
name = "t_ccts"
[material]
E = 1.0
nu = 0.33
[surface]
model = "curvature"
gamma0 = 0.1
gamma1 = 1.0
[crack]
a0 = 1.0
da = 0.01
[load]
start = 0.0
stop = 0.02
steps = 21
[criterion]
kind = "ccts"
sigma_crit = 0.003
rho_Gc = 0.09
gamma_s = 0.01
[stop]
max_half_length = 1.1
[numerics]
tol = 1e-8
[output]
profile_points = 21
"""

ENERGY = CCTS.replace('kind = "ccts"\nsigma_crit = 0.003\nrho_Gc = 0.09\ngamma_s = 0.01',
                      'kind = "energy"\nrho_Gc = 0.15\ngamma_s = 0.025').replace(
                      "stop = 0.02\nsteps = 21", "stop = 0.03\nsteps = 31")
ENERGY_FULL = ENERGY.replace('gamma_s = 0.025', 'gamma_s = 0.025\nlinearisation = "full"')
ENERGY_TEXT = ENERGY.replace('gamma_s = 0.025', 'gamma_s = 0.025\nbulk_flux = "omitted"')
ENERGY_FULL_TEXT = ENERGY_FULL.replace('linearisation = "full"', 'linearisation = "full"\nbulk_flux = "omitted"')

GRIFFITH = """
[material]
E = 2.0
nu = 0.25
[crack]
a0 = 1.0
da = 0.02
[load]
start = 0.0
stop = 0.2
steps = 41
[criterion]
kind = "griffith"
gamma_s = 0.01
[stop]
max_half_length = 1.2
"""

SINGULAR = """
[material]
E = 1.0
nu = 0.33
[surface]
model = "curvature"
formulation = "printed"
gamma0 = 1.0
gamma1 = 1.0
[crack]
a0 = 1.0
da = 0.01
[load]
values = [0.02]
[criterion]
kind = "ccts"
sigma_crit = 1e-9
[stop]
max_half_length = 1.6
on_inadmissible = "continue"
[numerics]
terms = 64
[output]
profile_points = 11
"""

#: a run that lasts, for the kill, interrupt and full-disk tests: solved at every half-length
#: (numerics.tip_states = "auto" would interpolate its 151 lengths, four times faster)
LONG = (CCTS.replace('name = "t_ccts"\n', "").replace("da = 0.01", "da = 0.004")
        .replace("steps = 21", "steps = 101").replace("max_half_length = 1.1", "max_half_length = 1.6")
        .replace("profile_points = 21", "profile_points = 41").replace("tol = 1e-8", 'tol = 1e-8\ntip_states = "direct"'))

#: a small solve sweep (24 points) for the sweep tests
SWEEP_SMALL = """
kind = "solve"
batch = 4
[base]
model = "curvature"
nu = 0.33
sigma = 0.02
tol = 1e-6
[vary]
gamma0 = { log = [0.01, 1.0, 4] }
gamma1 = { linear = [0.5, 2.0, 3] }
formulation = ["consistent", "printed"]
"""
