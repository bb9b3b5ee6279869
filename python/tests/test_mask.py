"""mask=: which template pixels count (evoreg_config.mask). A template with
30% of its area overwritten (an occluder) is found at the truth when the
mask leaves that area out; a mask counting every pixel gives exactly the
results of none; the dtypes and layouts a mask may come in give one result;
evaluate()'s n_in and n_out count the mask's pixels alone; the refusals."""

import re

import numpy as np
import pytest

import evoreg
from conftest import TRUTH


def occluded(astronaut, template, where, kind, seed=1):
    """The template with a band of 30% of its area (26 of 85 columns, or 21
    of 69 rows) overwritten by uniform noise, by black or by another part of
    the astronaut, and the bool mask that leaves the band out."""
    h, w = template.shape
    band = {"left": np.s_[:, :26], "right": np.s_[:, w - 26:], "bottom": np.s_[h - 21:, :]}[where]
    t = template.copy()
    if kind == "noise":
        t[band] = np.random.default_rng(seed).integers(0, 256, t[band].shape)
    elif kind == "black":
        t[band] = 0
    else:
        t[band] = evoreg.resample(astronaut[110:110 + 2 * h, 0:2 * w], w, h)[band]
    mask = np.ones(template.shape, dtype=bool)
    mask[band] = False
    assert 0.29 <= 1 - mask.mean() <= 0.31
    return t, mask


def off_truth(template, pose):
    h, w = template.shape
    return evoreg.distance(w, h, pose, TRUTH)


@pytest.mark.parametrize("objective", ["zncc", "ssd"])
@pytest.mark.parametrize("where,kind", [("right", "noise"), ("left", "noise"),
                                        ("bottom", "noise"), ("right", "texture"),
                                        ("left", "texture"), ("right", "black")])
def test_an_occluded_template_is_found_with_the_mask(astronaut, template, objective, where,
                                                     kind):
    t, mask = occluded(astronaut, template, where, kind)
    masked = evoreg.register(astronaut, t, objective=objective, mask=mask)
    assert off_truth(t, masked.pose) < 1
    assert masked.verdict.reliable and masked.verdict.score > 0.95
    plain = evoreg.register(astronaut, t, objective=objective)
    # Without the mask the band's pixels enter every sum: the run misses
    # the truth, or finds it with a score too low to be reliable.
    assert off_truth(t, plain.pose) >= 1 or (
        not plain.verdict.reliable and plain.verdict.score < masked.verdict.score - 0.15)
    # register_all()'s first match is register()'s, mask and all.
    assert evoreg.register_all(astronaut, t, matches=2, objective=objective,
                               mask=mask)[0] == masked


def test_the_masked_error_is_the_masked_objective(astronaut, template):
    # The error at the truth, with the band left out, is the clean
    # template's there with the same mask: the band's pixels are not read.
    t, mask = occluded(astronaut, template, "right", "noise")
    for objective in ("ssd", "zncc"):
        assert evoreg.evaluate(astronaut, t, TRUTH, objective=objective, mask=mask) == \
            evoreg.evaluate(astronaut, template, TRUTH, objective=objective, mask=mask)
        assert evoreg.evaluate(astronaut, t, TRUTH, objective=objective).error > \
            evoreg.evaluate(astronaut, t, TRUTH, objective=objective, mask=mask).error


@pytest.mark.parametrize("full", [np.ones((69, 85), dtype=bool),
                                  np.full((69, 85), 255, dtype=np.uint8),
                                  np.ones((69, 85), dtype=np.int32)],
                         ids=["bool", "uint8-255", "int32"])
def test_a_full_mask_is_no_mask(astronaut, template, full):
    assert evoreg.register(astronaut, template, mask=full) == \
        evoreg.register(astronaut, template)
    assert evoreg.register(astronaut, template, "swarm", budget=300, objective="ssd",
                           mask=full) == \
        evoreg.register(astronaut, template, "swarm", budget=300, objective="ssd")
    assert evoreg.register_all(astronaut, template, matches=3, min_score=-1, mask=full) == \
        evoreg.register_all(astronaut, template, matches=3, min_score=-1)
    for pose in (TRUTH, (90, 40, 1.0), (-20, 200, 1.5)):
        assert evoreg.evaluate(astronaut, template, pose, mask=full) == \
            evoreg.evaluate(astronaut, template, pose)
    assert evoreg.register(astronaut, template, mask=None) == evoreg.register(astronaut, template)


def test_every_form_of_a_mask_gives_the_same_result(astronaut, template):
    t, mask = occluded(astronaut, template, "left", "texture")
    reference = evoreg.register(astronaut, t, mask=mask)
    big = np.zeros((2 * 69, 3 * 85), dtype=np.uint8)
    big[::2, ::3] = mask
    forms = {
        "uint8 0/1": mask.astype(np.uint8),
        "uint8 0/255": mask.astype(np.uint8) * 255,
        "uint8 0/7": mask.astype(np.uint8) * 7,
        # 256 is no uint8: the mask's nonzero test, not a cast, decides.
        "int64 0/256": mask.astype(np.int64) * 256,
        "int16 0/-1": -mask.astype(np.int16),
        "list of lists": mask.tolist(),
        "Fortran order": np.asfortranarray(mask),
        "a strided view": big[::2, ::3],
        "reversed twice": mask[::-1][::-1],
    }
    for name, form in forms.items():
        assert evoreg.register(astronaut, t, mask=form) == reference, name
    evaluation = evoreg.evaluate(astronaut, t, TRUTH, mask=mask)
    for name, form in forms.items():
        assert evoreg.evaluate(astronaut, t, TRUTH, mask=form) == evaluation, name


def test_a_uint8_view_is_read_in_place(template):
    # A uint8 mask whose rows are contiguous is passed with its own stride,
    # as an image is: the library reads the view, not its neighbours.
    h, w = template.shape
    wide = np.zeros((h, w + 13), dtype=np.uint8)
    wide[:, 13:] = 1
    t_img, _ = evoreg._image(template, "template")
    m_img, keep = evoreg._mask(wide[:, 13:], t_img)
    assert (m_img.width, m_img.height, m_img.stride) == (w, h, w + 13)
    assert m_img.pixels == wide[:, 13:].ctypes.data
    b_img, keep = evoreg._mask(wide[:, 13:].astype(bool), t_img)
    assert (b_img.width, b_img.height, b_img.stride) == (w, h, w)


def expected_counts(mask, scene_shape, x, y):
    """n_in, n_out at scale 1: the mask's nonzero pixels whose scene pixel
    (x + i, y + j) is inside the scene, and the others."""
    h, w = mask.shape
    j, i = np.mgrid[0:h, 0:w]
    inside = (x + i >= 0) & (x + i < scene_shape[1]) & (y + j >= 0) & (y + j < scene_shape[0])
    counts = mask != 0
    return int(np.count_nonzero(counts & inside)), int(np.count_nonzero(counts & ~inside))


@pytest.mark.parametrize("x,y", [(10, 20), (150, 100), (-20, 200), (200, -30)],
                         ids=["inside", "inside-2", "partly-out-left-bottom",
                              "partly-out-right-top"])
def test_evaluate_counts_the_masks_pixels(astronaut, template, x, y):
    h, w = template.shape
    rng = np.random.default_rng(abs(x) * 1000 + abs(y))
    mask = rng.random((h, w)) < 0.6
    mask[h // 3:h // 2, :] = False                     # and a band left out
    n_in, n_out = expected_counts(mask, astronaut.shape, x, y)
    inside = 0 <= x and x + w <= astronaut.shape[1] and 0 <= y and y + h <= astronaut.shape[0]
    assert (n_out == 0) == inside
    assert n_in + n_out == np.count_nonzero(mask) < h * w
    for objective in ("ssd", "zncc"):
        e = evoreg.evaluate(astronaut, template, (x, y, 1.0), objective=objective, mask=mask)
        assert e.footprint == (w, h)
        assert (e.n_in, e.n_out) == (n_in, n_out)
        # Without the mask every footprint pixel counts.
        plain = evoreg.evaluate(astronaut, template, (x, y, 1.0), objective=objective)
        assert (plain.n_in, plain.n_out) == expected_counts(np.ones((h, w)), astronaut.shape,
                                                            x, y)
    # The SSD error is the mean squared difference over the counting pixels
    # inside the scene, plus the penalty for those outside.
    penalty = 1000.0
    e = evoreg.evaluate(astronaut, template, (x, y, 1.0), objective="ssd", penalty=penalty,
                        mask=mask)
    j, i = np.nonzero(mask)
    sx, sy = x + i, y + j
    keep = (sx >= 0) & (sx < astronaut.shape[1]) & (sy >= 0) & (sy < astronaut.shape[0])
    d = astronaut[sy[keep], sx[keep]].astype(np.float64) - template[j[keep], i[keep]]
    assert e.error == pytest.approx(np.mean(d * d) + penalty * n_out, rel=1e-5)


# ---- Refusals --------------------------------------------------------------------

@pytest.mark.parametrize("shape", [(85, 69), (69, 84), (70, 85), (69 * 85,), (69, 85, 1), ()])
def test_a_mask_of_another_shape_is_a_value_error(template, shape):
    scene = np.zeros((6, 6), dtype=np.uint8)  # the template does not fit: ERR_NO_FIT
    wrong = np.ones(shape, dtype=bool)
    message = rf"mask has shape {re.escape(str(shape))}, the template \(69, 85\)"
    # Refused before the library is called (which would say ERR_NO_FIT).
    for call in (lambda: evoreg.register(scene, template, mask=wrong),
                 lambda: evoreg.register_all(scene, template, mask=wrong),
                 lambda: evoreg.evaluate(scene, template, (0, 0, 1.0), mask=wrong)):
        with pytest.raises(ValueError, match=message):
            call()
    with pytest.raises(evoreg.Error) as info:
        evoreg.register(scene, template, mask=np.ones((69, 85), dtype=bool))
    assert info.value.status == evoreg.ERR_NO_FIT


@pytest.mark.parametrize("empty", [np.zeros((69, 85), dtype=bool),
                                   np.zeros((69, 85), dtype=np.uint8),
                                   np.zeros((69, 85), dtype=np.int64)])
def test_a_mask_that_counts_nothing_is_the_librarys_error(astronaut, template, empty):
    for call in (lambda: evoreg.register(astronaut, template, mask=empty),
                 lambda: evoreg.register_all(astronaut, template, mask=empty),
                 lambda: evoreg.evaluate(astronaut, template, TRUTH, mask=empty)):
        with pytest.raises(evoreg.Error) as info:
            call()
        assert info.value.status == evoreg.ERR_MASK
        assert info.value.name == "EVOREG_ERR_MASK"
    # One counting pixel is a mask.
    one = empty.copy()
    one[30, 40] = 1
    e = evoreg.evaluate(astronaut, template, (0, 0, 1.0), mask=one)
    assert (e.n_in, e.n_out) == (1, 0)


@pytest.mark.parametrize("bad", [np.ones((69, 85), dtype=np.float64),
                                 np.ones((69, 85), dtype=np.float32),
                                 np.full((69, 85), "x"),
                                 np.ones((69, 85), dtype=object)],
                         ids=["float64", "float32", "str", "object"])
def test_a_mask_of_another_dtype_is_a_type_error(astronaut, template, bad):
    with pytest.raises(TypeError, match=r"mask must be an array of bool or integers"):
        evoreg.register(astronaut, template, mask=bad)
    with pytest.raises(TypeError, match=r"\(from list\)"):
        evoreg.evaluate(astronaut, template, TRUTH, mask=[[0.5] * 85] * 69)


@pytest.mark.parametrize("field", ["mask", "mask.pixels", "mask.width", "mask.height",
                                   "mask.stride"])
def test_the_config_field_is_refused(astronaut, template, field):
    mask = np.ones(template.shape, dtype=bool)
    value = mask if field == "mask" else 0
    for kwargs in ({}, {"mask": mask}):
        for call in (evoreg.register, evoreg.register_all):
            with pytest.raises(ValueError, match=rf"config field '{field}' is set by the "
                                                 r"argument mask="):
                call(astronaut, template, config={field: value}, **kwargs)
        with pytest.raises(ValueError, match=r"set by the argument mask="):
            evoreg.evaluate(astronaut, template, TRUTH, config={field: value}, **kwargs)
    assert not [name for name in evoreg.CONFIG_FIELDS if name.split(".")[0] == "mask"]
