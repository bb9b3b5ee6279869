import dataclasses

import numpy as np
import pytest

import evoreg
from conftest import CROP, TRUTH, smooth_scene


def test_registers_the_astronaut_crop(astronaut, template):
    r = evoreg.register(astronaut, template)
    assert r.pose == TRUTH
    assert isinstance(r.pose, evoreg.Pose) and r.pose.x == 80 and r.pose.y == 60
    assert r.footprint == (170, 138)
    assert r.method == "auto"
    assert r.verdict.reliable and r.verdict.settled
    assert r.verdict.score > 0.9
    assert -1 <= r.verdict.rival_score < r.verdict.score
    assert r.error >= 0
    assert 0 < r.evaluations <= 1000
    assert r.preprocess_evaluations > 0
    assert 0 < r.preprocess_pixel_comparisons <= r.pixel_comparisons
    assert r.stop_name in ("converged", "complete", "budget")
    assert r.stop_text == evoreg._LIB.evoreg_stop_string(r.stop).decode()
    assert r.saturated is False
    assert evoreg.distance(85, 69, r.pose, TRUTH) < 1


def test_certify_proves_the_pose(astronaut, template):
    # config={"certify": 1}: auto finishes with the exhaustive's proof.
    # With the SSD objective, whose lower bounds the proof prunes with (the
    # default ZNCC has none: it evaluates every pose).
    assert evoreg.register(astronaut, template, objective="ssd").certified is False
    r = evoreg.register(astronaut, template, objective="ssd", config={"certify": 1})
    assert r.certified is True
    assert r.pose == TRUTH


def test_workspace_limit_gives_the_same_result(astronaut, template):
    # A small workspace (config's workspace_limit: 16 KB for the search and
    # 4 KB for the registration's state) streams what the default keeps:
    # the result is the same, field for field.
    assert evoreg.register(astronaut, template, objective="ssd", config={"workspace_limit": 20480}) == \
        evoreg.register(astronaut, template, objective="ssd")
    # The default, ZNCC, takes its rows of prefix sums besides (EVOREG_ZNCC_BYTES(256)).
    assert evoreg.register(astronaut, template, config={"workspace_limit": 20480 + 7296}) == \
        evoreg.register(astronaut, template)


def test_result_is_frozen(astronaut, template):
    r = evoreg.register(astronaut, template)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.error = 0
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.verdict.reliable = False


@pytest.mark.parametrize("method", ["simplex", "annealing", "genetic", "swarm"])
def test_every_method_by_name(astronaut, template, method):
    r = evoreg.register(astronaut, template, method=method)
    assert r.method == method
    assert evoreg.distance(85, 69, r.pose, TRUTH) < 1


def test_exhaustive_within_bounds(astronaut, template):
    r = evoreg.register(astronaut, template, "exhaustive",
                        bounds=evoreg.Bounds(70, 50, 90, 70),
                        scale_min=1.9, scale_max=2.1, budget=100000)
    assert r.pose[:2] == TRUTH[:2] and r.footprint == (170, 138)
    assert r.stop_name == "complete"


def test_synthetic_scene_crop_resized():
    scene = smooth_scene(200, 160, seed=3)
    crop = scene[40:40 + 90, 50:50 + 120]          # 120 x 90 at (50, 40)
    tmpl = evoreg.resample(crop, 80, 60)            # scale 1.5
    r = evoreg.register(scene, tmpl)
    assert evoreg.distance(80, 60, r.pose, (50, 40, 1.5)) < 1
    assert r.footprint == (120, 90)


def test_seed_gives_identical_results(astronaut, template):
    a = evoreg.register(astronaut, template, "swarm", seed=7)
    b = evoreg.register(astronaut, template, "swarm", seed=7)
    assert a == b


def test_budget_and_pixel_budget_stop_the_run(astronaut, template):
    r = evoreg.register(astronaut, template, "swarm", budget=5)
    assert r.evaluations <= 5 and r.stop_name == "budget" and r.stop == evoreg.STOP_BUDGET
    r = evoreg.register(astronaut, template, "swarm", pixel_budget=200000)
    assert r.pixel_comparisons <= 200000 and r.stop_name == "pixel_budget"
    assert r.stop_text == "pixel budget used up"


def test_bounds_and_scale_limits_are_kept(astronaut, template):
    r = evoreg.register(astronaut, template, "swarm",
                        bounds=dict(x_min=0, x_max=20, y_min=100, y_max=120),
                        scale_min=0.5, scale_max=0.8)
    assert 0 <= r.pose.x <= 20 and 100 <= r.pose.y <= 120
    assert 0.5 <= r.pose.s <= 0.8


def test_keywords_and_config_fields_reach_the_config(astronaut, template):
    s_img, _ = evoreg._image(astronaut, "scene")
    t_img, _ = evoreg._image(template, "template")
    cfg = evoreg._config(s_img, t_img, "swarm", preprocess="none", scale_min=1.5,
                         scale_max=2.5, bounds=evoreg.Bounds(1, 3, 2, 4), budget=123,
                         pixel_budget=0,
                         seed=2**64 - 1, penalty=7.5, swarm_preset="constriction",
                         config={"swarm.inertia": 0.7, "cache_slots": 9,
                                 "annealing.restart": "keep_best", "genetic.q": 0.25})
    assert cfg.method == evoreg.METHODS["swarm"] and cfg.preprocess == 0
    assert (cfg.s_min, cfg.s_max) == (1.5, 2.5)
    assert (cfg.x_min, cfg.x_max, cfg.y_min, cfg.y_max) == (1, 2, 3, 4)
    assert (cfg.budget, cfg.pixel_budget, cfg.seed) == (123, 0, 2**64 - 1)
    assert cfg.penalty == 7.5 and cfg.cache_slots == 9
    assert cfg.swarm.inertia == pytest.approx(0.7)        # config wins over the preset
    assert cfg.swarm.c_personal == pytest.approx(1.49618)  # the constriction preset
    assert cfg.swarm.random_factors == 1
    assert cfg.annealing.restart == 1 and cfg.genetic.q == 0.25
    assert cfg.size == evoreg._lib.ctypes.sizeof(evoreg._lib.Config)


def test_config_field_changes_the_run(astronaut, template):
    # Without the pyramid the swarm's own parameters decide where it ends.
    a = evoreg.register(astronaut, template, "swarm", budget=300, preprocess="none")
    b = evoreg.register(astronaut, template, "swarm", budget=300, preprocess="none",
                        config={"swarm.inertia": 0.3, "swarm.size": 7})
    assert a.pose != b.pose and a.pixel_comparisons != b.pixel_comparisons
    assert b.preprocess_evaluations == 0


def test_config_may_set_fields_whose_keyword_is_unused(astronaut, template):
    r = evoreg.register(astronaut, template, config={"s_min": 1.9, "s_max": 2.1,
                                                     "x_min": 70, "x_max": 90})
    assert r.pose == TRUTH


def test_preprocess_by_name(astronaut, template):
    # The paper's method with the paper's objective (with ZNCC the grid's
    # coarse minima miss this template: README, "A template from another
    # picture").
    r = evoreg.register(astronaut, template, "simplex", preprocess="grid", objective="ssd")
    assert r.preprocess_evaluations > 0
    assert evoreg.distance(85, 69, r.pose, TRUTH) < 1
    r = evoreg.register(astronaut, template, "simplex", preprocess="none", budget=50)
    assert r.preprocess_evaluations == 0


def test_read_only_and_non_owning_arrays(astronaut, template):
    # The fixtures are read-only; a memoryview-backed array works the same.
    buf = bytearray(astronaut.tobytes())
    scene = np.frombuffer(buf, dtype=np.uint8).reshape(astronaut.shape)
    assert evoreg.register(scene, template) == evoreg.register(astronaut, template)
