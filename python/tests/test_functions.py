import os
import re

import numpy as np
import pytest

import evoreg
from conftest import CROP, HEADER, TRUTH


def test_footprint_known_values():
    assert evoreg.footprint(170, 138, 0.5) == (85, 69)
    assert evoreg.footprint(85, 69, 2.0) == (170, 138)
    assert evoreg.footprint(3, 3, 0.5) == (2, 2)        # halves round up
    assert evoreg.footprint(10, 10, 0.01) == (1, 1)     # at least 1


def test_resample_of_a_constant_image_is_constant():
    image = np.full((7, 9), 37, dtype=np.uint8)
    for w, h in [(1, 1), (3, 20), (9, 7), (50, 41)]:
        out = evoreg.resample(image, w, h)
        assert out.shape == (h, w) and out.dtype == np.uint8 and out.flags.c_contiguous
        assert (out == 37).all()


def test_resample_to_the_same_size_is_the_identity(astronaut):
    out = evoreg.resample(astronaut, astronaut.shape[1], astronaut.shape[0])
    assert np.array_equal(out, astronaut) and not np.shares_memory(out, astronaut)


def test_resample_halves_by_2x2_means_at_pixel_centres():
    image = np.array([[0, 100, 10, 30], [200, 100, 50, 70]], dtype=np.uint8)
    # Half size: each destination centre falls between four source pixels.
    assert evoreg.resample(image, 2, 1).tolist() == [[100, 40]]


def test_evaluate_known_values():
    scene = np.full((50, 60), 100, dtype=np.uint8)
    tmpl = np.full((10, 10), 110, dtype=np.uint8)
    # The paper's objective: the mean SSD.
    inside = evoreg.evaluate(scene, tmpl, (5, 5, 1.0), objective="ssd")
    assert inside == evoreg.Evaluation(100.0, (10, 10), 100, 0)
    # 3 columns off the left edge: mean SSD over the 70 inside + 1000 per outside pixel.
    off = evoreg.evaluate(scene, tmpl, (-3, 0, 1.0), objective="ssd")
    assert off == evoreg.Evaluation(100.0 + 1000 * 30, (10, 10), 70, 30)
    assert evoreg.evaluate(scene, tmpl, (-3, 0, 1.0), penalty=2.0, objective="ssd").error == 100.0 + 2 * 30
    assert evoreg.evaluate(scene, scene[:10, :10], (20, 20, 1.0), objective="ssd").error == 0
    # The default, ZNCC: both flat, no correlation (r = 0), and the flat
    # template's variance 0: 2 v_T (1 - r) = 0; the penalty as SSD's.
    assert evoreg.evaluate(scene, tmpl, (5, 5, 1.0)).error == 0
    assert evoreg.evaluate(scene, tmpl, (-3, 0, 1.0)).error == 1000 * 30


def test_evaluate_agrees_with_register(astronaut, template):
    r = evoreg.register(astronaut, template)
    e = evoreg.evaluate(astronaut, template, r.pose)
    assert e.error == r.error and e.footprint == r.footprint
    assert e.n_in == 170 * 138 and e.n_out == 0
    assert evoreg.evaluate(astronaut, astronaut[CROP], (80, 60, 1.0)).error == 0


def test_distance():
    assert evoreg.distance(10, 10, (0, 0, 1.0), (3, 4, 1.0)) == 5.0
    assert evoreg.distance(85, 69, TRUTH, TRUTH) == 0


def test_version_matches_the_header():
    assert re.fullmatch(r"\d+\.\d+\.\d+", evoreg.version())
    assert evoreg.__version__ == evoreg.version()
    if not os.path.exists(HEADER):
        pytest.skip("no header")
    text = open(HEADER).read()
    parts = [re.search(rf"#define EVOREG_VERSION_{p} (\d+)", text).group(1)
             for p in ("MAJOR", "MINOR", "PATCH")]
    assert evoreg.version() == ".".join(parts)
