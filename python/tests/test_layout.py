import ctypes
import os
import subprocess
import sys

import pytest

import evoreg
from evoreg import _lib
from conftest import PACKAGE_ROOT, REPO


def test_the_loaded_library_matches_every_struct():
    assert _lib.layout_mismatches(_lib.library_layout(evoreg._LIB)) == []
    names = [name for name, _, _ in _lib.declared_fields(_lib.Config)]
    assert "swarm.inertia" in names and "pixel_budget" in names and "swarm" not in names
    assert "pose" in [name for name, _, _ in _lib.declared_fields(_lib.Result)]


def shifted(real, field, by):
    """A layout function that reports `field` of evoreg_config `by` bytes on."""
    def layout(type_name, name):
        st, offset, size = real(type_name, name)
        if type_name == "evoreg_config" and name == field:
            offset += by
        return st, offset, size
    return layout


def test_checker_names_a_field_at_another_offset():
    real = _lib.library_layout(evoreg._LIB)
    problems = _lib.layout_mismatches(shifted(real, "swarm.inertia", 4))
    assert len(problems) == 1
    assert problems[0].startswith("evoreg_config.swarm.inertia: the library has it at offset")


def test_checker_reports_sizes_and_unknown_fields():
    def layout(type_name, name):
        if name is None:
            return 0, 0, 999
        if name == "budget":
            return 16, 0, 0
        return _lib.library_layout(evoreg._LIB)(type_name, name)
    problems = _lib.layout_mismatches(layout, [_lib.Config])
    assert any("evoreg_config: the library's size is 999 bytes" in p for p in problems)
    assert any("evoreg_config.budget: the library has no such field" in p for p in problems)


def swapped_config():
    """evoreg_config with budget and penalty swapped: same size, two fields
    at the wrong offsets."""
    fields = list(_lib.Config._fields_)
    i, j = [k for k, (n, _) in enumerate(fields) if n in ("penalty", "budget")]
    fields[i], fields[j] = fields[j], fields[i]
    return type("Config", (ctypes.Structure,), {"_evoreg_type_": "evoreg_config",
                                                "_fields_": fields})


def test_load_with_a_wrong_struct_raises_import_error_naming_the_field():
    structs = [s for s in _lib.STRUCTS if s is not _lib.Config] + [swapped_config()]
    with pytest.raises(ImportError, match=r"evoreg_config\.penalty: the library has it at "
                                          r"offset 32 \(size 4\), the binding at offset 36"):
        _lib.load(evoreg.library_path, structs)


def test_load_with_a_struct_of_another_size():
    class Pose(ctypes.Structure):
        _evoreg_type_ = "evoreg_pose"
        _fields_ = [("x", ctypes.c_int32), ("y", ctypes.c_int32), ("s", ctypes.c_double)]
    with pytest.raises(ImportError, match=r"evoreg_pose: the library's size is 12 bytes, "
                                          r"the binding's 16.*evoreg_pose\.s"):
        _lib.load(evoreg.library_path, [Pose])


def import_in_subprocess(env_library):
    env = dict(os.environ, EVOREG_LIBRARY=env_library)
    code = "import evoreg; print(evoreg.library_path)"
    return subprocess.run([sys.executable, "-c", code], cwd=PACKAGE_ROOT, env=env,
                          capture_output=True, text=True)


def test_environment_variable_comes_first(tmp_path):
    bad = tmp_path / "libevoreg.so"
    bad.write_bytes(b"not a library")
    p = import_in_subprocess(str(bad))
    assert p.returncode != 0
    assert "ImportError: evoreg: cannot load the library " + str(bad) in p.stderr
    p = import_in_subprocess(evoreg.library_path)
    assert p.returncode == 0 and p.stdout.strip() == evoreg.library_path


def test_the_fixed_point_build_is_refused():
    fixed = os.path.join(REPO, "build", "fixed", "libevoreg-q16.so")
    if not os.path.exists(fixed):
        pytest.skip("no fixed build (make MODE=fixed lib)")
    p = import_in_subprocess(fixed)
    assert p.returncode != 0 and "has no evoreg_layout" in p.stderr


def test_the_package_under_test():
    tree = os.path.join(PACKAGE_ROOT, "evoreg")
    here = os.path.dirname(os.path.abspath(evoreg.__file__))
    if os.environ.get("EVOREG_TEST_INSTALLED") == "1":
        assert here != tree
    else:
        assert here == tree


def test_search_order(monkeypatch, tmp_path):
    bundled = tmp_path / "libevoreg.so"
    monkeypatch.setattr(_lib, "BUNDLED", str(bundled))
    monkeypatch.setattr(_lib.ctypes.util, "find_library",
                        lambda name: "libevoreg.so.0" if name == "evoreg" else None)
    monkeypatch.setenv("EVOREG_LIBRARY", "/somewhere/libevoreg.so")
    assert _lib.find_library() == ("/somewhere/libevoreg.so", "$EVOREG_LIBRARY")
    monkeypatch.setenv("EVOREG_LIBRARY", "")          # empty: as if unset
    assert _lib.find_library() == ("libevoreg.so.0", "system")
    bundled.write_bytes(b"")
    assert _lib.find_library() == (str(bundled), "bundled")
    monkeypatch.delenv("EVOREG_LIBRARY")
    assert _lib.find_library() == (str(bundled), "bundled")
    bundled.unlink()
    monkeypatch.setattr(_lib.ctypes.util, "find_library", lambda name: None)
    with pytest.raises(ImportError, match="libevoreg.so not found: set EVOREG_LIBRARY"):
        _lib.find_library()
