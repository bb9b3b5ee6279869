"""objective=: the library's names (evoreg.OBJECTIVES), its default unless
given, the Result saying which ran, and what the zero-mean objective is for:
a template whose brightness and contrast another picture changed."""

import numpy as np
import pytest

import evoreg
from conftest import TRUTH


def library_default(scene, template):
    """evoreg_config_init()'s objective for these images, by name."""
    s_img, _ = evoreg._image(scene, "scene")
    t_img, _ = evoreg._image(template, "template")
    return evoreg._OBJECTIVE_BY_NUMBER[evoreg._config(s_img, t_img).objective]


def another_exposure(template):
    """The template as another picture would show it: 0.6 t + 30."""
    return np.floor(0.6 * template.astype(np.float64) + 30.5).astype(np.uint8)


def test_default_is_the_librarys(astronaut, template):
    name = library_default(astronaut, template)
    assert name in evoreg.OBJECTIVES
    r = evoreg.register(astronaut, template)
    assert r.objective == name
    assert r == evoreg.register(astronaut, template, objective=name)
    assert evoreg.evaluate(astronaut, template, TRUTH) == \
        evoreg.evaluate(astronaut, template, TRUTH, objective=name)


@pytest.mark.parametrize("name", sorted(evoreg.OBJECTIVES, key=evoreg.OBJECTIVES.get))
def test_each_objective_by_name(astronaut, template, name):
    r = evoreg.register(astronaut, template, objective=name)
    assert r.objective == name
    assert r.pose == TRUTH and r.verdict.reliable
    assert evoreg.evaluate(astronaut, template, r.pose, objective=name).error == r.error
    # The config field by name gives the same run.
    assert evoreg.register(astronaut, template, config={"objective": name}) == r


def test_zncc_finds_a_template_of_another_exposure(astronaut, template):
    # zncc, blind to the change, finds the crop's pose and trusts it.
    t = another_exposure(template)
    r = evoreg.register(astronaut, t, objective="zncc")
    assert r.objective == "zncc" and r.pose == TRUTH and r.verdict.reliable
    # To the SSD the change is a mismatch of its own: its exact minimum (the
    # exhaustive's, certified) lies elsewhere, below its error at the truth,
    # so no SSD search can return the truth as its best. (Where auto's SSD
    # run lands, and its verdict, are the search's: not asserted.)
    at_truth = evoreg.evaluate(astronaut, t, TRUTH, objective="ssd").error
    best = evoreg.register(astronaut, t, "exhaustive", objective="ssd", budget=2**32 - 1,
                           pixel_budget=0)
    assert best.certified and best.error < at_truth
    assert evoreg.distance(85, 69, best.pose, TRUTH) >= 1


def test_zncc_is_blind_to_the_scenes_brightness_and_contrast(astronaut, template):
    dim = astronaut // 2                        # 0..127: room for both changes
    for name, same in (("zncc", True), ("ssd", False)):
        errors = [evoreg.evaluate(s, template, TRUTH, objective=name).error
                  for s in (dim, dim + 50, dim * 2)]
        assert (errors[1:] == pytest.approx([errors[0]] * 2, rel=1e-6)) == same, name


def test_unknown_objective():
    scene = np.zeros((64, 80), dtype=np.uint8)
    scene[20:40, 30:60] = 200
    tmpl = scene[15:45, 25:65].copy()
    names = ", ".join(sorted(evoreg.OBJECTIVES, key=evoreg.OBJECTIVES.get))
    for call in (lambda **kw: evoreg.register(scene, tmpl, **kw),
                 lambda **kw: evoreg.evaluate(scene, tmpl, (25, 15, 1.0), **kw)):
        with pytest.raises(ValueError, match=f"unknown objective 'ncc'; one of: {names}$"):
            call(objective="ncc")
        with pytest.raises(TypeError, match=r"objective must be a name \(one of: "):
            call(objective=1)
        with pytest.raises(ValueError, match="unknown objective value 'ZNCC'"):
            call(config={"objective": "ZNCC"})
        with pytest.raises(ValueError, match="set by the argument objective="):
            call(objective="zncc", config={"objective": "zncc"})
