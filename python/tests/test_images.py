"""The arrays people have: gray, gray and alpha, RGB and RGBA uint8 arrays
and PIL-like images, made gray by the tool's rule, a template's alpha its
mask. (test_like_the_tool.py holds them to the tool itself.)"""

import os

import numpy as np
import pytest

import evoreg
import pngfile
from conftest import HOSTILE, TRUTH, hidden_band


def gray_by_the_rule(rgb):
    """(77 R + 150 G + 29 B) >> 8 pixel by pixel, in Python integers."""
    return np.array([[(77 * int(p[0]) + 150 * int(p[1]) + 29 * int(p[2])) >> 8 for p in row]
                     for row in rgb], dtype=np.uint8)


# ---- to_gray ---------------------------------------------------------------------

@pytest.mark.parametrize("name", ["rgb8.png", "rgba8.png", "split_idat.png"])
def test_colour_pngs_are_gray_by_the_tools_rule(name):
    rgb = pngfile.read(os.path.join(HOSTILE, name))
    assert rgb.ndim == 3 and rgb.shape[2] in (3, 4)
    gray = evoreg.to_gray(rgb)
    assert gray.dtype == np.uint8 and gray.shape == rgb.shape[:2]
    assert np.array_equal(gray, gray_by_the_rule(rgb))


def test_the_rule_at_its_edges():
    # Weights 77 + 150 + 29 = 256: white stays 255, truncation, not rounding.
    px = np.array([[[255, 255, 255], [0, 0, 0], [255, 0, 0], [0, 255, 0], [0, 0, 255],
                    [1, 1, 1], [10, 20, 30], [254, 255, 255]]], dtype=np.uint8)
    assert evoreg.to_gray(px).tolist() == [[255, 0, 76, 149, 28, 1, 18, 254]]
    assert evoreg.GRAY_WEIGHTS == (77, 150, 29) and evoreg.GRAY_SHIFT == 8
    # Every value of one channel, the others 0 and 255.
    v = np.arange(256, dtype=np.uint8)
    for k, w in enumerate(evoreg.GRAY_WEIGHTS):
        for other in (0, 255):
            rgb = np.full((1, 256, 3), other, dtype=np.uint8)
            rgb[0, :, k] = v
            want = (w * v.astype(int) + (256 - w) * other) >> 8
            assert evoreg.to_gray(rgb)[0].tolist() == want.tolist()


def test_gray_shapes():
    g = np.arange(12, dtype=np.uint8).reshape(3, 4)
    assert evoreg.to_gray(g) is g                               # no copy
    assert np.array_equal(evoreg.to_gray(g[:, :, None]), g)     # (H, W, 1)
    la = np.dstack([g, np.full_like(g, 200)])                   # (H, W, 2): gray, alpha
    assert np.array_equal(evoreg.to_gray(la), g)
    rgb = np.dstack([g, g, g])
    assert np.array_equal(evoreg.to_gray(rgb), g)
    assert np.array_equal(evoreg.to_gray(np.dstack([rgb, np.zeros_like(g)])), g)
    assert np.array_equal(evoreg.to_gray(memoryview(g)), g)     # any uint8 array-like


def test_a_memory_mapped_array_is_an_array(tmp_path, colour_case):
    # np.memmap has a mode ("r+", "c") too: it is an array, not a PIL image.
    scene, tmpl = colour_case
    mapped = np.memmap(tmp_path / "scene.raw", dtype=np.uint8, mode="w+", shape=scene.shape)
    mapped[...] = scene
    assert evoreg.register(mapped, tmpl) == evoreg.register(scene, tmpl)


def test_to_gray_refuses_what_register_refuses():
    with pytest.raises(ValueError, match=r"image must be 2-D .* got 3-D shape \(3, 4, 5\)"):
        evoreg.to_gray(np.zeros((3, 4, 5), dtype=np.uint8))
    with pytest.raises(TypeError, match="image must be an array of dtype uint8, got dtype"):
        evoreg.to_gray(np.zeros((3, 4, 3), dtype=np.uint16))


# ---- Colour in register() and evaluate() ------------------------------------------

def test_a_colour_scene_and_template_register_as_their_grays(colour_case):
    scene, tmpl = colour_case
    r = evoreg.register(scene, tmpl)
    assert r == evoreg.register(evoreg.to_gray(scene), evoreg.to_gray(tmpl))
    assert evoreg.distance(85, 69, r.pose, TRUTH) < 1 and r.verdict.reliable
    assert r.run.mask == "none"
    assert (evoreg.evaluate(scene, tmpl, TRUTH)
            == evoreg.evaluate(evoreg.to_gray(scene), evoreg.to_gray(tmpl), TRUTH))


def test_a_scenes_alpha_is_not_read(colour_case):
    scene, tmpl = colour_case
    alpha = np.zeros(scene.shape[:2], dtype=np.uint8)
    rgba = np.dstack([scene, alpha])
    r = evoreg.register(rgba, tmpl)
    assert r == evoreg.register(scene, tmpl) and r.run.mask == "none"


def test_a_templates_alpha_is_its_mask(colour_case):
    scene, tmpl = colour_case
    rgba = hidden_band(tmpl)
    r = evoreg.register(scene, rgba)
    as_mask = evoreg.register(scene, evoreg.to_gray(rgba), mask=rgba[..., 3])
    assert r == as_mask and r.run.mask == "alpha" and as_mask.run.mask == "array"
    assert evoreg.distance(85, 69, r.pose, TRUTH) < 1 and r.verdict.reliable
    # mask=False: every pixel counts, the alpha ignored (the tool's --no-mask).
    plain = evoreg.register(scene, rgba, mask=False)
    assert plain == evoreg.register(scene, evoreg.to_gray(rgba)) and plain.run.mask == "none"
    assert plain.verdict.score < r.verdict.score
    # A mask given wins over the alpha.
    every = np.ones(tmpl.shape[:2], dtype=bool)
    assert evoreg.register(scene, rgba, mask=every) == plain
    # evaluate() takes the alpha alike.
    assert (evoreg.evaluate(scene, rgba, TRUTH)
            == evoreg.evaluate(scene, evoreg.to_gray(rgba), TRUTH, mask=rgba[..., 3]))
    assert evoreg.evaluate(scene, rgba, TRUTH, mask=False) == evoreg.evaluate(
        scene, evoreg.to_gray(rgba), TRUTH)


def test_gray_and_alpha_take_the_alpha_too(astronaut, template):
    la = np.dstack([template, np.full(template.shape, 255, dtype=np.uint8)])
    la[:, 60:, 1] = 0
    mask = la[..., 1] != 0
    r = evoreg.register(astronaut, la)
    assert r == evoreg.register(astronaut, template, mask=mask) and r.run.mask == "alpha"


def test_an_opaque_alpha_gives_the_results_of_none(colour_case):
    scene, tmpl = colour_case
    opaque = np.dstack([tmpl, np.full(tmpl.shape[:2], 1, dtype=np.uint8)])
    assert evoreg.register(scene, opaque) == evoreg.register(scene, tmpl)


def test_a_transparent_template_is_the_librarys_mask_error(colour_case):
    scene, tmpl = colour_case
    clear = np.dstack([tmpl, np.zeros(tmpl.shape[:2], dtype=np.uint8)])
    with pytest.raises(evoreg.Error) as e:
        evoreg.register(scene, clear)
    assert e.value.status == evoreg.ERR_MASK
    assert evoreg.register(scene, clear, mask=False) == evoreg.register(scene, tmpl)


def test_mask_true_means_nothing(colour_case):
    scene, tmpl = colour_case
    with pytest.raises(TypeError, match="mask=True means nothing"):
        evoreg.register(scene, tmpl, mask=True)


def test_resample_takes_gray_only():
    rgb = np.zeros((4, 4, 3), dtype=np.uint8)
    with pytest.raises(ValueError, match=r"evoreg.to_gray\(\) makes a colour image gray"):
        evoreg.resample(rgb, 2, 2)


# ---- PIL-like images ----------------------------------------------------------------

class FakePIL:
    """What numpy sees of a PIL image: __array_interface__ (a property, as
    PIL's is), a mode and an info dict; no __array__."""

    def __init__(self, array, mode, info=None):
        self._array = np.ascontiguousarray(array)
        self.mode = mode
        self.info = info or {}

    @property
    def __array_interface__(self):
        return self._array.__array_interface__


def test_a_pil_like_image_registers_as_its_array(colour_case):
    scene, tmpl = colour_case
    rgba = hidden_band(tmpl)
    r = evoreg.register(FakePIL(scene, "RGB"), FakePIL(rgba, "RGBA"))
    assert r == evoreg.register(scene, rgba) and r.run.mask == "alpha"
    gray = FakePIL(evoreg.to_gray(scene), "L")
    assert evoreg.register(gray, tmpl) == evoreg.register(scene, tmpl)
    la = FakePIL(np.dstack([evoreg.to_gray(rgba), rgba[..., 3]]), "LA")
    assert evoreg.register(scene, la) == r
    assert np.array_equal(evoreg.to_gray(FakePIL(scene, "RGB")), evoreg.to_gray(scene))


@pytest.mark.parametrize("mode, shape", [("P", (5, 6)), ("PA", (5, 6, 2)),
                                         ("CMYK", (5, 6, 4)), ("YCbCr", (5, 6, 3)),
                                         ("RGBX", (5, 6, 4)), ("RGBa", (5, 6, 4)),
                                         ("1", (5, 6)), ("I;16", (5, 6))])
def test_pil_modes_whose_array_is_no_gray_or_rgb_are_refused(mode, shape):
    image = FakePIL(np.zeros(shape, dtype=np.uint8), mode)
    with pytest.raises(TypeError, match=rf"template is an image of mode '{mode}', whose array "
                                        r"is not gray.*convert it first"):
        evoreg.register(np.zeros((40, 40), dtype=np.uint8), image)


def test_a_pil_templates_unseen_transparency_is_refused(colour_case):
    scene, tmpl = colour_case
    # A gray PNG with a tRNS colour: PIL keeps the transparency beside the
    # array; the tool would take it as the mask.
    gray = FakePIL(evoreg.to_gray(tmpl), "L", {"transparency": 16})
    with pytest.raises(ValueError, match=r"has a transparent colour .*convert\('LA'\)"):
        evoreg.register(scene, gray)
    assert evoreg.register(scene, gray, mask=False) == evoreg.register(scene, tmpl)
    # As the scene it does not matter: a scene's alpha is not read.
    assert evoreg.register(gray, evoreg.to_gray(tmpl)).run.mask == "none"


def test_a_real_pil_image(colour_case):
    Image = pytest.importorskip("PIL.Image")
    scene, tmpl = colour_case
    rgba = hidden_band(tmpl)
    r = evoreg.register(Image.fromarray(scene), Image.fromarray(rgba, "RGBA"))
    assert r == evoreg.register(scene, rgba) and r.run.mask == "alpha"
    assert np.array_equal(evoreg.to_gray(Image.fromarray(scene)), evoreg.to_gray(scene))
    with pytest.raises(TypeError, match="mode 'P'"):
        evoreg.register(scene, Image.fromarray(rgba).convert("P"))
