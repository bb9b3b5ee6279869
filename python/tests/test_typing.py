"""Type hints shipped (PEP 561): py.typed beside the package, listed by
setup.py, annotations that resolve, and mypy (where installed) checking a
client with them, strictly."""

import inspect
import os
import subprocess
import sys
import typing

import pytest

import evoreg
from conftest import PACKAGE_ROOT

INSTALLED = os.environ.get("EVOREG_TEST_INSTALLED") == "1"

CLIENT = '''
import numpy as np
import numpy.typing as npt
import evoreg

scene: npt.NDArray[np.uint8] = np.zeros((64, 64), dtype=np.uint8)
tmpl = scene[:10, :10]
r: evoreg.Result = evoreg.register(scene, tmpl, bounds=evoreg.Bounds(0, 0, 9, 9))
x: int = r.pose.x
angle: typing.Optional[float] = r.pose.angle
status: int = evoreg.ERR_CONFIG + evoreg.STOP_BUDGET
gray: npt.NDArray[np.uint8] = evoreg.to_gray(np.zeros((4, 4, 3), dtype=np.uint8))
matches: typing.List[evoreg.Result] = evoreg.register_all(scene, tmpl, matches=2, mask=False)
e: float = evoreg.evaluate(scene, tmpl, (1, 2, 1.0), angle=3.0).error
if r.run is not None:
    workspace: int = r.run.workspace
evoreg.register(scene, tmpl, progress=lambda n, err, pose: n > 3,
                bounds={"x_min": 0, "y_min": 0, "x_max": 1, "y_max": 1})
Old = typing.NamedTuple("Old", [("x_min", int), ("x_max", int), ("y_min", int), ("y_max", int)])
evoreg.register(scene, tmpl, bounds=Old(0, 9, 0, 9))
'''


def test_py_typed_is_beside_the_package():
    assert os.path.isfile(os.path.join(os.path.dirname(evoreg.__file__), "py.typed"))


@pytest.mark.skipif(INSTALLED, reason="the installed package: py.typed checked above")
def test_setup_ships_py_typed(tmp_path):
    subprocess.run([sys.executable, "setup.py", "-q", "egg_info", "--egg-base", str(tmp_path)],
                   cwd=PACKAGE_ROOT, check=True, capture_output=True)
    sources = (tmp_path / "evoreg.egg-info" / "SOURCES.txt").read_text().split()
    assert "evoreg/py.typed" in sources


def test_every_public_callable_is_annotated():
    for name in evoreg.__all__:
        thing = getattr(evoreg, name)
        if inspect.isfunction(thing):
            hints = typing.get_type_hints(thing)
            assert "return" in hints, name
    for cls in (evoreg.Result, evoreg.Run, evoreg.Verdict, evoreg.Evaluation, evoreg.Bounds):
        assert typing.get_type_hints(cls)
    assert typing.get_type_hints(evoreg.register)["bounds"] == typing.Optional[evoreg.BoundsLike]


def mypy(tmp_path, source):
    pytest.importorskip("mypy")
    client = tmp_path / "client.py"
    client.write_text("import typing\n" + source)
    env = dict(os.environ)
    if not INSTALLED:
        env["MYPYPATH"] = PACKAGE_ROOT
    return subprocess.run([sys.executable, "-m", "mypy", "--strict", "--no-error-summary",
                           "--cache-dir", str(tmp_path / "cache"), str(client)],
                          capture_output=True, text=True, env=env, timeout=300)


def test_mypy_passes_a_strict_client(tmp_path):
    done = mypy(tmp_path, CLIENT)
    assert done.returncode == 0, done.stdout + done.stderr


def test_mypy_catches_a_wrong_argument(tmp_path):
    done = mypy(tmp_path, CLIENT + 'evoreg.register(scene, tmpl, budget="many")\n'
                + "evoreg.register(scene, tmpl, bounds=(0, 0, 9, 9))\n")
    assert done.returncode == 1
    assert 'Argument "budget" to "register"' in done.stdout
    assert 'Argument "bounds" to "register"' in done.stdout
