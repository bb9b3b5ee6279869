"""The ctypes side of the binding: finding and loading libevoreg.so, the
Python copies of the public structs of include/evoreg.h, their check against
the loaded library's evoreg_layout(), and the functions' prototypes.

Only the float build is bound (evoreg_real and evoreg_error are float); the
Q16.16 build exports evoreg_q16_* and so fails the load with ImportError.
"""

import ctypes
import ctypes.util
import os
from typing import Any, Callable, List, Optional, Sequence, Tuple

# layout(type, field) -> (status, offset, size); field None: the struct itself.
Layout = Callable[[str, Optional[str]], Tuple[int, int, int]]

ENV_VAR = "EVOREG_LIBRARY"
BUNDLED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "libevoreg.so")

c_real = ctypes.c_float   # evoreg_real, float build
c_error = ctypes.c_float  # evoreg_error, float build
c_enum = ctypes.c_int32   # every evoreg enum: any int is a value of the type


# ---- The public structs, as include/evoreg.h declares them ---------------
# A class with _evoreg_type_ is a public struct that evoreg_layout() knows by
# that name; the nested config structs have none: their fields are checked
# as "simplex.starts" and so on within evoreg_config.

class Image(ctypes.Structure):
    _evoreg_type_ = "evoreg_image"
    _fields_ = [("pixels", ctypes.c_void_p),
                ("width", ctypes.c_int32),
                ("height", ctypes.c_int32),
                ("stride", ctypes.c_size_t)]


class Pose(ctypes.Structure):
    _evoreg_type_ = "evoreg_pose"
    _fields_ = [("x", ctypes.c_int32),
                ("y", ctypes.c_int32),
                ("s", c_real)]


class TurnedPose(ctypes.Structure):
    """evoreg_turned_pose: a pose with rotation, angle in degrees (the
    footprint turned about its centre, clockwise on screen for positive
    angles); evoreg_evaluate_turned() takes it by value."""
    _evoreg_type_ = "evoreg_turned_pose"
    _fields_ = [("x", ctypes.c_int32),
                ("y", ctypes.c_int32),
                ("s", c_real),
                ("angle", c_real)]


class Progress(ctypes.Structure):
    _evoreg_type_ = "evoreg_progress"
    _fields_ = [("evaluations", ctypes.c_uint32),
                ("best_error", c_error),
                ("best_pose", Pose),
                ("best_angle", c_real)]


# int (*)(void *user, const evoreg_progress *progress)
ProgressFn = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.POINTER(Progress))


class SimplexConfig(ctypes.Structure):
    _fields_ = [("preprocess_factor", ctypes.c_uint32),
                ("preprocess_scales", ctypes.c_uint32),
                ("starts", ctypes.c_uint32),
                ("tolerance_s", c_real)]


class AnnealingConfig(ctypes.Structure):
    _fields_ = [("t_start", c_real),
                ("t_end", c_real),
                ("stall_iterations", ctypes.c_uint32),
                ("restart", c_enum),
                ("initial_step", c_real)]


class GeneticConfig(ctypes.Structure):
    _fields_ = [("population", ctypes.c_uint32),
                ("crossovers", ctypes.c_uint32),
                ("mutations", ctypes.c_uint32),
                ("q", c_real),
                ("shape", ctypes.c_uint32)]


class SwarmConfig(ctypes.Structure):
    _fields_ = [("size", ctypes.c_uint32),
                ("neighbours", ctypes.c_uint32),
                ("inertia", c_real),
                ("c_personal", c_real),
                ("c_neighbour", c_real),
                ("random_factors", ctypes.c_int32),
                ("initial_velocity", c_real),
                ("tolerance_s", c_real)]


class PyramidConfig(ctypes.Structure):
    _fields_ = [("min_side", ctypes.c_uint32),
                ("candidates", ctypes.c_uint32)]


class Config(ctypes.Structure):
    _evoreg_type_ = "evoreg_config"
    _fields_ = [("size", ctypes.c_uint32),
                ("method", c_enum),
                ("x_min", ctypes.c_int32),
                ("x_max", ctypes.c_int32),
                ("y_min", ctypes.c_int32),
                ("y_max", ctypes.c_int32),
                ("s_min", c_real),
                ("s_max", c_real),
                ("penalty", c_real),
                ("budget", ctypes.c_uint32),
                ("seed", ctypes.c_uint64),
                ("cache_slots", ctypes.c_uint32),
                ("grid_stride", ctypes.c_int32),
                ("scale_step", c_real),
                ("simplex", SimplexConfig),
                ("annealing", AnnealingConfig),
                ("genetic", GeneticConfig),
                ("swarm", SwarmConfig),
                ("progress", ProgressFn),
                ("progress_user", ctypes.c_void_p),
                ("preprocess", c_enum),
                ("pyramid", PyramidConfig),
                ("pixel_budget", ctypes.c_uint64),
                ("workspace_limit", ctypes.c_uint64),
                ("certify", ctypes.c_int32),
                ("objective", c_enum),
                ("min_score", c_real),
                ("mask", Image),
                ("angle_min", c_real),
                ("angle_max", c_real)]


class Evaluation(ctypes.Structure):
    _evoreg_type_ = "evoreg_evaluation"
    _fields_ = [("error", c_error),
                ("fw", ctypes.c_int32),
                ("fh", ctypes.c_int32),
                ("n_in", ctypes.c_uint64),
                ("n_out", ctypes.c_uint64)]


class Result(ctypes.Structure):
    _evoreg_type_ = "evoreg_result"
    _fields_ = [("pose", Pose),
                ("error", c_error),
                ("fw", ctypes.c_int32),
                ("fh", ctypes.c_int32),
                ("evaluations", ctypes.c_uint32),
                ("pixel_comparisons", ctypes.c_uint64),
                ("preprocess_evaluations", ctypes.c_uint64),
                ("preprocess_pixel_comparisons", ctypes.c_uint64),
                ("restarts", ctypes.c_uint32),
                ("stop", c_enum),
                ("saturated", ctypes.c_int32),
                ("score", c_real),
                ("rival_score", c_real),
                ("settled", ctypes.c_int32),
                ("reliable", ctypes.c_int32),
                ("certified", ctypes.c_int32),
                ("angle", c_real),
                ("centre_x", c_real),
                ("centre_y", c_real)]


STRUCTS = (Image, Pose, TurnedPose, Progress, Evaluation, Config, Result)


class MethodTraits(ctypes.Structure):
    """The leading fields of evoreg_method_traits, up to
    EVOREG_METHOD_TRAITS_SIZE_MIN: what evoreg_method_info() of any library
    with it writes (the size rule is the config's: fields are only
    appended, the caller says how many bytes it has). Not in STRUCTS:
    evoreg_layout() does not know it, and the size field is the check."""
    _fields_ = [("size", ctypes.c_uint32),
                ("preprocessings", ctypes.c_uint32),  # bit 1 << EVOREG_PREPROCESS_*; 0: ignored
                ("pyramid", ctypes.c_uint32),         # EVOREG_PYRAMID_NEVER, _WHEN_ASKED, _ALWAYS
                ("random", ctypes.c_uint32),
                ("proves", ctypes.c_uint32)]


PYRAMID_ALWAYS = 2  # EVOREG_PYRAMID_ALWAYS


# ---- The layout check ------------------------------------------------------

def declared_fields(struct: Any, prefix: str = "") -> List[Tuple[str, int, int]]:
    """(dotted name, offset, size) of every field of a ctypes struct class,
    descending into nested structs that evoreg_layout() does not know as
    types of their own (the config's simplex, swarm, ...), whose fields it
    names "swarm.inertia"."""
    out: List[Tuple[str, int, int]] = []
    for name, ctype in struct._fields_:
        descriptor = getattr(struct, name)
        dotted = prefix + name
        if (isinstance(ctype, type) and issubclass(ctype, ctypes.Structure)
                and not hasattr(ctype, "_evoreg_type_")):
            # Known to the library by its fields only.
            out.extend((n, descriptor.offset + o, s)
                       for n, o, s in declared_fields(ctype, dotted + "."))
        else:
            out.append((dotted, descriptor.offset, descriptor.size))
    return out


def layout_mismatches(layout: Layout, structs: Sequence[Any] = STRUCTS) -> List[str]:
    """Compare the structs' sizes and every declared field's offset and size
    with layout(type, field) -> (status, offset, size), field None meaning
    the struct itself. Returns a list of messages, empty if all agree."""
    problems = []
    for struct in structs:
        tname = struct._evoreg_type_
        st, _, size = layout(tname, None)
        if st != 0:
            problems.append(f"{tname}: the library does not know this struct (status {st})")
            continue
        if size != ctypes.sizeof(struct):
            problems.append(f"{tname}: the library's size is {size} bytes, "
                            f"the binding's {ctypes.sizeof(struct)}")
        for name, offset, fsize in declared_fields(struct):
            st, lib_offset, lib_size = layout(tname, name)
            if st != 0:
                problems.append(f"{tname}.{name}: the library has no such field (status {st})")
            elif (lib_offset, lib_size) != (offset, fsize):
                problems.append(f"{tname}.{name}: the library has it at offset {lib_offset} "
                                f"(size {lib_size}), the binding at offset {offset} "
                                f"(size {fsize})")
    return problems


def library_layout(lib: ctypes.CDLL) -> Layout:
    """A layout(type, field) function over the library's evoreg_layout()."""
    fn = lib.evoreg_layout
    fn.restype = ctypes.c_int
    fn.argtypes = [ctypes.c_char_p, ctypes.c_char_p,
                   ctypes.POINTER(ctypes.c_size_t), ctypes.POINTER(ctypes.c_size_t)]

    def layout(type_name: str, field: Optional[str]) -> Tuple[int, int, int]:
        offset, size = ctypes.c_size_t(), ctypes.c_size_t()
        st = fn(type_name.encode(), None if field is None else field.encode(),
                ctypes.byref(offset), ctypes.byref(size))
        return st, offset.value, size.value
    return layout


def check_layout(lib: ctypes.CDLL, path: str, structs: Sequence[Any] = STRUCTS) -> None:
    """Raise ImportError naming every struct and field on which the binding
    and the library at `path` disagree."""
    problems = layout_mismatches(library_layout(lib), structs)
    if problems:
        raise ImportError(f"evoreg: the library {path} does not match this binding's "
                          "structs (a different version of include/evoreg.h?): "
                          + "; ".join(problems))


# ---- Finding and loading the library --------------------------------------

def find_library() -> Tuple[str, str]:
    """(path or name, how it was found): EVOREG_LIBRARY, else the copy
    bundled into the package at install time, else the system's."""
    env = os.environ.get(ENV_VAR)
    if env:
        return env, f"${ENV_VAR}"
    if os.path.exists(BUNDLED):
        return BUNDLED, "bundled"
    name = ctypes.util.find_library("evoreg")
    if name:
        return name, "system"
    raise ImportError("evoreg: libevoreg.so not found: set EVOREG_LIBRARY to its path, "
                      "install the package with pip (which bundles it), or install "
                      "the library on the system (make install)")


def _prototype(lib: ctypes.CDLL, name: str, restype: Any, argtypes: List[Any]) -> Any:
    try:
        fn = getattr(lib, name)
    except AttributeError:
        raise ImportError(f"evoreg: the library has no {name}: not the float build of "
                          "a libevoreg with this binding's API") from None
    fn.restype = restype
    fn.argtypes = argtypes
    return fn


def load(path: Optional[str] = None,
         structs: Sequence[Any] = STRUCTS) -> Tuple[ctypes.CDLL, str]:
    """Load the library (from `path`, else find_library()), declare its
    functions and check its structs. Returns (CDLL, path)."""
    how = "argument"
    if path is None:
        path, how = find_library()
    try:
        # ctypes.CDLL releases the GIL for the duration of every call.
        lib = ctypes.CDLL(path)
    except OSError as e:
        raise ImportError(f"evoreg: cannot load the library {path} ({how}): {e}") from None
    P = ctypes.POINTER
    i32, sz, st = ctypes.c_int32, ctypes.c_size_t, ctypes.c_int
    _prototype(lib, "evoreg_layout", st, [ctypes.c_char_p, ctypes.c_char_p, P(sz), P(sz)])
    check_layout(lib, path, structs)
    _prototype(lib, "evoreg_version", ctypes.c_int, [])
    _prototype(lib, "evoreg_status_string", ctypes.c_char_p, [ctypes.c_int])
    _prototype(lib, "evoreg_method_name", ctypes.c_char_p, [ctypes.c_int])
    _prototype(lib, "evoreg_objective_name", ctypes.c_char_p, [ctypes.c_int])
    _prototype(lib, "evoreg_stop_string", ctypes.c_char_p, [ctypes.c_int])
    _prototype(lib, "evoreg_footprint", st, [i32, i32, c_real, P(i32), P(i32)])
    _prototype(lib, "evoreg_distance", st, [i32, i32, Pose, Pose, P(c_real)])
    _prototype(lib, "evoreg_resample", st, [P(Image), ctypes.c_void_p, i32, i32, sz])
    _prototype(lib, "evoreg_swarm_set_preset", st, [P(SwarmConfig), ctypes.c_int])
    _prototype(lib, "evoreg_method_info", st, [c_enum, P(MethodTraits)])
    _prototype(lib, "evoreg_config_init", st, [P(Config), i32, i32, i32, i32])
    _prototype(lib, "evoreg_budget", ctypes.c_uint32, [P(Config)])
    _prototype(lib, "evoreg_workspace_size", st, [P(Config), i32, i32, i32, i32, P(sz)])
    _prototype(lib, "evoreg_evaluate", st,
               [P(Image), P(Image), P(Config), Pose, ctypes.c_void_p, sz, P(Evaluation)])
    _prototype(lib, "evoreg_evaluate_turned", st,
               [P(Image), P(Image), P(Config), TurnedPose, ctypes.c_void_p, sz,
                P(Evaluation)])
    _prototype(lib, "evoreg_register", st,
               [P(Image), P(Image), P(Config), ctypes.c_void_p, sz, P(Result)])
    _prototype(lib, "evoreg_register_all", st,
               [P(Image), P(Image), P(Config), ctypes.c_void_p, sz, P(Result), ctypes.c_uint32,
                P(ctypes.c_uint32)])
    return lib, path
