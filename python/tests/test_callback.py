import pytest

import evoreg


def test_callback_sees_the_progress(astronaut, template):
    calls = []

    def progress(evaluations, best_error, best_pose):
        calls.append((evaluations, best_error, best_pose))
        return False

    r = evoreg.register(astronaut, template, progress=progress)
    assert r == evoreg.register(astronaut, template)   # watching changes nothing
    assert len(calls) > 1
    evaluations = [c[0] for c in calls]
    assert evaluations == sorted(evaluations) and evaluations[-1] <= r.evaluations
    assert all(isinstance(c[0], int) and isinstance(c[1], float) for c in calls)
    assert all(isinstance(c[2], evoreg.Pose) for c in calls)
    errors = [c[1] for c in calls if c[0] > 0]
    assert errors == sorted(errors, reverse=True)       # the best so far only improves
    assert calls[-1][2] == r.pose or calls[-1][1] >= r.error


def test_callback_that_stops(astronaut, template):
    seen = []

    def progress(evaluations, best_error, best_pose):
        seen.append(evaluations)
        return evaluations >= 10

    r = evoreg.register(astronaut, template, "swarm", progress=progress)
    assert r.stop == evoreg.STOP_CALLBACK and r.stop_name == "callback"
    assert r.stop_text == "the progress callback asked to stop"
    assert 10 <= r.evaluations <= 11 and seen[-1] >= 10
    assert r.verdict.settled is False and r.verdict.reliable is False


def test_callback_that_stops_before_any_evaluation(astronaut, template):
    r = evoreg.register(astronaut, template, progress=lambda *a: True)
    assert r.stop_name == "callback" and r.evaluations == 0


class Interrupt(BaseException):
    """Not an Exception: the binding must pass on BaseExceptions too."""


@pytest.mark.parametrize("exc", [ValueError("bad callback"), Interrupt("stop now")])
def test_exception_in_callback_stops_the_run_and_is_reraised(astronaut, template, exc, capfd):
    calls = []

    def progress(evaluations, best_error, best_pose):
        calls.append(evaluations)
        if evaluations >= 3:
            raise exc
        return False

    with pytest.raises(type(exc), match=str(exc)) as info:
        evoreg.register(astronaut, template, "swarm", progress=progress)
    assert info.value is exc
    assert calls[-1] >= 3 and calls.count(calls[-1]) == 1  # not called again after it
    assert len(calls) == len([c for c in calls if c < 3]) + 1
    # Not swallowed by ctypes either ("Exception ignored on calling ctypes callback").
    assert capfd.readouterr().err == ""
    # The traceback reaches into the callback.
    assert info.traceback[-1].name == "progress"


def test_callback_with_a_truthiness_that_raises(astronaut, template):
    import numpy as np

    with pytest.raises(ValueError, match="truth value of an array"):
        evoreg.register(astronaut, template, progress=lambda *a: np.array([1, 2]))
