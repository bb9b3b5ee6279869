import numpy as np
import pytest

import evoreg


@pytest.fixture(scope="module")
def big(astronaut):
    # A larger, writable base whose views are not contiguous.
    return np.ascontiguousarray(np.pad(astronaut, ((0, 40), (16, 24)), mode="reflect"))


def template_of(scene):
    return evoreg.resample(np.ascontiguousarray(scene)[30:30 + 60, 40:40 + 80], 56, 42)


def test_row_step_and_column_slice_view_is_passed_without_copy(big):
    view = big[::2, 10:250]
    assert view.strides == (2 * big.shape[1], 1) and not view.flags.c_contiguous
    img, kept = evoreg._image(view, "scene")
    assert kept is view                       # no copy: pointer and stride
    assert img.stride == 2 * big.shape[1] and (img.width, img.height) == (240, view.shape[0])
    assert img.pixels == view.ctypes.data
    copy = np.ascontiguousarray(view)
    tmpl = template_of(view)
    r_view = evoreg.register(view, tmpl)
    assert r_view == evoreg.register(copy, tmpl)
    assert evoreg.distance(56, 42, r_view.pose, (40, 30, 80 / 56)) < 1


def test_strided_template_view(big):
    scene = big[::2, 10:250]
    tmpl = template_of(scene)
    wide = np.zeros((tmpl.shape[0] * 3, tmpl.shape[1] + 13), dtype=np.uint8)
    wide[::3, 5:5 + tmpl.shape[1]] = tmpl
    t_view = wide[::3, 5:5 + tmpl.shape[1]]
    assert evoreg._image(t_view, "template")[1] is t_view
    assert evoreg.register(scene, t_view) == evoreg.register(scene, tmpl)
    assert evoreg.evaluate(scene, t_view, (40, 30, 1.4)) == \
        evoreg.evaluate(scene, tmpl, (40, 30, 1.4))


@pytest.mark.parametrize("make", [
    lambda b: b[:, ::2],                         # column step: strides[1] == 2
    lambda b: b[::-1, :],                        # negative row stride
    lambda b: np.asfortranarray(b[:200, :200]),  # column-major
    lambda b: b[:200, :200].T,                   # transposed view
])
def test_views_whose_rows_are_not_contiguous_are_copied(big, make):
    view = make(big)
    img, kept = evoreg._image(view, "scene")
    assert kept is not view and kept.flags.c_contiguous
    assert np.array_equal(kept, view) and img.stride == view.shape[1]
    tmpl = template_of(view)
    assert evoreg.register(view, tmpl) == evoreg.register(np.ascontiguousarray(view), tmpl)


def test_single_row_and_single_column_views(big):
    row = big[5:6, 3:90]
    assert evoreg._image(row, "x")[1] is row
    col = big[:, 7:8]
    img, kept = evoreg._image(col, "x")
    assert kept is col and img.stride == big.shape[1]
    col_stepped = big[:, 7:8][:, ::3]        # width 1: its column stride is irrelevant
    assert evoreg._image(col_stepped, "x")[1] is col_stepped


def test_resample_of_a_view_equals_resample_of_its_copy(big):
    view = big[1::3, 7:201]
    assert np.array_equal(evoreg.resample(view, 61, 47),
                          evoreg.resample(np.ascontiguousarray(view), 61, 47))
