"""evoreg: register a template image into a scene (translation x, y and
scale s, and with angles= a rotation), a ctypes binding of the C library
libevoreg (include/evoreg.h).

    import evoreg
    r = evoreg.register(scene, template)          # 2-D uint8 numpy arrays
    if r.verdict.reliable:
        print(r.pose.x, r.pose.y, r.pose.s, r.footprint)
    r = evoreg.register(scene, template, angles=(-180, 180))   # any turn
    print(r.pose.angle, r.centre)

Every library status other than EVOREG_OK raises evoreg.Error; wrong
arguments raise TypeError or ValueError before the library is called. The
GIL is released while the library works (the progress callback takes it
back), so registrations in several threads run in parallel.
"""

import dataclasses
import math
import numbers
import operator
import typing

import numpy as np

from . import _lib

_LIB, library_path = _lib.load()
_INT32_MAX = 2**31 - 1
MAX_DIMENSION = 32767  # EVOREG_MAX_DIMENSION: the largest image or footprint side

__all__ = ["register", "register_all", "evaluate", "footprint", "resample", "distance", "version",
           "Error", "Pose", "Verdict", "Result", "Evaluation", "METHODS", "OBJECTIVES",
           "PREPROCESS", "CONFIG_FIELDS", "MAX_MATCHES", "library_path"]


# ---- Statuses and errors ----------------------------------------------------

# EVOREG_STATUS_LIST of include/evoreg.h (the tests compare the two).
STATUS_NAMES = {
    0: "EVOREG_OK", 1: "EVOREG_ERR_NULL", 2: "EVOREG_ERR_IMAGE_SIZE", 3: "EVOREG_ERR_STRIDE",
    4: "EVOREG_ERR_TOO_LARGE", 5: "EVOREG_ERR_BOUNDS", 6: "EVOREG_ERR_SCALE",
    7: "EVOREG_ERR_CONFIG", 8: "EVOREG_ERR_BUDGET", 9: "EVOREG_ERR_NO_FIT",
    10: "EVOREG_ERR_WORKSPACE", 11: "EVOREG_ERR_METHOD", 12: "EVOREG_ERR_POSE",
    13: "EVOREG_ERR_OVERLAP", 14: "EVOREG_ERR_INTERNAL", 15: "EVOREG_ERR_CONFIG_SIZE",
    16: "EVOREG_ERR_UNKNOWN_NAME", 17: "EVOREG_ERR_CAPACITY", 18: "EVOREG_ERR_MASK",
}
# evoreg.OK, evoreg.ERR_CONFIG, ...: the numbers, to compare Error.status with.
globals().update({name[len("EVOREG_"):]: number for number, name in STATUS_NAMES.items()})
_STATUS_BY_NAME = {name: number for number, name in STATUS_NAMES.items()}


def status_string(status):
    """The library's description of a status (evoreg_status_string)."""
    return _LIB.evoreg_status_string(int(status)).decode()


class Error(Exception):
    """A status other than EVOREG_OK from the library.

    status: the number (evoreg.ERR_CONFIG, ...); name: its C name
    ("EVOREG_ERR_CONFIG"); message: the library's evoreg_status_string();
    function: the C function that returned it."""

    def __init__(self, status, function=None):
        self.status = int(status)
        self.name = STATUS_NAMES.get(self.status, f"EVOREG_STATUS_{self.status}")
        self.message = status_string(self.status)
        self.function = function
        super().__init__(self.status, function)

    def __str__(self):
        where = f"{self.function}: " if self.function else ""
        return f"{where}{self.message} ({self.name}, status {self.status})"


def _check(status, function):
    if status != 0:
        raise Error(status, function)


# ---- Names of the enums --------------------------------------------------------

def _names(name_of):
    names = {}
    for number in range(64):
        name = name_of(number)
        if name is not None:
            names[name.decode()] = number
    return names


METHODS = _names(_LIB.evoreg_method_name)  # {"exhaustive": 0, ..., "auto": 5}
_METHOD_BY_NUMBER = {v: k for k, v in METHODS.items()}
OBJECTIVES = _names(_LIB.evoreg_objective_name)  # {"ssd": 0, "zncc": 1}
_OBJECTIVE_BY_NUMBER = {v: k for k, v in OBJECTIVES.items()}
PREPROCESS = {"none": 0, "grid": 1, "pyramid": 2}           # evoreg_preprocess
RESTARTS = {"fresh": 0, "keep_best": 1}                     # evoreg_restart
SWARM_PRESETS = {"paper": 0, "constriction": 1}             # evoreg_swarm_preset
# EVOREG_STOP_LIST: the short names of Result.stop_name.
STOP_NAMES = {0: "budget", 1: "complete", 2: "converged", 3: "callback", 4: "pixel_budget"}
globals().update({"STOP_" + name.upper(): number for number, name in STOP_NAMES.items()})
# Config fields whose value may be given by name.
_ENUM_FIELDS = {"method": METHODS, "preprocess": PREPROCESS, "annealing.restart": RESTARTS,
                "objective": OBJECTIVES}


def _enum_number(table, value, what):
    if isinstance(value, str):
        try:
            return table[value]
        except KeyError:
            raise ValueError(f"unknown {what} {value!r}; one of: "
                             + ", ".join(sorted(table, key=table.get))) from None
    raise TypeError(f"{what} must be a name (one of: {', '.join(table)}), "
                    f"got {type(value).__name__}")


# ---- Results -------------------------------------------------------------------

class _PoseItems(typing.NamedTuple):
    x: int
    y: int
    s: float


class Pose(_PoseItems):
    """Where the template sits: (x, y) the scene position of its footprint's
    top-left corner (the unturned footprint's), s its scale; and angle, the
    footprint's turn about its centre in degrees (evoreg_turned_pose's
    convention: positive angles turn clockwise on screen, y down): 0.0
    without rotation, None where the library does not say (the pose a
    progress callback gets in a run with rotation: evoreg_progress has no
    angle).

    A named tuple of three items (x, y, s), as before rotation: unpacking,
    indexing and len() are unchanged, and angle is an attribute beside the
    items. A Pose equals another Pose when their items and angles are
    equal, and a plain tuple (x, y, s) when its angle is 0."""

    def __new__(cls, x, y, s, angle=0.0):
        self = super().__new__(cls, x, y, s)
        object.__setattr__(self, "_angle", None if angle is None else float(angle))
        return self

    @property
    def angle(self):
        return self.__dict__.get("_angle", 0.0)

    def __setattr__(self, name, value):
        raise AttributeError(f"Pose is immutable: cannot set {name!r}")

    def __delattr__(self, name):
        raise AttributeError(f"Pose is immutable: cannot delete {name!r}")

    def __eq__(self, other):
        if isinstance(other, Pose):
            return tuple.__eq__(self, other) and self.angle == other.angle
        if isinstance(other, tuple):
            return self.angle == 0 and tuple.__eq__(self, other)
        return NotImplemented

    def __ne__(self, other):
        eq = self.__eq__(other)
        return eq if eq is NotImplemented else not eq

    def __hash__(self):
        # Equal to a plain tuple's hash where it equals a plain tuple.
        return tuple.__hash__(self) if self.angle == 0 else hash((tuple(self), self.angle))

    def __repr__(self):
        return f"Pose(x={self.x!r}, y={self.y!r}, s={self.s!r}, angle={self.angle!r})"

    def __getnewargs__(self):  # pickle and copy keep the angle
        return (self.x, self.y, self.s, self.angle)

    @classmethod
    def _make(cls, iterable):
        return cls(*iterable)

    def _replace(self, **changes):
        fields = self._asdict()
        unknown = set(changes) - set(fields)
        if unknown:
            raise ValueError(f"Got unexpected field names: {sorted(unknown)!r}")
        fields.update(changes)
        return type(self)(**fields)

    def _asdict(self):
        return {"x": self.x, "y": self.y, "s": self.s, "angle": self.angle}


@dataclasses.dataclass(frozen=True)
class Verdict:
    """score: the normalised cross-correlation at the pose, in [-1, 1];
    rival_score: the same at the best well-separated rival (-1 if none);
    settled: a local descent stays at the pose and no pose 2 px off is
    nearly as good; reliable: settled, score
    and the rival test passed (see evoreg_result in include/evoreg.h)."""
    score: float
    rival_score: float
    settled: bool
    reliable: bool


@dataclasses.dataclass(frozen=True)
class Result:
    """What evoreg.register() found (evoreg_result)."""
    pose: Pose
    footprint: typing.Tuple[int, int]   # (fw, fh)
    error: float
    verdict: Verdict
    evaluations: int
    pixel_comparisons: int
    preprocess_evaluations: int
    preprocess_pixel_comparisons: int
    restarts: int
    stop: int                           # evoreg_stop's number (evoreg.STOP_CALLBACK, ...)
    stop_name: str                      # "budget", "complete", "converged", "callback", ...
    stop_text: str                      # evoreg_stop_string()
    saturated: bool
    method: str
    objective: str                      # what the run minimised, "ssd" or "zncc"
    # The pose is proven the objective's exact minimum (config={"certify": 1},
    # or a complete exhaustive walk; evoreg_result.certified).
    certified: bool = False
    # The footprint's centre in scene pixels, (x + fw/2, y + fh/2): the point
    # it is turned about by pose.angle (evoreg_result's centre_x, centre_y).
    centre: typing.Optional[typing.Tuple[float, float]] = None

    @classmethod
    def _from_c(cls, r, method, objective):
        stop = int(r.stop)
        return cls(pose=Pose(r.pose.x, r.pose.y, r.pose.s, r.angle), footprint=(r.fw, r.fh),
                   error=r.error,
                   verdict=Verdict(r.score, r.rival_score, bool(r.settled), bool(r.reliable)),
                   evaluations=r.evaluations, pixel_comparisons=r.pixel_comparisons,
                   preprocess_evaluations=r.preprocess_evaluations,
                   preprocess_pixel_comparisons=r.preprocess_pixel_comparisons,
                   restarts=r.restarts, stop=stop,
                   stop_name=STOP_NAMES.get(stop, f"stop_{stop}"),
                   stop_text=_LIB.evoreg_stop_string(stop).decode(),
                   saturated=bool(r.saturated), method=method, objective=objective,
                   certified=bool(r.certified), centre=(r.centre_x, r.centre_y))


@dataclasses.dataclass(frozen=True)
class Evaluation:
    """The objective at one pose (evoreg_evaluation)."""
    error: float
    footprint: typing.Tuple[int, int]   # (fw, fh)
    n_in: int                           # footprint pixels inside the scene
    n_out: int                          # and outside it


# ---- Arguments -------------------------------------------------------------------

ANGLE_LIMIT = 180.0  # cfg.angle_min and angle_max lie in [-180, 180] degrees


def _angles(angles):
    """(angle_min, angle_max) of the angles= argument: two finite real
    numbers of degrees in [-180, 180], min <= max."""
    usage = "angles must be (min, max), two numbers of degrees in [-180, 180]"
    if isinstance(angles, (str, bytes)):
        raise TypeError(f"{usage}, got {type(angles).__name__} {angles!r}")
    try:
        items = tuple(angles)
    except TypeError:
        raise TypeError(f"{usage}, got {type(angles).__name__}") from None
    if len(items) != 2:
        raise ValueError(f"{usage}, got {len(items)} values: {angles!r}")
    out = []
    for name, value in zip(("min", "max"), items):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise TypeError(f"angles' {name} must be a real number of degrees, "
                            f"got {type(value).__name__}")
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"angles' {name} must be finite, got {value}")
        if not -ANGLE_LIMIT <= value <= ANGLE_LIMIT:
            raise ValueError(f"angles' {name} = {value} degrees is outside [-180, 180]")
        out.append(value)
    if out[0] > out[1]:
        raise ValueError(f"angles = ({out[0]}, {out[1]}): min must not exceed max")
    return tuple(out)


def _int32(value, what):
    try:
        v = operator.index(value)
    except TypeError:
        raise TypeError(f"{what} must be an integer, got {type(value).__name__}") from None
    if not -2**31 <= v <= _INT32_MAX:
        raise ValueError(f"{what} = {v} does not fit a 32-bit int")
    return v


def _real(value, what):
    if not isinstance(value, numbers.Real):
        raise TypeError(f"{what} must be a real number, got {type(value).__name__}")
    return float(value)


def _image(array, what):
    """An evoreg_image over a 2-D uint8 array and the array it points into
    (keep it alive for the call): the array itself when each row's pixels
    are contiguous (strides[1] == 1 and strides[0] >= width), else a
    contiguous copy."""
    a = array if isinstance(array, np.ndarray) else np.asarray(array)
    if a.dtype != np.uint8:
        raise TypeError(f"{what} must be a 2-D numpy array of dtype uint8, got dtype {a.dtype}"
                        + ("" if isinstance(array, np.ndarray) else
                           f" (from {type(array).__name__})"))
    if a.ndim != 2:
        raise ValueError(f"{what} must be 2-D (height, width), got {a.ndim}-D shape {a.shape}")
    height, width = a.shape
    if height == 0 or width == 0:
        raise ValueError(f"{what} is empty: shape {a.shape}")
    if height > _INT32_MAX or width > _INT32_MAX:
        raise ValueError(f"{what} is too large: shape {a.shape}")
    row, col = a.strides
    if (col == 1 or width == 1) and (row >= width or height == 1):
        stride = row if height > 1 else width
    else:
        a = np.ascontiguousarray(a)
        stride = width
    return _lib.Image(a.ctypes.data, width, height, stride), a


def _walk_fields(struct, prefix=""):
    for name, ctype in struct._fields_:
        if isinstance(ctype, type) and issubclass(ctype, _lib.ctypes.Structure):
            yield from _walk_fields(ctype, prefix + name + ".")
        else:
            yield prefix + name, ctype


# Config fields settable through config={...}: every field of evoreg_config
# by its C name ("budget", "swarm.inertia"), save those the binding owns and
# the mask (an image: the argument mask=, never config; its fields would be
# "mask.pixels", a raw pointer, and so on).
_OWNED = {"size", "progress", "progress_user"}
CONFIG_FIELDS = {name: ctype for name, ctype in _walk_fields(_lib.Config)
                 if name not in _OWNED and name.split(".")[0] != "mask"}
_UNSIGNED = {_lib.ctypes.c_uint32: 32, _lib.ctypes.c_uint64: 64}


def _mask(mask, tmpl):
    """The evoreg_image for the mask= argument and the array it points into
    (keep it alive for the call): mask.pixels NULL for None, else a 2-D
    bool or integer array-like of the template's (height, width) whose
    nonzero elements count. A uint8 array is passed as _image() passes an
    image (its rows in place when they are contiguous); any other dtype
    becomes a new uint8 array of `mask != 0` (contiguous once _image() has
    it). The shape is checked
    here, before the library is called; a mask that counts no pixel is left
    to the library (evoreg.Error ERR_MASK)."""
    if mask is None:
        return _lib.Image(None, 0, 0, 0), None
    a = mask if isinstance(mask, np.ndarray) else np.asarray(mask)
    if a.dtype.kind not in "biu":
        raise TypeError(f"mask must be an array of bool or integers (nonzero counts), "
                        f"got dtype {a.dtype}"
                        + ("" if isinstance(mask, np.ndarray) else
                           f" (from {type(mask).__name__})"))
    shape = (tmpl.height, tmpl.width)
    if a.shape != shape:
        raise ValueError(f"mask has shape {a.shape}, the template {shape}: the mask must be "
                         "the template's (height, width)")
    if a.dtype != np.uint8:
        a = np.not_equal(a, 0).view(np.uint8)  # a new array of 0 and 1
    return _image(a, "mask")


def _set_field(cfg, name, value):
    if not isinstance(name, str):
        raise TypeError(f"config field names are strings, got {type(name).__name__}")
    ctype = CONFIG_FIELDS.get(name)
    if ctype is None:
        why = " (the binding sets it)" if name in _OWNED else ""
        raise ValueError(f"unknown config field {name!r}{why}; the fields are: "
                         + ", ".join(CONFIG_FIELDS))
    what = f"config field {name!r}"
    if name in _ENUM_FIELDS and isinstance(value, str):
        value = _enum_number(_ENUM_FIELDS[name], value, f"{name} value")
    if ctype is _lib.c_real:
        value = _real(value, what)
    elif ctype in _UNSIGNED:
        try:
            value = operator.index(value)
        except TypeError:
            raise TypeError(f"{what} must be an integer, got {type(value).__name__}") from None
        bits = _UNSIGNED[ctype]
        if not 0 <= value < 2**bits:
            raise ValueError(f"{what} = {value} does not fit its type, uint{bits}_t")
    else:
        value = _int32(value, what)
    target = cfg
    *parents, leaf = name.split(".")
    for part in parents:
        target = getattr(target, part)
    setattr(target, leaf, value)


def _config(scene, tmpl, method="auto", preprocess=None, scale_min=None, scale_max=None,
            bounds=None, budget=None, pixel_budget=None, seed=None, penalty=None,
            swarm_preset=None, objective=None, config=None, mask=None, angles=None):
    """evoreg_config_init() for the images, then the keywords, then config;
    mask: the evoreg_image of _mask() (None: evoreg_config_init()'s, none);
    angles: (angle_min, angle_max) (None: evoreg_config_init()'s, [0, 0])."""
    cfg = _lib.Config()
    _check(_LIB.evoreg_config_init(_lib.ctypes.byref(cfg), scene.width, scene.height,
                                   tmpl.width, tmpl.height), "evoreg_config_init")
    assert cfg.size == _lib.ctypes.sizeof(_lib.Config)  # the layout check made it so
    fields = {"method": _enum_number(METHODS, method, "method")}  # field: value
    keyword = {"method": "method"}                                 # field: its keyword
    for name, table, value in (("preprocess", PREPROCESS, preprocess),
                               ("objective", OBJECTIVES, objective)):
        if value is not None:
            fields[name] = _enum_number(table, value, name)
            keyword[name] = name
    if swarm_preset is not None:
        _check(_LIB.evoreg_swarm_set_preset(
            _lib.ctypes.byref(cfg.swarm),
            _enum_number(SWARM_PRESETS, swarm_preset, "swarm_preset")),
            "evoreg_swarm_set_preset")
    for name, kw, value in (("s_min", "scale_min", scale_min), ("s_max", "scale_max", scale_max),
                            ("budget", "budget", budget),
                            ("pixel_budget", "pixel_budget", pixel_budget),
                            ("seed", "seed", seed), ("penalty", "penalty", penalty)):
        if value is not None:
            fields[name] = value
            keyword[name] = kw
    if bounds is not None:
        try:
            x_min, x_max, y_min, y_max = bounds
        except (TypeError, ValueError):
            raise ValueError("bounds must be (x_min, x_max, y_min, y_max), got "
                             f"{bounds!r}") from None
        fields.update(x_min=x_min, x_max=x_max, y_min=y_min, y_max=y_max)
        keyword.update(dict.fromkeys(("x_min", "x_max", "y_min", "y_max"), "bounds"))
    if angles is not None:
        fields["angle_min"], fields["angle_max"] = _angles(angles)
        keyword.update(angle_min="angles", angle_max="angles")
    if config is not None:
        if not hasattr(config, "items"):
            raise TypeError("config must be a mapping of C field names to values, "
                            f"got {type(config).__name__}")
        for name, value in config.items():
            if isinstance(name, str) and name.split(".")[0] == "mask":
                raise ValueError(f"config field {name!r} is set by the argument mask= (an "
                                 "array of the template's shape, nonzero counts); set it "
                                 "there, not in config")
            if name in keyword:
                raise ValueError(f"config field {name!r} is set by the argument "
                                 f"{keyword[name]}=; set it there only")
            fields[name] = value
    for name, value in fields.items():
        _set_field(cfg, name, value)
    if mask is not None:
        cfg.mask = mask
    return cfg


def _workspace(cfg, scene, tmpl):
    need = _lib.ctypes.c_size_t()
    _check(_LIB.evoreg_workspace_size(_lib.ctypes.byref(cfg), scene.width, scene.height,
                                      tmpl.width, tmpl.height, _lib.ctypes.byref(need)),
           "evoreg_workspace_size")
    return np.empty(max(need.value, 1), dtype=np.uint8), need.value


# ---- The API ---------------------------------------------------------------------

def register(scene, template, method="auto", *, preprocess=None, scale_min=None,
             scale_max=None, bounds=None, budget=None, pixel_budget=None, seed=None,
             penalty=None, swarm_preset=None, objective=None, mask=None, angles=None,
             config=None, progress=None):
    """Register `template` into `scene` (2-D uint8 arrays) and return a Result.

    method: "auto" (default), "simplex", "annealing", "genetic", "swarm" or
    "exhaustive". preprocess: "none", "grid" or "pyramid" (the methods' own
    default otherwise). scale_min, scale_max: the scale limits. bounds:
    (x_min, x_max, y_min, y_max), the footprint's top-left corner. budget:
    most evaluations; pixel_budget: most pixel comparisons (0: no limit);
    seed; penalty: the error per footprint pixel off the scene.
    swarm_preset: "paper" or "constriction". objective: "ssd" or "zncc"
    (evoreg.OBJECTIVES; default evoreg_config_init()'s, "zncc" where built),
    Result.objective says which ran. mask: which template pixels count, a
    2-D bool or integer array-like of the template's shape whose nonzero
    elements count (an occluder's or a background's pixels 0), None (the
    default) for all; the objective, the search and the verdict then read
    only the footprint pixels that count (include/evoreg.h, the mask
    field). A mask of another shape raises ValueError naming both shapes,
    before the library is called; one with no nonzero element evoreg.Error
    ERR_MASK (from the library); an all-nonzero mask gives the results of
    none. angles: (min, max), the range of the footprint's turn in degrees,
    -180 <= min <= max <= 180 (cfg.angle_min, angle_max; positive angles
    turn clockwise on screen, y down); None (the default) for [0, 0], no
    rotation; (-180, 180) for any turn. The result's pose.angle says the
    turn found, its centre the point turned about (include/evoreg.h,
    evoreg_turned_pose). Anything but two finite numbers in that order and
    range raises TypeError or ValueError before the library is called. With
    rotation the library refuses (evoreg.Error ERR_CONFIG) the exhaustive
    method, certify and the simplex's grid pre-processing. config: any other
    field of evoreg_config by its C name, e.g. {"swarm.inertia": 0.7,
    "cache_slots": 8} (enum fields take names too). Unset values keep
    evoreg_config_init()'s defaults for the images' sizes.

    progress: a callable progress(evaluations, best_error, best_pose) -> bool
    called as the run goes; a true return stops it (stop_name "callback").
    An exception raised by it stops the run and is re-raised here. Its
    best_pose's angle is 0.0 without rotation and None with it (the
    library's progress carries no angle).
    """
    return _run(scene, template, method, preprocess, scale_min, scale_max, bounds, budget,
                pixel_budget, seed, penalty, swarm_preset, objective, mask, config,
                progress, angles=angles)[0]


MAX_MATCHES = 16  # EVOREG_MAX_CANDIDATES: the most matches register_all() returns


def register_all(scene, template, matches=4, method="auto", *, min_score=None,
                 preprocess=None, scale_min=None, scale_max=None, bounds=None, budget=None,
                 pixel_budget=None, seed=None, penalty=None, swarm_preset=None, objective=None,
                 mask=None, angles=None, config=None, progress=None):
    """Every instance of `template` in `scene` (evoreg_register_all): a list
    of up to `matches` (1..MAX_MATCHES) Results, the first register()'s for
    the same arguments, the others from the pyramid search's candidates,
    best error first, no two the same match (evoreg.h, "Every instance").

    min_score: no match scoring below it is returned, and the list ends at
    the first that does (default 0; in [-1, 1]). The pyramid carries at
    least `matches` candidates (config "pyramid.candidates" raised to it
    unless given). A method without the pyramid search returns one match.
    The other arguments are register()'s, mask= too (every match's error
    and score read only the pixels that count), and angles= (with rotation
    the library returns the first match alone).
    """
    if isinstance(matches, bool) or not isinstance(matches, numbers.Integral):
        raise TypeError(f"matches must be an int, got {type(matches).__name__}")
    if not 1 <= matches <= MAX_MATCHES:
        raise ValueError(f"matches must be in 1..{MAX_MATCHES}, got {matches}")
    if config is not None and not hasattr(config, "items"):
        raise TypeError("config must be a mapping of C field names to values, "
                        f"got {type(config).__name__}")
    if min_score is not None:
        if config is not None and "min_score" in config:
            raise ValueError("config field 'min_score' is set by the argument min_score=; "
                             "set it there only")
        config = {**(config or {}), "min_score": min_score}
    if config is None or "pyramid.candidates" not in config:
        config = {**(config or {}), "pyramid.candidates": max(matches, 4)}
    return _run(scene, template, method, preprocess, scale_min, scale_max, bounds, budget,
                pixel_budget, seed, penalty, swarm_preset, objective, mask, config, progress,
                matches, angles=angles)


def _run(scene, template, method, preprocess, scale_min, scale_max, bounds, budget,
         pixel_budget, seed, penalty, swarm_preset, objective, mask, config, progress,
         matches=None, angles=None):
    """register()'s call (matches None: evoreg_register) or register_all()'s."""
    s_img, s_keep = _image(scene, "scene")
    t_img, t_keep = _image(template, "template")
    m_img, m_keep = _mask(mask, t_img)
    cfg = _config(s_img, t_img, method, preprocess, scale_min, scale_max, bounds, budget,
                  pixel_budget, seed, penalty, swarm_preset, objective, config, m_img,
                  angles)
    # evoreg_progress has no angle: known (0) only in a run without rotation.
    progress_angle = 0.0 if cfg.angle_min == 0 and cfg.angle_max == 0 else None
    raised = []
    callback = None
    if progress is not None:
        if not callable(progress):
            raise TypeError(f"progress must be callable, got {type(progress).__name__}")

        def trampoline(_user, p):
            if raised:
                return 1
            try:
                pr = p.contents
                pose = Pose(pr.best_pose.x, pr.best_pose.y, pr.best_pose.s, progress_angle)
                return 1 if progress(pr.evaluations, pr.best_error, pose) else 0
            except BaseException as e:  # KeyboardInterrupt too: stop, re-raise below
                raised.append(e)
                return 1
        callback = _lib.ProgressFn(trampoline)
        cfg.progress = callback
    workspace, size = _workspace(cfg, s_img, t_img)
    out = (_lib.Result * (matches or 1))()
    count = _lib.ctypes.c_uint32(1)
    # The GIL is released for the call; the callback takes it back.
    if matches is None:
        name = "evoreg_register"
        st = _LIB.evoreg_register(_lib.ctypes.byref(s_img), _lib.ctypes.byref(t_img),
                                  _lib.ctypes.byref(cfg), workspace.ctypes.data, size, out)
    else:
        name = "evoreg_register_all"
        st = _LIB.evoreg_register_all(_lib.ctypes.byref(s_img), _lib.ctypes.byref(t_img),
                                      _lib.ctypes.byref(cfg), workspace.ctypes.data, size, out,
                                      matches, _lib.ctypes.byref(count))
    del s_keep, t_keep, m_keep, workspace, callback
    if raised:
        raise raised[0]
    _check(st, name)
    method_name = _METHOD_BY_NUMBER.get(cfg.method, str(cfg.method))
    objective_name = _OBJECTIVE_BY_NUMBER.get(cfg.objective, str(cfg.objective))
    return [Result._from_c(out[k], method_name, objective_name) for k in range(count.value)]


def evaluate(scene, template, pose, *, angle=None, angles=None, scale_min=None,
             scale_max=None, penalty=None, objective=None, mask=None, config=None):
    """The objective at pose (x, y, s): an Evaluation (error, footprint,
    n_in, n_out). s must lie within the scale limits (by default
    evoreg_config_init()'s for the images, else evoreg.Error ERR_POSE).
    objective: "ssd" or "zncc", and mask, as for register(); with a mask
    the error reads only the footprint pixels that count, and n_in, n_out
    count those alone (at scale 1 the mask's nonzero pixels inside and
    outside the scene).

    angle: the footprint turned about its centre by `angle` degrees
    (evoreg_evaluate_turned; positive clockwise on screen, y down); a Pose
    whose angle is not 0 (a result's) gives its own, and angle= then must
    agree with it. Without an angle, evoreg_evaluate; angle 0 gives its
    results exactly. footprint stays the unturned (fw, fh); n_in and n_out
    count the turned footprint's pixels. The angle must lie within angles
    (register()'s argument), which without angles= or a config angle_min,
    angle_max is [-180, 180] for an angle other than 0, else [0, 0];
    outside it (or not finite) evoreg.Error ERR_POSE."""
    s_img, s_keep = _image(scene, "scene")
    t_img, t_keep = _image(template, "template")
    m_img, m_keep = _mask(mask, t_img)
    try:
        x, y, s = pose
    except (TypeError, ValueError):
        raise ValueError(f"pose must be (x, y, s), got {pose!r}") from None
    x, y, s = _int32(x, "pose x"), _int32(y, "pose y"), _real(s, "pose s")
    pose_angle = pose.angle if isinstance(pose, Pose) else None
    if angle is not None:
        angle = _real(angle, "angle")
        if pose_angle is not None and pose_angle != 0 and pose_angle != angle:
            raise ValueError(f"angle={angle} and the pose's own angle {pose_angle} differ: "
                             "give one of them")
    elif pose_angle is not None and pose_angle != 0:
        angle = pose_angle
    if (angles is None and angle is not None and angle != 0 and
            not (hasattr(config, "keys") and
                 {"angle_min", "angle_max"} & set(config.keys()))):
        angles = (-ANGLE_LIMIT, ANGLE_LIMIT)
    cfg = _config(s_img, t_img, scale_min=scale_min, scale_max=scale_max, penalty=penalty,
                  objective=objective, config=config, mask=m_img, angles=angles)
    workspace, size = _workspace(cfg, s_img, t_img)
    out = _lib.Evaluation()
    if angle is None:
        name = "evoreg_evaluate"
        st = _LIB.evoreg_evaluate(_lib.ctypes.byref(s_img), _lib.ctypes.byref(t_img),
                                  _lib.ctypes.byref(cfg), _lib.Pose(x, y, s),
                                  workspace.ctypes.data, size, _lib.ctypes.byref(out))
    else:
        name = "evoreg_evaluate_turned"
        st = _LIB.evoreg_evaluate_turned(_lib.ctypes.byref(s_img), _lib.ctypes.byref(t_img),
                                         _lib.ctypes.byref(cfg),
                                         _lib.TurnedPose(x, y, s, angle),
                                         workspace.ctypes.data, size, _lib.ctypes.byref(out))
    del s_keep, t_keep, m_keep, workspace
    _check(st, name)
    return Evaluation(out.error, (out.fw, out.fh), out.n_in, out.n_out)


def footprint(width, height, s):
    """(fw, fh) of a width x height template at scale s:
    max(1, round(width * s)) by max(1, round(height * s)), halves up."""
    fw, fh = _lib.ctypes.c_int32(), _lib.ctypes.c_int32()
    _check(_LIB.evoreg_footprint(_int32(width, "width"), _int32(height, "height"),
                                 _real(s, "s"), _lib.ctypes.byref(fw), _lib.ctypes.byref(fh)),
           "evoreg_footprint")
    return fw.value, fh.value


def distance(width, height, a, b):
    """The benchmark's distance between poses a and b (x, y, s) of a
    width x height template; a registration succeeds when it is < 1. A
    Pose's angle does not enter it (evoreg_distance)."""
    poses = []
    for name, p in (("a", a), ("b", b)):
        try:
            x, y, s = p
        except (TypeError, ValueError):
            raise ValueError(f"pose {name} must be (x, y, s), got {p!r}") from None
        poses.append(_lib.Pose(_int32(x, f"{name} x"), _int32(y, f"{name} y"),
                               _real(s, f"{name} s")))
    d = _lib.c_real()
    _check(_LIB.evoreg_distance(_int32(width, "width"), _int32(height, "height"),
                                poses[0], poses[1], _lib.ctypes.byref(d)), "evoreg_distance")
    return d.value


def resample(image, width, height):
    """A new (height, width) uint8 array: `image` resampled with the
    objective's bilinear pixel-centre rule (evoreg_resample)."""
    src, keep = _image(image, "image")
    width, height = _int32(width, "width"), _int32(height, "height")
    if width < 1 or height < 1:
        raise ValueError(f"resample to {width} x {height}: both sides must be >= 1")
    if width > MAX_DIMENSION or height > MAX_DIMENSION:
        # The library would refuse it too; say so before allocating.
        raise Error(_STATUS_BY_NAME["EVOREG_ERR_TOO_LARGE"], "evoreg_resample")
    dst = np.empty((height, width), dtype=np.uint8)
    st = _LIB.evoreg_resample(_lib.ctypes.byref(src), dst.ctypes.data, width, height, width)
    del keep
    _check(st, "evoreg_resample")
    return dst


def version():
    """The loaded library's version, "major.minor.patch" (evoreg_version)."""
    n = _LIB.evoreg_version()
    return f"{n // 10000}.{n // 100 % 100}.{n % 100}"


__version__ = version()
