import numpy as np
import pytest

NU = 0.33  # Poisson's ratio of Tables 3.1 and 3.2


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
