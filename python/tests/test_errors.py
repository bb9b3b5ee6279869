import math
import os
import pickle
import re

import numpy as np
import pytest

import evoreg
from conftest import HEADER


def scene_and_template():
    scene = np.zeros((64, 80), dtype=np.uint8)
    scene[20:40, 30:60] = 200
    return scene, scene[15:45, 25:65].copy()


# ---- Arguments refused in Python ---------------------------------------------

@pytest.mark.parametrize("dtype", [np.float64, np.int16, np.int8, np.uint16, bool])
def test_wrong_dtype_is_a_type_error(dtype):
    scene, tmpl = scene_and_template()
    with pytest.raises(TypeError, match=r"scene must be an array of dtype uint8, got dtype"):
        evoreg.register(scene.astype(dtype), tmpl)
    with pytest.raises(TypeError, match=r"scene must be an array of dtype uint8"):
        evoreg.register(np.dstack([scene] * 3).astype(dtype), tmpl)
    with pytest.raises(TypeError, match=r"template must be .* uint8, got dtype"):
        evoreg.register(scene, tmpl.astype(dtype))


def test_non_arrays():
    scene, tmpl = scene_and_template()
    with pytest.raises(TypeError, match=r"dtype uint8, got dtype int64 \(from list\)"):
        evoreg.register([[1, 2], [3, 4]], tmpl)
    with pytest.raises(TypeError, match="from NoneType"):
        evoreg.register(scene, None)


@pytest.mark.parametrize("shape", [(64, 80, 5), (64, 80, 0), (5120,), (2, 2, 2, 2), ()])
def test_neither_2d_nor_channels_is_a_value_error(shape):
    _, tmpl = scene_and_template()
    with pytest.raises(ValueError, match=r"scene must be 2-D \(height, width\), or \(height, "
                                         r"width, C\) with C = 1 \(gray\), 2 \(gray, alpha\), 3 "
                                         r"\(R, G, B\) or 4 \(R, G, B, alpha\); got"):
        evoreg.register(np.zeros(shape, dtype=np.uint8), tmpl)


@pytest.mark.parametrize("shape", [(0, 10), (10, 0), (0, 0)])
def test_empty_is_a_value_error(shape):
    scene, _ = scene_and_template()
    with pytest.raises(ValueError, match=r"template is empty: shape"):
        evoreg.register(scene, np.zeros(shape, dtype=np.uint8))


def test_bad_method_name():
    scene, tmpl = scene_and_template()
    with pytest.raises(ValueError, match=r"unknown method 'fastest'; one of: exhaustive, "
                                         r"simplex, annealing, genetic, swarm, auto"):
        evoreg.register(scene, tmpl, method="fastest")
    with pytest.raises(TypeError, match="method must be a name"):
        evoreg.register(scene, tmpl, method=1)


def test_bad_preprocess_and_preset_names():
    scene, tmpl = scene_and_template()
    with pytest.raises(ValueError, match="unknown preprocess 'box'"):
        evoreg.register(scene, tmpl, preprocess="box")
    with pytest.raises(ValueError, match="unknown swarm_preset"):
        evoreg.register(scene, tmpl, swarm_preset="fast")
    with pytest.raises(ValueError, match="unknown annealing.restart value 'never'; one of: fresh, keep_best"):
        evoreg.register(scene, tmpl, config={"annealing.restart": "never"})


def test_bad_config_field_name():
    scene, tmpl = scene_and_template()
    with pytest.raises(ValueError, match=r"unknown config field 'swarm.inertial'; the fields "
                                         r"are: method, x_min"):
        evoreg.register(scene, tmpl, config={"swarm.inertial": 0.7})
    for owned in ("size", "progress", "progress_user"):
        with pytest.raises(ValueError, match=r"\(the binding sets it\)"):
            evoreg.register(scene, tmpl, config={owned: 0})
    with pytest.raises(ValueError, match="unknown config field 'swarm'"):
        evoreg.register(scene, tmpl, config={"swarm": 1})
    with pytest.raises(TypeError, match="config must be a mapping"):
        evoreg.register(scene, tmpl, config=[("budget", 3)])


def test_values_that_do_not_fit_their_c_type():
    scene, tmpl = scene_and_template()
    with pytest.raises(ValueError, match=r"'budget' = -1 does not fit its type, uint32_t"):
        evoreg.register(scene, tmpl, budget=-1)
    with pytest.raises(ValueError, match="uint64_t"):
        evoreg.register(scene, tmpl, seed=2**64)
    with pytest.raises(ValueError, match="does not fit a 32-bit int"):
        evoreg.register(scene, tmpl, config={"grid_stride": 2**31})
    with pytest.raises(TypeError, match="'budget' must be an integer, got float"):
        evoreg.register(scene, tmpl, budget=10.5)
    with pytest.raises(TypeError, match="'penalty' must be a real number, got str"):
        evoreg.register(scene, tmpl, penalty="high")
    with pytest.raises(TypeError, match=r"bounds must be evoreg.Bounds\(x0, y0, x1, y1\)"):
        evoreg.register(scene, tmpl, bounds=(0, 10))
    with pytest.raises(ValueError, match="'budget' is set by the argument budget=; set it"):
        evoreg.register(scene, tmpl, budget=10, config={"budget": 20})
    with pytest.raises(ValueError, match="'method' is set by the argument method="):
        evoreg.register(scene, tmpl, config={"method": "swarm"})
    with pytest.raises(ValueError, match="'x_max' is set by the argument bounds="):
        evoreg.register(scene, tmpl, bounds=evoreg.Bounds(0, 0, 1, 1),
                        config={"x_max": 3})
    with pytest.raises(TypeError, match="progress must be callable"):
        evoreg.register(scene, tmpl, progress=3)


# ---- The library's statuses as evoreg.Error --------------------------------------

def expect_error(status, fn, *args, **kwargs):
    with pytest.raises(evoreg.Error) as info:
        fn(*args, **kwargs)
    e = info.value
    assert e.status == status and isinstance(e.status, int)
    assert e.name == evoreg.STATUS_NAMES[status]
    assert e.message == evoreg.status_string(status)
    assert e.message in str(e) and e.name in str(e)
    return e


def test_template_larger_than_scene():
    scene, tmpl = scene_and_template()
    e = expect_error(evoreg.ERR_NO_FIT, evoreg.register, tmpl[:8, :8], scene)
    assert e.name == "EVOREG_ERR_NO_FIT" and e.function == "evoreg_config_init"
    assert e.message == "the template does not fit in the scene at the smallest scale"


@pytest.mark.parametrize("config", [
    {"cache_slots": 0},
    {"cache_slots": 1025},
    {"penalty": -1.0},
    {"penalty": math.nan},
    {"penalty": 1e39},            # infinity once a float
    {"pyramid.min_side": 3},
    {"pyramid.candidates": 17},
])
def test_config_value_out_of_range(config):
    scene, tmpl = scene_and_template()
    e = expect_error(evoreg.ERR_CONFIG, evoreg.register, scene, tmpl, config=config)
    assert e.name == "EVOREG_ERR_CONFIG"


def test_method_specific_config_out_of_range():
    scene, tmpl = scene_and_template()
    expect_error(evoreg.ERR_CONFIG, evoreg.register, scene, tmpl, "swarm",
                 config={"swarm.inertia": 1e6})
    expect_error(evoreg.ERR_CONFIG, evoreg.register, scene, tmpl, "genetic",
                 config={"genetic.q": 1.0})


def test_other_statuses():
    scene, tmpl = scene_and_template()
    expect_error(evoreg.ERR_SCALE, evoreg.register, scene, tmpl, scale_min=1.0, scale_max=0.5)
    expect_error(evoreg.ERR_SCALE, evoreg.register, scene, tmpl, scale_min=-1.0)
    expect_error(evoreg.ERR_BOUNDS, evoreg.register, scene, tmpl,
                 bounds=evoreg.Bounds(x_min=10, x_max=0, y_min=0, y_max=10))
    expect_error(evoreg.ERR_SCALE, evoreg.register, scene, tmpl, config={"s_min": math.nan})
    expect_error(evoreg.ERR_BOUNDS, evoreg.register, scene, tmpl,
                 bounds=evoreg.Bounds(-30000, 0, 30000, 1))
    expect_error(evoreg.ERR_TOO_LARGE, evoreg.register, np.zeros((2, 33000), np.uint8),
                 tmpl[:2, :2])
    expect_error(evoreg.ERR_POSE, evoreg.evaluate, scene, tmpl, (0, 0, 5.0))
    expect_error(evoreg.ERR_POSE, evoreg.footprint, 10, 10, 0.0)
    expect_error(evoreg.ERR_POSE, evoreg.footprint, 10, 10, math.inf)
    expect_error(evoreg.ERR_TOO_LARGE, evoreg.footprint, 30000, 10, 2.0)
    expect_error(evoreg.ERR_TOO_LARGE, evoreg.resample, tmpl, 40000, 10)


def test_error_is_picklable_and_reports_unknown_numbers():
    e = evoreg.Error(evoreg.ERR_CONFIG, "evoreg_register")
    f = pickle.loads(pickle.dumps(e))
    assert (f.status, f.name, f.message, f.function, str(f)) == \
        (e.status, e.name, e.message, e.function, str(e))
    assert str(e) == ("evoreg_register: a config value is not finite or out of its range "
                      "(EVOREG_ERR_CONFIG, status 7)")
    u = evoreg.Error(1234)
    assert u.name == "EVOREG_STATUS_1234" and u.message == "unknown status"


def test_resample_and_evaluate_arguments():
    scene, tmpl = scene_and_template()
    with pytest.raises(ValueError, match="both sides must be >= 1"):
        evoreg.resample(tmpl, 0, 5)
    with pytest.raises(ValueError, match=r"pose must be \(x, y, s\)"):
        evoreg.evaluate(scene, tmpl, (1, 2))
    with pytest.raises(TypeError, match="pose x must be an integer"):
        evoreg.evaluate(scene, tmpl, (1.5, 2, 1.0))
    with pytest.raises(TypeError, match="image must be .* uint8"):
        evoreg.resample(tmpl.astype(np.float32), 4, 4)


# ---- The binding's tables against include/evoreg.h -------------------------------

def header_list(macro):
    if not os.path.exists(HEADER):
        pytest.skip(f"{HEADER} not found")
    text = open(HEADER).read()
    body = text[text.index(f"#define {macro}(X)"):]
    body = body[:body.index("\n\n")]
    return [(name, int(number), desc)
            for name, number, desc in re.findall(r'X\((\w+), (\d+), "([^"]*)"\)', body)]


def test_status_table_matches_the_header_and_library():
    rows = header_list("EVOREG_STATUS_LIST")
    assert {n: name for name, n, _ in rows} == evoreg.STATUS_NAMES
    for name, number, desc in rows:
        assert evoreg.status_string(number) == desc
        assert getattr(evoreg, name[len("EVOREG_"):]) == number


def test_stop_method_and_objective_tables_match_the_header():
    rows = header_list("EVOREG_STOP_LIST")
    assert {n: name[len("EVOREG_STOP_"):].lower() for name, n, _ in rows} == evoreg.STOP_NAMES
    for _, number, desc in rows:
        assert evoreg._LIB.evoreg_stop_string(number).decode() == desc
    assert {desc: n for _, n, desc in header_list("EVOREG_METHOD_LIST")} == evoreg.METHODS
    assert {desc: n for _, n, desc in header_list("EVOREG_OBJECTIVE_LIST")} == evoreg.OBJECTIVES


def test_enum_tables_match_the_header():
    if not os.path.exists(HEADER):
        pytest.skip(f"{HEADER} not found")
    text = open(HEADER).read()
    for prefix, table in (("EVOREG_PREPROCESS_", evoreg.PREPROCESS),
                          ("EVOREG_RESTART_", evoreg.RESTARTS),
                          ("EVOREG_SWARM_", evoreg.SWARM_PRESETS)):
        found = {m.group(1).lower(): int(m.group(2))
                 for m in re.finditer(prefix + r"([A-Z_]+?) = (\d+),", text)}
        found = {k: v for k, v in found.items() if not k.endswith("max_")}
        assert found == table, prefix
