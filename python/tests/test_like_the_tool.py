"""The package against the tool `evoreg` on the same files: a colour PNG's
gray, a PNG template's alpha as the mask, --bounds X0,Y0,X1,Y1, and a
Result's repr line for line the text `evoreg register` prints. Skipped
where the tool is not built (make python-test builds it)."""

import os

import numpy as np
import pytest

import evoreg
import pngfile
from conftest import ASTRONAUT, CROP, HOSTILE, hidden_band


def tools_gray(tool, path, tmp_path):
    """The gray the tool reads of `path`: its synth's region of the whole
    image at scale 1 (resampling to the same size is the identity)."""
    height, width = pngfile.read(path).shape[:2]
    out = tmp_path / "gray.png"
    tool("synth", path, "--crop", f"0,0,{width},{height}", "--upscale", 1, "-o", out)
    return pngfile.read_gray8(out)


@pytest.mark.parametrize("name", ["rgb8.png", "rgba8.png", "split_idat.png",
                                  "gray_alpha8.png", "gray8.png"])
def test_a_pngs_gray_is_the_tools(tool, tmp_path, name):
    path = os.path.join(HOSTILE, name)
    assert np.array_equal(evoreg.to_gray(pngfile.read(path)), tools_gray(tool, path, tmp_path))


def test_a_coloured_photo_is_the_tools_gray(tool, tmp_path, colour_case):
    scene, tmpl = colour_case
    path = tmp_path / "scene.png"
    pngfile.write(path, scene)
    assert np.array_equal(evoreg.to_gray(scene), tools_gray(tool, path, tmp_path))


def same_text(tool_out, result):
    assert repr(result).splitlines() == tool_out.splitlines()
    assert str(result) == repr(result)


@pytest.fixture(scope="module")
def gray_files(tool, tmp_path_factory):
    """(scene path, template path, scene, template): the astronaut and the
    tool's own template of its crop (synth), as files and arrays."""
    folder = tmp_path_factory.mktemp("gray")
    tmpl = folder / "template.png"
    y, x = CROP[0].start, CROP[1].start
    tool("synth", ASTRONAUT, "--crop", f"{x},{y},170,138", "--upscale", 0.5, "-o", tmpl)
    return ASTRONAUT, tmpl, pngfile.read_gray8(ASTRONAUT), pngfile.read_gray8(tmpl)


CASES = {
    "defaults": ([], {}),
    "any turn": (["--angles", "-180,180"], {"angles": (-180, 180)}),
    "bounds in the tool's order": (
        ["--method", "exhaustive", "--bounds", "70,50,90,70", "--scale-min", 1.9,
         "--scale-max", 2.1, "--budget", 100000],
        # The tool's exhaustive has no pixel budget by default.
        {"method": "exhaustive", "bounds": evoreg.Bounds(70, 50, 90, 70), "scale_min": 1.9,
         "scale_max": 2.1, "budget": 100000, "pixel_budget": 0}),
    "swarm, no pixel budget": (["--method", "swarm", "--seed", 3, "--pixel-budget", 0],
                               {"method": "swarm", "seed": 3, "pixel_budget": 0}),
    "simplex's grid, a proof": (
        ["--method", "simplex", "--preprocess", "grid", "--objective", "ssd", "--certify"],
        {"method": "simplex", "preprocess": "grid", "objective": "ssd",
         "config": {"certify": 1}}),
    "stopped by the budget": (["--method", "annealing", "--budget", 5],
                              {"method": "annealing", "budget": 5}),
    "nothing evaluated": (["--pixel-budget", 1000], {"pixel_budget": 1000}),
    "a workspace limit": (["--workspace-limit", 10**7], {"config": {"workspace_limit": 10**7}}),
}


@pytest.mark.parametrize("case", CASES)
def test_a_results_repr_is_the_tools_text(tool, gray_files, case):
    scene_path, tmpl_path, scene, tmpl = gray_files
    args, kwargs = CASES[case]
    _, out = tool("register", scene_path, tmpl_path, *args)
    same_text(out, evoreg.register(scene, tmpl, **kwargs))


def test_every_match_as_the_tool_lists_them(tool, gray_files):
    scene_path, tmpl_path, scene, tmpl = gray_files
    _, out = tool("register", scene_path, tmpl_path, "--matches", 3)
    lines = out.splitlines()
    matches = evoreg.register_all(scene, tmpl, matches=3)
    first = repr(matches[0]).splitlines()
    assert lines[:len(first)] == first
    assert lines[len(first)].startswith(f"matches: {len(matches)} of 3 asked")
    for k, m in enumerate(matches):
        verdict = "reliable" if m.verdict.reliable else "not reliable"
        assert lines[len(first) + 1 + k] == (f"match {k + 1}: {repr(m).splitlines()[0]}, "
                                             f"score {m.verdict.score:.4f}, {verdict}")


def test_colour_files_and_a_templates_alpha_as_the_tool_reads_them(tool, tmp_path,
                                                                   colour_case):
    scene, tmpl = colour_case
    rgba = hidden_band(tmpl)
    scene_path, tmpl_path = tmp_path / "scene.png", tmp_path / "template.png"
    pngfile.write(scene_path, scene)
    pngfile.write(tmpl_path, rgba)
    _, out = tool("register", scene_path, tmpl_path)
    r = evoreg.register(scene, rgba)
    assert r.run.mask == "alpha" and "mask alpha" in out
    same_text(out, r)
    _, out = tool("register", scene_path, tmpl_path, "--no-mask")
    same_text(out, evoreg.register(scene, rgba, mask=False))
