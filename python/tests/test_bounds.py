"""bounds=: by name, or in the tool's --bounds order X0,Y0,X1,Y1 through
evoreg.Bounds; four plain numbers are refused (they were (x_min, x_max,
y_min, y_max) in earlier versions). test_like_the_tool.py runs the tool's
--bounds."""

import collections

import numpy as np
import pytest

import evoreg
from conftest import TRUTH


def config_bounds(astronaut, template, bounds):
    s_img, _ = evoreg._image(astronaut, "scene")
    t_img, _ = evoreg._image(template, "template")
    cfg = evoreg._config(s_img, t_img, bounds=bounds)
    return cfg.x_min, cfg.y_min, cfg.x_max, cfg.y_max


OldOrder = collections.namedtuple("OldOrder", "x_min x_max y_min y_max")


def test_every_named_form_and_the_tools_order_say_the_same(astronaut, template):
    forms = [evoreg.Bounds(1, 2, 30, 40),                                 # X0, Y0, X1, Y1
             evoreg.Bounds(x_min=1, x_max=30, y_min=2, y_max=40),
             {"x_min": 1, "x_max": 30, "y_min": 2, "y_max": 40},
             dict(y_max=40, y_min=2, x_max=30, x_min=1),
             OldOrder(1, 30, 2, 40),                                      # another named tuple
             collections.OrderedDict(x_min=1, y_min=2, x_max=30, y_max=40)]
    for form in forms:
        assert config_bounds(astronaut, template, form) == (1, 2, 30, 40), form
    assert evoreg.Bounds(1, 2, 30, 40) == (1, 2, 30, 40)   # the tool's order, by position
    assert evoreg.Bounds._fields == ("x_min", "y_min", "x_max", "y_max")


def test_a_run_keeps_within_named_bounds(astronaut, template):
    bounds = evoreg.Bounds(70, 50, 90, 70)
    r = evoreg.register(astronaut, template, "exhaustive", bounds=bounds, scale_min=1.9,
                        scale_max=2.1, budget=100000)
    assert r.pose[:2] == TRUTH[:2] and r.stop_name == "complete"
    r = evoreg.register(astronaut, template, "swarm",
                        bounds={"x_min": 0, "x_max": 20, "y_min": 100, "y_max": 120})
    assert 0 <= r.pose.x <= 20 and 100 <= r.pose.y <= 120


@pytest.mark.parametrize("plain", [(0, 150, 10, 120), [0, 150, 10, 120],
                                   np.array([0, 150, 10, 120])])
def test_four_plain_numbers_are_ambiguous(astronaut, template, plain):
    with pytest.raises(TypeError) as e:
        evoreg.register(astronaut, template, bounds=plain)
    message = str(e.value)
    assert "four numbers by position, is ambiguous" in message
    # Both readings, and how to say either.
    assert ("earlier versions of this binding read them as (x_min, x_max, y_min, y_max), "
            "x in [0, 150] and y in [10, 120]") in message
    assert "X0,Y0,X1,Y1, x in [0, 10] and y in [150, 120]" in message
    assert "evoreg.Bounds(0, 150, 10, 120) (the tool's order)" in message
    assert "evoreg.Bounds(x_min=0, x_max=150, y_min=10, y_max=120) (the old" in message


def test_malformed_bounds(astronaut, template):
    for bad in [(0, 10), "0,0,10,10", 5, None.__class__]:
        with pytest.raises(TypeError, match=r"bounds must be evoreg.Bounds\(x0, y0, x1, y1\)"):
            evoreg.register(astronaut, template, bounds=bad)
    with pytest.raises(ValueError, match="got a mapping without y_max"):
        evoreg.register(astronaut, template, bounds={"x_min": 0, "y_min": 0, "x_max": 9})
    with pytest.raises(ValueError, match="got a mapping with 'x0'"):
        evoreg.register(astronaut, template,
                        bounds={"x0": 0, "x_min": 0, "y_min": 0, "x_max": 9, "y_max": 9})
    with pytest.raises(ValueError, match="without x_min and with 'x0'"):
        evoreg.register(astronaut, template,
                        bounds={"x0": 0, "y_min": 0, "x_max": 9, "y_max": 9})
    with pytest.raises(TypeError, match="'x_max' must be an integer, got float"):
        evoreg.register(astronaut, template, bounds=evoreg.Bounds(0, 0, 9.5, 9))
    # Inverted: the library's check, as before.
    with pytest.raises(evoreg.Error) as e:
        evoreg.register(astronaut, template, bounds=evoreg.Bounds(10, 0, 0, 10))
    assert e.value.status == evoreg.ERR_BOUNDS
