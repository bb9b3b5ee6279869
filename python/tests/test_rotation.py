"""Rotation (issue 20): angles= on register(), register_all() and evaluate(),
evaluate(angle=...) through evoreg_evaluate_turned(), Pose.angle and
Result.centre, and the struct copies' new fields against the library.

The convention (include/evoreg.h, evoreg_turned_pose): a template pixel at
offset (u, v) from the template's centre lies in the scene at the
footprint's centre + s R(angle) (u, v), R(a) = [[cos a, -sin a], [sin a,
cos a]], x right and y down, so positive angles turn clockwise on screen.
numpy's np.rot90(a, k) turns an array counter-clockwise as it is printed
(row 0 on top, the screen's y down) for k > 0: the footprint turned by +90
degrees is np.rot90(template, -1), and a template made by np.rot90(crop, k)
lies on its crop at angle +90 k."""

import copy
import math
import pickle

import numpy as np
import pytest

import evoreg
from evoreg import _lib
from conftest import CROP, TRUTH, smooth_scene


def clockwise(a, quarters=1):
    """`a` turned clockwise on screen (y down) by `quarters` quarter turns."""
    return np.rot90(a, -quarters)


def angle_difference(a, b):
    """a - b in degrees, in [-180, 180)."""
    return (a - b + 180.0) % 360.0 - 180.0


# ---- The structs ---------------------------------------------------------------------

def test_the_new_fields_match_the_library():
    layout = _lib.library_layout(evoreg._LIB)
    for struct, names in ((_lib.Config, ("angle_min", "angle_max")),
                          (_lib.Result, ("angle", "centre_x", "centre_y")),
                          (_lib.TurnedPose, ("x", "y", "s", "angle")),
                          (_lib.Progress, ("best_angle",))):
        declared = {n: (o, s) for n, o, s in _lib.declared_fields(struct)}
        for name in names:
            st, offset, size = layout(struct._evoreg_type_, name)
            assert st == 0, f"{struct._evoreg_type_}.{name} unknown to the library"
            assert (offset, size) == declared[name]
        assert layout(struct._evoreg_type_, None)[2] == _lib.ctypes.sizeof(struct)


def test_the_new_fields_are_appended():
    # Appended after the last field of the layout before them: mask in the
    # config, certified in the result; the turned pose is evoreg_pose and
    # its angle.
    def end(struct, name):
        return getattr(struct, name).offset + getattr(struct, name).size

    assert [n for n, _ in _lib.Config._fields_][-3:] == ["mask", "angle_min", "angle_max"]
    assert _lib.Config.angle_min.offset == end(_lib.Config, "mask")
    assert _lib.Config.angle_max.offset == end(_lib.Config, "angle_min")
    assert [n for n, _ in _lib.Result._fields_][-4:] == ["certified", "angle", "centre_x",
                                                          "centre_y"]
    assert _lib.Result.angle.offset == end(_lib.Result, "certified")
    assert _lib.Result.centre_x.offset == end(_lib.Result, "angle")
    assert _lib.Result.centre_y.offset == end(_lib.Result, "centre_x")
    for name in ("x", "y", "s"):
        assert getattr(_lib.TurnedPose, name).offset == getattr(_lib.Pose, name).offset
    assert _lib.TurnedPose.angle.offset == _lib.ctypes.sizeof(_lib.Pose)
    assert [n for n, _ in _lib.Progress._fields_][-2:] == ["best_pose", "best_angle"]
    assert _lib.Progress.best_angle.offset == end(_lib.Progress, "best_pose")
    assert _lib.TurnedPose in _lib.STRUCTS


def test_config_fields_list_the_angles():
    assert evoreg.CONFIG_FIELDS["angle_min"] is _lib.c_real
    assert evoreg.CONFIG_FIELDS["angle_max"] is _lib.c_real


# ---- angles= ---------------------------------------------------------------------------

def images():
    scene = smooth_scene(96, 80, seed=5)
    return scene, scene[20:52, 30:70].copy()     # 40 x 32 at (30, 20)


def config_of(**keywords):
    scene, tmpl = images()
    s_img, _ = evoreg._image(scene, "scene")
    t_img, _ = evoreg._image(tmpl, "template")
    return evoreg._config(s_img, t_img, **keywords)


def test_the_default_is_no_rotation():
    cfg = config_of()
    assert (cfg.angle_min, cfg.angle_max) == (0.0, 0.0)


def test_the_default_budget_is_the_librarys_choice():
    # budget None leaves evoreg_config_init()'s 0, the library's choice
    # (evoreg_budget()): the paper's 1000 unturned, 4000 with an angle
    # range; a budget given is the budget.
    assert config_of().budget == 0
    scene, tmpl = images()
    assert evoreg.register(scene, tmpl).run.budget == 1000
    assert evoreg.register(scene, tmpl, angles=(-10, 10)).run.budget == 4000
    assert evoreg.register(scene, tmpl, angles=(-10, 10), budget=50).run.budget == 50
    assert evoreg.register(scene, tmpl, budget=0).run.budget == 1000


@pytest.mark.parametrize("angles, expected", [
    ((-180, 180), (-180.0, 180.0)),
    ([-12.5, 30], (-12.5, 30.0)),
    ((7, 7), (7.0, 7.0)),
    ((0, 0), (0.0, 0.0)),
    (np.array([-90.0, 90.0]), (-90.0, 90.0)),
    ((np.float32(-45.5), np.int64(45)), (-45.5, 45.0)),
    (range(-3, 0, 2), (-3.0, -1.0)),
])
def test_angles_reach_the_config(angles, expected):
    cfg = config_of(angles=angles)
    assert (cfg.angle_min, cfg.angle_max) == expected
    # And as config fields, as any field.
    cfg = config_of(config={"angle_min": expected[0], "angle_max": expected[1]})
    assert (cfg.angle_min, cfg.angle_max) == expected


@pytest.mark.parametrize("angles, error, message", [
    (90, TypeError, r"angles must be \(min, max\), two numbers of degrees in \[-180, 180\], "
                    r"got int"),
    ("ab", TypeError, r"angles must be \(min, max\).*got str"),
    (object(), TypeError, r"angles must be \(min, max\).*got object"),
    ((90,), ValueError, r"angles must be \(min, max\).*got 1 values"),
    ((0, 1, 2), ValueError, r"got 3 values"),
    (("0", 90), TypeError, r"angles' min must be a real number of degrees, got str"),
    ((0, None), TypeError, r"angles' max must be a real number of degrees, got NoneType"),
    ((False, True), TypeError, r"angles' min must be a real number of degrees, got bool"),
    ((0, 1j), TypeError, r"angles' max must be a real number of degrees, got complex"),
    ((math.nan, 0), ValueError, r"angles' min must be finite, got nan"),
    ((0, math.inf), ValueError, r"angles' max must be finite, got inf"),
    ((-math.inf, 0), ValueError, r"angles' min must be finite"),
    ((-180.5, 0), ValueError, r"angles' min = -180.5 degrees is outside \[-180, 180\]"),
    ((0, 181), ValueError, r"angles' max = 181.0 degrees is outside \[-180, 180\]"),
    ((0, 360), ValueError, r"outside \[-180, 180\]"),
    ((10, -10), ValueError, r"angles = \(10.0, -10.0\): min must not exceed max"),
    ((0.5, 0.25), ValueError, r"min must not exceed max"),
])
def test_bad_angles_are_refused_before_the_library(angles, error, message):
    scene, tmpl = images()
    for call in (lambda: evoreg.register(scene, tmpl, angles=angles),
                 lambda: evoreg.register_all(scene, tmpl, angles=angles),
                 lambda: evoreg.evaluate(scene, tmpl, (30, 20, 1.0), angles=angles),
                 lambda: evoreg.evaluate(scene, tmpl, (30, 20, 1.0), angle=0, angles=angles)):
        with pytest.raises(error, match=message):
            call()


def test_angles_and_their_config_fields_are_not_both_given():
    scene, tmpl = images()
    for field in ("angle_min", "angle_max"):
        with pytest.raises(ValueError, match=f"config field '{field}' is set by the argument "
                                             r"angles=; set it there only"):
            evoreg.register(scene, tmpl, angles=(-10, 10), config={field: 0})
        with pytest.raises(ValueError, match="set by the argument angles="):
            evoreg.register_all(scene, tmpl, angles=(-10, 10), config={field: 0})
        with pytest.raises(ValueError, match="set by the argument angles="):
            evoreg.evaluate(scene, tmpl, (30, 20, 1.0), angle=5, angles=(-10, 10),
                            config={field: 0})


def test_the_library_checks_config_angles():
    # Through config= the library's own validation applies: ERR_CONFIG.
    scene, tmpl = images()
    for config in ({"angle_min": 10, "angle_max": -10}, {"angle_min": -200},
                   {"angle_max": math.nan}, {"angle_min": 0, "angle_max": 190}):
        with pytest.raises(evoreg.Error) as e:
            evoreg.register(scene, tmpl, config=config)
        assert e.value.status == evoreg.ERR_CONFIG, config


def test_the_library_refuses_what_rotation_does_not_build():
    # include/evoreg.h: the simplex's grid pre-processing is refused with a
    # range other than [0, 0]; the exhaustive method and certify run (their
    # proof over an angle grid; here stopped by the budget before it).
    scene, tmpl = images()
    kw = {"method": "simplex", "preprocess": "grid"}
    with pytest.raises(evoreg.Error) as e:
        evoreg.register(scene, tmpl, angles=(-180, 180), **kw)
    assert e.value.status == evoreg.ERR_CONFIG, kw
    evoreg.register(scene, tmpl, angles=(0, 0), budget=50, **kw)  # no rotation: runs
    for kw in ({"method": "exhaustive"}, {"config": {"certify": 1}}):
        evoreg.register(scene, tmpl, angles=(-180, 180), budget=1, **kw)


# ---- evaluate(angle=...) --------------------------------------------------------------

@pytest.mark.parametrize("objective", ["ssd", "zncc"])
def test_evaluate_at_angle_zero_is_the_unturned_evaluate(astronaut, template, objective):
    poses = [TRUTH, (90, 40, 1.0), (-20, 200, 1.5), (200, 10, 0.75), (81, 59, 2.1)]
    mask = np.ones(template.shape, dtype=bool)
    mask[:, 60:] = False
    for pose in poses:
        plain = evoreg.evaluate(astronaut, template, pose, objective=objective)
        for angle in (0, 0.0, -0.0, np.float32(0)):
            assert evoreg.evaluate(astronaut, template, pose, angle=angle,
                                   objective=objective) == plain, (pose, angle)
        # With a rotation range too: angle 0 is still the unturned footprint.
        assert evoreg.evaluate(astronaut, template, pose, angle=0, angles=(-180, 180),
                               objective=objective) == plain
        assert evoreg.evaluate(astronaut, template, pose, angle=0, mask=mask,
                               objective=objective) == \
            evoreg.evaluate(astronaut, template, pose, mask=mask, objective=objective)


def quarter_turn_pose(x, y, fw, fh):
    """The corner (x', y') of the footprint of the template turned by a
    quarter, (fh, fw), with the same centre as the fw x fh footprint at
    (x, y): centre (x + fw/2, y + fh/2)."""
    assert (fw - fh) % 2 == 0
    return x + (fw - fh) // 2, y + (fh - fw) // 2


@pytest.mark.parametrize("objective", ["ssd", "zncc"])
@pytest.mark.parametrize("x, y", [(80, 60), (100, 30), (-10, 150), (200, 190)])
def test_evaluate_turned_by_a_quarter_is_the_numpy_turned_template(astronaut, template,
                                                                     objective, x, y):
    # At scale 1 a quarter turn moves every template pixel onto the grid:
    # the turned footprint is exactly the numpy-turned template's footprint
    # about the same centre (85 - 69 = 16 is even), inside the scene or not.
    h, w = template.shape
    for quarters, angle in ((1, 90), (-1, -90), (2, 180), (2, -180), (3, -90), (-3, 90)):
        turned = clockwise(template, quarters)
        if quarters % 2:
            tx, ty = quarter_turn_pose(x, y, w, h)
        else:
            tx, ty = x, y
        want = evoreg.evaluate(astronaut, turned, (tx, ty, 1.0), objective=objective)
        got = evoreg.evaluate(astronaut, template, (x, y, 1.0), angle=angle,
                              objective=objective)
        assert got.footprint == (w, h)                 # the unturned footprint's size
        assert (got.n_in, got.n_out) == (want.n_in, want.n_out)
        assert got.error == pytest.approx(want.error, rel=1e-5, abs=1e-6), (quarters, angle)


def test_a_quarter_turn_turns_clockwise_on_screen():
    # A scene holding the template turned clockwise by numpy, and nothing
    # like it elsewhere: error 0 at angle +90, not at -90.
    rng = np.random.default_rng(7)
    tmpl = rng.integers(0, 256, size=(20, 30), dtype=np.uint8)   # 30 wide, 20 tall
    scene = np.full((80, 80), 128, dtype=np.uint8)
    scene[15:45, 30:50] = clockwise(tmpl)                 # 20 wide, 30 tall at (30, 15)
    # The unturned 30 x 20 footprint with the same centre (40, 30): (25, 20).
    x, y = 25, 20
    assert quarter_turn_pose(x, y, 30, 20) == (30, 15)
    e = evoreg.evaluate(scene, tmpl, (x, y, 1.0), angle=90, objective="ssd")
    assert e.error == 0 and (e.n_in, e.n_out) == (600, 0)
    assert evoreg.evaluate(scene, tmpl, (x, y, 1.0), angle=-90, objective="ssd").error > 1000
    assert evoreg.evaluate(scene, tmpl, (x, y, 1.0), objective="ssd").error > 1000


@pytest.mark.parametrize("s", [2.0, 1.5, 1.25, 0.75])
def test_evaluate_turned_by_a_quarter_at_other_scales(astronaut, template, s):
    # Away from scale 1 the turned footprint samples the template by the
    # footprint's own axes while the numpy-turned template's footprint
    # samples it by the turned axes: the same bilinear samples but for the
    # library's rounding of them (a grey level either way here and there).
    h, w = template.shape
    fw, fh = evoreg.footprint(w, h, s)
    x, y = (80, 60) if s == 2.0 else (90, 70)
    assert (fw - fh) % 2 == 0
    tx, ty = quarter_turn_pose(x, y, fw, fh)
    want = evoreg.evaluate(astronaut, clockwise(template), (tx, ty, s), objective="ssd")
    got = evoreg.evaluate(astronaut, template, (x, y, s), angle=90, objective="ssd")
    assert got.footprint == (fw, fh) and evoreg.footprint(h, w, s) == (fh, fw)
    assert (got.n_in, got.n_out) == (want.n_in, want.n_out) == (fw * fh, 0)
    # Per pixel (a - b)^2 against (a - b - d)^2 with |d| <= 1: the mean moves
    # by at most 2 * mean|a - b| + 1 <= 2 sqrt(error) + 1.
    assert abs(got.error - want.error) <= 2 * math.sqrt(want.error) + 1


@pytest.mark.parametrize("angle", [30, 45, -60, 135])
def test_a_turned_footprint_counts_its_turned_pixels(astronaut, template, angle):
    # Off the quarter turns the turned footprint's pixels are those whose
    # centres lie in the turned fw x fh rectangle: about fw * fh of them,
    # within its rim; wholly inside the scene here.
    e = evoreg.evaluate(astronaut, template, (80, 60, 1.0), angle=angle)
    assert e.footprint == (85, 69) and e.n_out == 0
    assert abs(e.n_in - 85 * 69) <= 2 * (85 + 69)
    # Near the scene's corner part of it lies outside, penalised.
    e = evoreg.evaluate(astronaut, template, (-30, -20, 1.0), angle=angle)
    assert e.n_out > 0 and abs(e.n_in + e.n_out - 85 * 69) <= 2 * (85 + 69)


def test_evaluate_takes_a_pose_s_angle():
    scene, tmpl = images()
    turned = evoreg.evaluate(scene, tmpl, (30, 20, 1.0), angle=30)
    pose = evoreg.Pose(30, 20, 1.0, angle=30)
    assert evoreg.evaluate(scene, tmpl, pose) == turned
    assert evoreg.evaluate(scene, tmpl, pose, angle=30) == turned
    assert evoreg.evaluate(scene, tmpl, pose, angle=30.0, angles=(0, 45)) == turned
    with pytest.raises(ValueError, match=r"angle=20.0 and the pose's own angle 30.0 differ"):
        evoreg.evaluate(scene, tmpl, pose, angle=20)
    # A pose at angle 0 (an unturned result's) or None (a progress pose's
    # with rotation) is turned by angle= alone.
    assert evoreg.evaluate(scene, tmpl, evoreg.Pose(30, 20, 1.0), angle=30) == turned
    assert evoreg.evaluate(scene, tmpl, evoreg.Pose(30, 20, 1.0, None), angle=30) == turned
    assert evoreg.evaluate(scene, tmpl, evoreg.Pose(30, 20, 1.0, None)) == \
        evoreg.evaluate(scene, tmpl, (30, 20, 1.0))


def test_evaluate_angle_outside_its_range():
    scene, tmpl = images()
    pose = (30, 20, 1.0)
    # The default range for an angle: any turn; beyond it ERR_POSE.
    for angle in (180, -180, 179.5):
        evoreg.evaluate(scene, tmpl, pose, angle=angle)
    for angle, angles in ((181, None), (-360, None), (math.nan, None), (math.inf, None),
                          (30, (0, 20)), (-1, (0, 0)), (1, (0, 0)),
                          (10, None)):
        config = {"angle_min": 20, "angle_max": 40} if angle == 10 else None
        with pytest.raises(evoreg.Error) as e:
            evoreg.evaluate(scene, tmpl, pose, angle=angle, angles=angles, config=config)
        assert e.value.status == evoreg.ERR_POSE and \
            e.value.function == "evoreg_evaluate_turned", (angle, angles)
    with pytest.raises(TypeError, match="angle must be a real number, got str"):
        evoreg.evaluate(scene, tmpl, pose, angle="90")


# ---- Pose and Result ------------------------------------------------------------------------

def test_pose_keeps_its_three_items():
    p = evoreg.Pose(3, 4, 1.5, angle=90)
    q = evoreg.Pose(3, 4, 1.5)
    assert p.angle == 90.0 and isinstance(p.angle, float) and q.angle == 0.0
    assert len(p) == 3 and tuple(p) == (3, 4, 1.5) and p[:2] == (3, 4)
    x, y, s = p
    assert (x, y, s) == (3, 4, 1.5) and (p.x, p.y, p.s) == (3, 4, 1.5)
    assert isinstance(p, tuple) and p._fields == ("x", "y", "s")
    assert repr(p) == "Pose(x=3, y=4, s=1.5, angle=90.0)"
    assert repr(q) == "Pose(x=3, y=4, s=1.5, angle=0.0)"
    assert repr(evoreg.Pose(3, 4, 1.5, None)) == "Pose(x=3, y=4, s=1.5, angle=None)"


def test_pose_equality_counts_the_angle():
    p = evoreg.Pose(3, 4, 1.5, angle=90)
    q = evoreg.Pose(3, 4, 1.5)
    assert q == (3, 4, 1.5) and (3, 4, 1.5) == q and hash(q) == hash((3, 4, 1.5))
    assert q == evoreg.Pose(3, 4, 1.5, -0.0) and not q != (3, 4, 1.5)
    assert p != (3, 4, 1.5) and (3, 4, 1.5) != p and not p == (3, 4, 1.5)
    assert p != q and p == evoreg.Pose(3, 4, 1.5, 90.0)
    assert hash(p) == hash(evoreg.Pose(3, 4, 1.5, 90))
    assert p != evoreg.Pose(3, 4, 1.5, None) and q != evoreg.Pose(3, 4, 1.5, None)
    assert len({p, q, evoreg.Pose(3, 4, 1.5, 90), (3, 4, 1.5)}) == 2
    assert p != [3, 4, 1.5] and q != [3, 4, 1.5]


def test_pose_is_immutable_and_copies_keep_the_angle():
    p = evoreg.Pose(3, 4, 1.5, angle=-45)
    for name in ("angle", "x", "other"):
        with pytest.raises(AttributeError):
            setattr(p, name, 1)
    with pytest.raises(AttributeError):
        del p.angle
    for q in (pickle.loads(pickle.dumps(p)), copy.copy(p), copy.deepcopy(p),
              evoreg.Pose._make((3, 4, 1.5, -45))):
        assert type(q) is evoreg.Pose and q == p and q.angle == -45.0
    assert p._replace(x=5) == evoreg.Pose(5, 4, 1.5, -45)
    assert p._replace(angle=0) == (3, 4, 1.5)
    assert p._asdict() == {"x": 3, "y": 4, "s": 1.5, "angle": -45.0}
    assert evoreg.Pose._make((3, 4, 1.5)).angle == 0.0
    with pytest.raises(ValueError, match="unexpected field names"):
        p._replace(z=1)


def test_an_unturned_result_has_angle_zero_and_its_centre(astronaut, template):
    r = evoreg.register(astronaut, template)
    assert r.pose == TRUTH and r.pose.angle == 0.0
    assert r.centre == (80 + 170 / 2, 60 + 138 / 2)
    assert "angle=0.0" in repr(r.pose) and r.centre == (165.0, 129.0)
    # The tool's line: no angle= in a run without rotation.
    assert repr(r).startswith("x=80 y=60 s=2 footprint 170x138 centre (165.0, 129.0) error")


# ---- register(angles=...) -------------------------------------------------------------

def check_found(r, scene, tmpl, truth_centre, truth_s, truth_angle):
    """r's pose is the truth's: centre within a pixel, scale within 2%,
    angle within a degree (modulo 360); its centre is its footprint's."""
    x, y, s = r.pose
    fw, fh = r.footprint
    assert r.centre == (x + fw / 2, y + fh / 2)
    assert abs(r.centre[0] - truth_centre[0]) <= 1 and abs(r.centre[1] - truth_centre[1]) <= 1, r
    assert abs(s - truth_s) <= 0.02 * truth_s, r
    assert abs(angle_difference(r.pose.angle, truth_angle)) <= 1, r
    assert -180 <= r.pose.angle <= 180
    assert r.verdict.score > 0.9, r
    # The result's pose (its angle too) gives its error again.
    assert evoreg.evaluate(scene, tmpl, r.pose, objective=r.objective).error == r.error


@pytest.mark.parametrize("quarters", [1, 2, -1])
def test_register_finds_a_numpy_turned_template(astronaut, template, quarters):
    # The astronaut crop (centre (165, 129), scale 2) turned by numpy: the
    # footprint must turn it back, clockwise by -quarters counter-clockwise
    # numpy turns, i.e. angle 90 * quarters.
    turned = np.rot90(template, quarters)
    r = evoreg.register(astronaut, turned, angles=(-180, 180))
    check_found(r, astronaut, turned, (165, 129), 2.0, 90 * quarters)
    assert r.verdict.reliable
    # register_all with rotation: its first match alone, register()'s.
    assert evoreg.register_all(astronaut, turned, matches=3, angles=(-180, 180)) == [r]


def test_register_finds_a_turned_crop_of_a_synthetic_scene():
    scene = smooth_scene(200, 160, seed=3)
    crop = scene[40:40 + 90, 50:50 + 120]           # 120 x 90 at (50, 40), centre (110, 85)
    tmpl = np.rot90(evoreg.resample(crop, 80, 60), -1)   # scale 1.5, turned clockwise
    r = evoreg.register(scene, tmpl, angles=(-180, 180))
    check_found(r, scene, tmpl, (110, 85), 1.5, -90)


def test_a_range_without_the_turn_does_not_find_it(astronaut, template):
    turned = np.rot90(template, 1)
    r = evoreg.register(astronaut, turned, angles=(-30, 30))
    assert -30 <= r.pose.angle <= 30
    assert abs(r.centre[0] - 165) > 1 or abs(r.centre[1] - 129) > 1 or \
        r.verdict.score < 0.9


def test_progress_poses_with_rotation(astronaut, template):
    seen = []

    def progress(evaluations, best_error, best_pose):
        seen.append((evaluations, best_error, best_pose))
        return False
    evoreg.register(astronaut, template, budget=30, progress=progress)
    assert seen and all(p.angle == 0.0 for _, _, p in seen)
    # With rotation the best pose's angle (evoreg_progress's best_angle):
    # each best error is the objective's at its pose turned by it, and the
    # last is the result's turn, +90 degrees.
    seen.clear()
    turned = np.rot90(template, 1)
    r = evoreg.register(astronaut, turned, angles=(-180, 180), progress=progress)
    assert seen and all(isinstance(p.angle, float) for _, _, p in seen)
    bests = {(e, p) for n, e, p in seen if n > 0}
    assert any(p.angle != 0 for _, p in bests)
    for error, pose in bests:
        assert evoreg.evaluate(astronaut, turned, pose).error == error, pose
    last = seen[-1][2]
    assert (last.x, last.y, last.angle) == (r.pose.x, r.pose.y, r.pose.angle)
    assert seen[-1][1] == r.error
    assert abs(angle_difference(last.angle, 90)) <= 1
