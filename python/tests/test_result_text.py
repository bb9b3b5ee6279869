"""A Result's repr: the text `evoreg register` prints (test_like_the_tool.py
compares it with the tool's own), and the Run it is told from."""

import dataclasses
import os
import re

import numpy as np
import pytest

import evoreg
from conftest import HEADER


def test_the_lines_of_a_run(astronaut, template):
    r = evoreg.register(astronaut, template)
    lines = repr(r).splitlines()
    assert str(r) == repr(r) and len(lines) == 5
    assert lines[0] == "x=80 y=60 s=2 footprint 170x138 centre (165.0, 129.0) error " \
                       f"{r.error:.6g}"
    assert lines[1] == (f"verdict: reliable, score {r.verdict.score:.4f}, rival "
                        f"{r.verdict.rival_score:.4f}, settled (thresholds: score >= 0.8, "
                        "1 - rival >= 2 (1 - score), settled)")
    assert lines[2] == (f"auto (pyramid, objective zncc): {r.evaluations} evaluations at full "
                        f"resolution (budget {r.run.budget}) and {r.preprocess_evaluations} "
                        f"coarse; {r.stop_text}")
    assert lines[3] == (f"pixel comparisons: {r.pixel_comparisons}, "
                        f"{r.preprocess_pixel_comparisons} of them coarse (budget "
                        f"{r.run.pixel_budget})")
    assert lines[4] == f"workspace: {r.run.workspace} bytes (no limit)"


def test_the_run_says_what_was_given(astronaut, template):
    mask = np.ones(template.shape, dtype=bool)
    mask[:, 60:] = False
    r = evoreg.register(astronaut, template, "swarm", budget=321, pixel_budget=0, mask=mask,
                        angles=(-10, 20), config={"workspace_limit": 10**8})
    assert r.run == evoreg.Run(preprocess="pyramid", budget=321, pixel_budget=0,
                               angles=(-10.0, 20.0), mask="array", certify=False,
                               workspace=r.run.workspace, workspace_limit=10**8)
    lines = repr(r).splitlines()
    assert re.fullmatch(r"x=\d+ y=\d+ s=\S+ angle=\S+ footprint \d+x\d+ centre .*", lines[0])
    assert lines[2].startswith("swarm (pyramid, objective zncc, mask array, angles -10,20): ")
    assert "(budget 321)" in lines[2] and lines[3].endswith("(no budget)")
    assert lines[4] == f"workspace: {r.run.workspace} bytes (limit 100000000)"
    # The pre-processing that ran, by the method's traits: exhaustive none, a
    # simplex with the grid asked for the grid.
    r = evoreg.register(astronaut, template, "exhaustive", scale_min=1.95, scale_max=2.05,
                        bounds=evoreg.Bounds(75, 55, 85, 65), budget=10**6)
    assert r.run.preprocess == "none" and "proof: certified" in repr(r)
    r = evoreg.register(astronaut, template, "simplex", preprocess="grid")
    assert r.run.preprocess == "grid" and r.run.certify is False


def test_a_proof_asked_for(astronaut, template):
    r = evoreg.register(astronaut, template, objective="ssd", budget=3,
                        config={"certify": 1})
    assert r.run.certify and not r.certified
    assert "proof: not finished within the budget" in repr(r).splitlines()


def test_results_compare_by_what_they_found(astronaut, template):
    # The Run is not compared: an all-nonzero mask finds what none finds.
    every = np.ones(template.shape, dtype=np.uint8)
    a = evoreg.register(astronaut, template)
    b = evoreg.register(astronaut, template, mask=every)
    assert a == b and a.run.mask == "none" and b.run.mask == "array"


def test_a_result_without_its_run(astronaut, template):
    r = dataclasses.replace(evoreg.register(astronaut, template), run=None)
    lines = repr(r).splitlines()
    assert len(lines) == 4
    assert lines[2].startswith("auto (objective zncc): ") and "budget" not in lines[2]
    assert lines[3].endswith("of them coarse")


def test_nothing_evaluated_and_no_rival(astronaut, template):
    r = evoreg.register(astronaut, template, pixel_budget=1000)
    lines = repr(r).splitlines()
    assert lines[0] == "no pose: nothing was evaluated at full resolution"
    assert lines[1].startswith("verdict: not reliable, score 0.0000, rival none, not settled")


def test_the_thresholds_are_the_headers():
    if not os.path.exists(HEADER):
        pytest.skip(f"{HEADER} not found")
    text = open(HEADER).read()
    for name, value in (("RELIABLE_SCORE", evoreg.RELIABLE_SCORE),
                        ("RELIABLE_RIVAL_RATIO", evoreg.RELIABLE_RIVAL_RATIO)):
        assert float(re.search(rf"#define EVOREG_{name} (\S+)", text).group(1)) == value
