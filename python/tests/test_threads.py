import threading
import time

import evoreg
from conftest import TRUTH

# About 0.3 s of library work: long enough to see the threads overlap.
# The exhaustive with the SSD objective (its lower bounds prune; ZNCC has none).
HEAVY = dict(method="exhaustive", budget=100000, objective="ssd")


def test_two_threads_match_sequential_results(astronaut, template):
    other = evoreg.resample(astronaut[100:100 + 120, 20:20 + 100], 50, 60)
    jobs = [(template, HEAVY), (other, dict(method="swarm", budget=3000, seed=5))]
    sequential = [evoreg.register(astronaut, t, **kw) for t, kw in jobs]
    results = [None, None]

    def run(i):
        t, kw = jobs[i]
        results[i] = evoreg.register(astronaut, t, **kw)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == sequential
    assert evoreg.distance(85, 69, results[0].pose, TRUTH) < 1


def longest_stall_during_a_registration(astronaut, template):
    """(the longest this thread went without running Python while another
    thread registered, the registration's duration)."""
    looping, done = threading.Event(), threading.Event()
    spans = []

    def run():
        looping.wait()
        t0 = time.perf_counter()
        evoreg.register(astronaut, template, **HEAVY)
        spans.append(time.perf_counter() - t0)
        done.set()

    worker = threading.Thread(target=run)
    last = time.perf_counter()
    worker.start()
    longest = 0.0
    while not done.is_set():
        looping.set()
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
    longest = max(longest, time.perf_counter() - last)
    worker.join()
    return longest, spans[0]


def test_the_gil_is_released_during_a_registration(astronaut, template):
    # While a thread is inside evoreg_register, this thread keeps running
    # Python: had the call kept the GIL (as with ctypes.PyDLL, checked), this
    # thread would stall for the whole call, every time. Three tries, so that
    # a busy machine's scheduling does not fail it.
    tries = []
    for _ in range(3):
        stall, span = longest_stall_during_a_registration(astronaut, template)
        assert span > 0.05, "too little work to tell"
        tries.append((stall, span))
        if stall < span / 2:
            return
    raise AssertionError(f"this thread stalled through the registration: {tries}")


def test_callbacks_from_two_threads(astronaut, template):
    counts = {}

    def counter(name):
        def progress(evaluations, best_error, best_pose):
            counts[name] = counts.get(name, 0) + 1
            return False
        return progress

    results = {}

    def run(name):
        results[name] = evoreg.register(astronaut, template, "swarm", budget=2000,
                                        progress=counter(name))

    threads = [threading.Thread(target=run, args=(n,)) for n in ("a", "b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results["a"] == results["b"]
    assert counts["a"] == counts["b"] > 0
