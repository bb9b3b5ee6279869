"""register_all(): every instance of a template that occurs more than once."""

import numpy as np
import pytest

import evoreg


def _scene_with_copies(astronaut, sizes):
    """The astronaut's 40 x 32 patch at (110, 70) pasted into the astronaut
    turned upside down at each of `sizes` (hundredths, resampled by the
    library's rule), apart; the patch and the copies' (x, y, fw, fh)."""
    patch = np.ascontiguousarray(astronaut[70:102, 110:150])
    scene = np.ascontiguousarray(astronaut[::-1, ::-1])
    copies = []
    for k, size in enumerate(sizes):
        w, h = (40 * size + 50) // 100, (32 * size + 50) // 100
        x, y = 8 + 82 * (k % 3) + 3 * k, 12 + 120 * (k // 3) + 5 * k
        scene[y:y + h, x:x + w] = evoreg.resample(patch, w, h)
        copies.append((x, y, w, h))
    return scene, patch, copies


def _found(copy, results):
    x, y, w, h = copy
    return any(abs(r.pose.x - x) <= 1 and abs(r.pose.y - y) <= 1 and
               abs(r.footprint[0] - w) <= 1 and abs(r.footprint[1] - h) <= 1 for r in results)


def test_finds_every_copy(astronaut):
    scene, patch, copies = _scene_with_copies(astronaut, [90, 120, 75])
    results = evoreg.register_all(scene, patch, matches=3)
    assert len(results) == 3
    assert all(_found(c, results) for c in copies)
    assert all(isinstance(r, evoreg.Result) for r in results)
    # The first is register()'s for the same config (4 candidates, the default).
    assert results[0] == evoreg.register(scene, patch)


def test_matches_beyond_four_raise_the_candidates(astronaut):
    scene, patch, copies = _scene_with_copies(astronaut, [90, 120, 75, 135, 105])
    results = evoreg.register_all(scene, patch, matches=5)
    assert len(results) == 5 and all(_found(c, results) for c in copies)
    assert results[0] == evoreg.register(scene, patch, config={"pyramid.candidates": 5})


def test_min_score_ends_the_list(astronaut):
    scene, patch, _ = _scene_with_copies(astronaut, [90, 120])
    everything = evoreg.register_all(scene, patch, matches=6, min_score=-1)
    assert len(everything) > 2
    copies = evoreg.register_all(scene, patch, matches=6, min_score=0.95)
    assert copies == everything[:len(copies)]
    assert all(r.verdict.score >= 0.95 for r in copies)
    assert len(copies) == 2


def test_bad_arguments(astronaut):
    scene, patch, _ = _scene_with_copies(astronaut, [90])
    for bad in (0, 17):
        with pytest.raises(ValueError):
            evoreg.register_all(scene, patch, matches=bad)
    with pytest.raises(TypeError):
        evoreg.register_all(scene, patch, matches=2.0)
    with pytest.raises(evoreg.Error) as e:
        evoreg.register_all(scene, patch, matches=2, min_score=1.5)
    assert e.value.name == "EVOREG_ERR_CONFIG"
    with pytest.raises(ValueError):
        evoreg.register_all(scene, patch, min_score=0.5, config={"min_score": 0.5})
