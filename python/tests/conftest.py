"""Shared fixtures. The tests import the package from this tree (python/)
unless EVOREG_TEST_INSTALLED=1, which tests the installed one instead; the
library is found as evoreg finds it (make python-test sets EVOREG_LIBRARY
to the tree's build/host/libevoreg.so). The tests that hold the package to
the tool run the tool at EVOREG_TOOL (make python-test sets it), else the
tree's build/host/evoreg, and are skipped where there is none."""

import os
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE_ROOT = os.path.dirname(HERE)
REPO = os.path.dirname(PACKAGE_ROOT)
if os.environ.get("EVOREG_TEST_INSTALLED") != "1":
    sys.path.insert(0, PACKAGE_ROOT)
sys.path.insert(0, HERE)

import pngfile  # noqa: E402

ASTRONAUT = os.path.join(REPO, "tests", "data", "astronaut.png")
HEADER = os.path.join(REPO, "include", "evoreg.h")
HOSTILE = os.path.join(REPO, "tests", "data", "hostile")
TOOL = os.environ.get("EVOREG_TOOL") or os.path.join(REPO, "build", "host", "evoreg")

# The crop of the astronaut that the tests register: 170 x 138 at (80, 60),
# halved to an 85 x 69 template, so the truth is (80, 60, 2.0) with footprint
# (170, 138) (the paper case's sizes).
TRUTH = (80, 60, 2.0)
CROP = (slice(60, 60 + 138), slice(80, 80 + 170))


@pytest.fixture(scope="session")
def astronaut():
    if not os.path.exists(ASTRONAUT):
        pytest.skip(f"{ASTRONAUT} not found (tests run from the repository)")
    image = pngfile.read_gray8(ASTRONAUT)
    image.flags.writeable = False
    return image


@pytest.fixture(scope="session")
def tool():
    """run(*args) -> (exit status, stdout) of the tool `evoreg`."""
    if not os.access(TOOL, os.X_OK):
        pytest.skip(f"the tool {TOOL} is not built (make tools, or set EVOREG_TOOL)")

    def run(*args):
        done = subprocess.run([TOOL, *map(str, args)], capture_output=True, text=True,
                              timeout=120)
        assert done.returncode in (0, 1), done.stderr
        return done.returncode, done.stdout
    return run


@pytest.fixture(scope="session")
def template(astronaut):
    import evoreg
    t = evoreg.resample(astronaut[CROP], 85, 69)
    t.flags.writeable = False
    return t


def colour_of(gray, seed=5):
    """An RGB image whose channels differ but follow the gray's structure."""
    rng = np.random.default_rng(seed)
    g = gray.astype(np.int32)
    r = np.clip(g + rng.integers(-20, 21, g.shape), 0, 255)
    b = np.clip(255 - g + rng.integers(-20, 21, g.shape), 0, 255)
    return np.dstack([r, g, b]).astype(np.uint8)


@pytest.fixture(scope="session")
def colour_case(astronaut):
    """(RGB scene, RGB template): the astronaut coloured, the crop halved
    channel by channel; the truth is TRUTH. Read-only."""
    import evoreg
    scene = colour_of(astronaut)
    crop = scene[CROP]
    tmpl = np.dstack([evoreg.resample(np.ascontiguousarray(crop[..., k]), 85, 69)
                      for k in range(3)])
    scene.flags.writeable = tmpl.flags.writeable = False
    return scene, tmpl


def hidden_band(tmpl):
    """The template with its last 25 columns painted black and an alpha
    that leaves them out."""
    rgba = np.dstack([tmpl, np.full(tmpl.shape[:2], 255, dtype=np.uint8)])
    rgba[:, 60:, :3] = 0
    rgba[:, 60:, 3] = 0
    return rgba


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
