"""Shared fixtures. The tests import the package from this tree (python/)
unless EVOREG_TEST_INSTALLED=1, which tests the installed one instead; the
library is found as evoreg finds it (make python-test sets EVOREG_LIBRARY
to the tree's build/host/libevoreg.so)."""

import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE_ROOT = os.path.dirname(HERE)
REPO = os.path.dirname(PACKAGE_ROOT)
if os.environ.get("EVOREG_TEST_INSTALLED") != "1":
    sys.path.insert(0, PACKAGE_ROOT)
sys.path.insert(0, HERE)

import pngread  # noqa: E402

ASTRONAUT = os.path.join(REPO, "tests", "data", "astronaut.png")
HEADER = os.path.join(REPO, "include", "evoreg.h")

# The crop of the astronaut that the tests register: 170 x 138 at (80, 60),
# halved to an 85 x 69 template, so the truth is (80, 60, 2.0) with footprint
# (170, 138) (the paper case's sizes).
TRUTH = (80, 60, 2.0)
CROP = (slice(60, 60 + 138), slice(80, 80 + 170))


@pytest.fixture(scope="session")
def astronaut():
    if not os.path.exists(ASTRONAUT):
        pytest.skip(f"{ASTRONAUT} not found (tests run from the repository)")
    image = pngread.read_gray8(ASTRONAUT)
    image.flags.writeable = False
    return image


@pytest.fixture(scope="session")
def template(astronaut):
    import evoreg
    t = evoreg.resample(astronaut[CROP], 85, 69)
    t.flags.writeable = False
    return t


def smooth_scene(width, height, seed=0):
    """A smooth random scene: a sum of a few 2-D cosines, scaled to 0..255."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:height, 0:width].astype(np.float64)
    z = np.zeros((height, width))
    for _ in range(6):
        fx, fy = rng.uniform(0.01, 0.08, size=2)
        phase = rng.uniform(0, 2 * np.pi)
        z += rng.uniform(0.5, 1.0) * np.cos(fx * x + fy * y + phase)
    z = (z - z.min()) / (z.max() - z.min())
    return np.round(z * 255).astype(np.uint8)
