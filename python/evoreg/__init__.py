"""evoreg: register a template image into a scene (translation x, y and
scale s, and with angles= a rotation), a ctypes binding of the C library
libevoreg (include/evoreg.h).

    import evoreg
    r = evoreg.register(scene, template)   # uint8 arrays: gray, RGB or RGBA
    print(r)                                # the lines `evoreg register` prints
    if r.verdict.reliable:
        print(r.pose.x, r.pose.y, r.pose.s, r.footprint)
    r = evoreg.register(scene, template, angles=(-180, 180))   # any turn
    print(r.pose.angle, r.centre)

Images are uint8 array-likes (a PIL image too): (height, width) gray, or
(height, width, 3) R, G, B and (height, width, 4) R, G, B, alpha, turned
to gray by the tool's rule (to_gray(); a template's alpha is its mask).
Every library status other than EVOREG_OK raises evoreg.Error; wrong
arguments raise TypeError or ValueError before the library is called. The
GIL is released while the library works (the progress callback takes it
back), so registrations in several threads run in parallel.
"""

import collections.abc
import ctypes
import dataclasses
import math
import numbers
import operator
import typing
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _lib

_LIB, library_path = _lib.load()
_INT32_MAX = 2**31 - 1
MAX_DIMENSION = 32767  # EVOREG_MAX_DIMENSION: the largest image or footprint side

__all__ = ["register", "register_all", "evaluate", "footprint", "resample", "distance", "version",
           "to_gray", "Error", "Pose", "Bounds", "Verdict", "Result", "Run", "Evaluation",
           "METHODS", "OBJECTIVES", "PREPROCESS", "CONFIG_FIELDS", "MAX_MATCHES", "library_path",
           "ImageLike", "GrayArray", "BoundsLike"]


class SupportsArrayInterface(typing.Protocol):
    """An object numpy reads through __array_interface__ (a PIL image)."""

    @property
    def __array_interface__(self) -> Dict[str, Any]: ...


# What the image arguments take: anything np.asarray() makes a uint8 array
# of (see to_gray() for the shapes).
ImageLike = Union[npt.ArrayLike, SupportsArrayInterface]
# A uint8 array: what to_gray() and resample() return.
GrayArray = npt.NDArray[np.uint8]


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
# evoreg.OK, evoreg.ERR_CONFIG, ...: the numbers, to compare Error.status with,
# declared for type checkers and set from STATUS_NAMES (the tests hold the two
# lists together).
OK: int
ERR_NULL: int
ERR_IMAGE_SIZE: int
ERR_STRIDE: int
ERR_TOO_LARGE: int
ERR_BOUNDS: int
ERR_SCALE: int
ERR_CONFIG: int
ERR_BUDGET: int
ERR_NO_FIT: int
ERR_WORKSPACE: int
ERR_METHOD: int
ERR_POSE: int
ERR_OVERLAP: int
ERR_INTERNAL: int
ERR_CONFIG_SIZE: int
ERR_UNKNOWN_NAME: int
ERR_CAPACITY: int
ERR_MASK: int
globals().update({name[len("EVOREG_"):]: number for number, name in STATUS_NAMES.items()})
_STATUS_BY_NAME = {name: number for number, name in STATUS_NAMES.items()}


def status_string(status: int) -> str:
    """The library's description of a status (evoreg_status_string)."""
    return str(_LIB.evoreg_status_string(int(status)).decode())


class Error(Exception):
    """A status other than EVOREG_OK from the library.

    status: the number (evoreg.ERR_CONFIG, ...); name: its C name
    ("EVOREG_ERR_CONFIG"); message: the library's evoreg_status_string();
    function: the C function that returned it."""

    status: int
    name: str
    message: str
    function: Optional[str]

    def __init__(self, status: int, function: Optional[str] = None) -> None:
        self.status = int(status)
        self.name = STATUS_NAMES.get(self.status, f"EVOREG_STATUS_{self.status}")
        self.message = status_string(self.status)
        self.function = function
        super().__init__(self.status, function)

    def __str__(self) -> str:
        where = f"{self.function}: " if self.function else ""
        return f"{where}{self.message} ({self.name}, status {self.status})"


def _check(status: int, function: str) -> None:
    if status != 0:
        raise Error(status, function)


# ---- Names of the enums --------------------------------------------------------

def _names(name_of: Callable[[int], Optional[bytes]]) -> Dict[str, int]:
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
# EVOREG_STOP_LIST: the short names of Result.stop_name; evoreg.STOP_BUDGET
# and so on their numbers (declared as the statuses are).
STOP_NAMES = {0: "budget", 1: "complete", 2: "converged", 3: "callback", 4: "pixel_budget"}
STOP_BUDGET: int
STOP_COMPLETE: int
STOP_CONVERGED: int
STOP_CALLBACK: int
STOP_PIXEL_BUDGET: int
globals().update({"STOP_" + name.upper(): number for number, name in STOP_NAMES.items()})
_PREPROCESS_BY_NUMBER = {v: k for k, v in PREPROCESS.items()}


def _method_preprocessing() -> Dict[int, Tuple[int, int]]:
    """{method: (the cfg.preprocess values it reads, as bits, 0 none;
    whether it runs the pyramid)} from evoreg_method_info(): what a run
    of it pre-processes with, as the tool says it (Run.preprocess)."""
    out = {}
    for number in METHODS.values():
        traits = _lib.MethodTraits(size=ctypes.sizeof(_lib.MethodTraits))
        if _LIB.evoreg_method_info(number, ctypes.byref(traits)) == 0:
            out[number] = (traits.preprocessings, traits.pyramid)
    return out


_METHOD_PREPROCESSING = _method_preprocessing()


def _preprocess_run(method: int, preprocess: int) -> str:
    """The pre-processing a run of `method` with cfg.preprocess runs (the
    tool's variant_preprocess(), from the library's traits): cfg.preprocess
    where the method reads it, else the pyramid or none by the method."""
    reads, pyramid = _METHOD_PREPROCESSING.get(method, (1 << preprocess, 0))
    if reads == 0:
        preprocess = PREPROCESS["pyramid" if pyramid == _lib.PYRAMID_ALWAYS else "none"]
    return _PREPROCESS_BY_NUMBER.get(preprocess, str(preprocess))


# Config fields whose value may be given by name.
_ENUM_FIELDS = {"method": METHODS, "preprocess": PREPROCESS, "annealing.restart": RESTARTS,
                "objective": OBJECTIVES}


def _enum_number(table: Mapping[str, int], value: Any, what: str) -> int:
    if isinstance(value, str):
        try:
            return table[value]
        except KeyError:
            raise ValueError(f"unknown {what} {value!r}; one of: "
                             + ", ".join(sorted(table, key=lambda name: table[name]))) from None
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
    without rotation. Every Pose the binding makes has its angle, a
    progress callback's best_pose too (evoreg_progress's best_angle); one
    made with angle None is a pose whose angle is not known (evaluate()
    turns it by its angle= alone).

    A named tuple of three items (x, y, s), as before rotation: unpacking,
    indexing and len() are unchanged, and angle is an attribute beside the
    items. A Pose equals another Pose when their items and angles are
    equal, and a plain tuple (x, y, s) when its angle is 0."""

    def __new__(cls, x: int, y: int, s: float, angle: Optional[float] = 0.0) -> "Pose":
        self = super().__new__(cls, x, y, s)
        object.__setattr__(self, "_angle", None if angle is None else float(angle))
        return self

    @property
    def angle(self) -> Optional[float]:
        return self.__dict__.get("_angle", 0.0)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Pose is immutable: cannot set {name!r}")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"Pose is immutable: cannot delete {name!r}")

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Pose):
            return tuple.__eq__(self, other) and self.angle == other.angle
        if isinstance(other, tuple):
            return self.angle == 0 and tuple.__eq__(self, other)
        return NotImplemented

    def __ne__(self, other: object) -> bool:
        eq = self.__eq__(other)
        return eq if eq is NotImplemented else not eq

    def __hash__(self) -> int:
        # Equal to a plain tuple's hash where it equals a plain tuple.
        return tuple.__hash__(self) if self.angle == 0 else hash((tuple(self), self.angle))

    def __repr__(self) -> str:
        return f"Pose(x={self.x!r}, y={self.y!r}, s={self.s!r}, angle={self.angle!r})"

    def __getnewargs__(self) -> Tuple[int, int, float, Optional[float]]:  # pickle, copy
        return (self.x, self.y, self.s, self.angle)

    @classmethod
    def _make(cls, iterable: typing.Iterable[Any]) -> "Pose":  # type: ignore[override]
        return cls(*iterable)

    def _replace(self, **changes: Any) -> "Pose":
        fields = self._asdict()
        unknown = set(changes) - set(fields)
        if unknown:
            raise ValueError(f"Got unexpected field names: {sorted(unknown)!r}")
        fields.update(changes)
        return type(self)(**fields)

    def _asdict(self) -> Dict[str, Any]:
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


# The verdict's thresholds (EVOREG_RELIABLE_SCORE, EVOREG_RELIABLE_RIVAL_RATIO
# of include/evoreg.h; the tests compare them): reliable needs score >= 0.8
# and 1 - rival_score >= 2 (1 - score), and settled.
RELIABLE_SCORE = 0.8
RELIABLE_RIVAL_RATIO = 2.0


@dataclasses.dataclass(frozen=True)
class Run:
    """What a run was given and took, beside what it found: the parts of
    `evoreg register`'s text that a Result's other fields do not tell."""
    preprocess: str                  # the pre-processing that ran: "pyramid", "grid", "none"
    budget: int                      # most evaluations at full resolution (evoreg_budget())
    pixel_budget: int                # most pixel comparisons, 0 none (cfg.pixel_budget)
    angles: Tuple[float, float]      # the turns searched, degrees (cfg.angle_min, angle_max)
    mask: str                        # "none", "alpha" (the template's), "array" (mask=)
    certify: bool                    # a proof was asked for (cfg.certify)
    workspace: int                   # bytes of workspace the run took
    workspace_limit: int             # most it might take, 0 none (cfg.workspace_limit)


@dataclasses.dataclass(frozen=True, repr=False)
class Result:
    """What evoreg.register() found (evoreg_result). Its repr (and str) is
    the text `evoreg register` prints for the same run, line for line (see
    _text_lines())."""
    pose: Pose
    footprint: Tuple[int, int]          # (fw, fh)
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
    centre: Optional[Tuple[float, float]] = None
    # What the run was given (None in a Result made by hand). Not compared:
    # two Results are equal when they found the same.
    run: Optional[Run] = dataclasses.field(default=None, compare=False)

    @classmethod
    def _from_c(cls, r: Any, method: str, objective: str, run: Run) -> "Result":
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
                   certified=bool(r.certified), centre=(r.centre_x, r.centre_y), run=run)

    def __repr__(self) -> str:
        return "\n".join(_text_lines(self))


def _text_lines(r: Result) -> List[str]:
    """The lines tools/cmd_register.c's print_text() prints for a run, with
    its formats: the pose, the verdict, the proof (if asked or given), what
    ran and its work, the pixel comparisons, the workspace. Where the tool
    names its preset (annealing/keep-best) the method alone; the mask is
    "alpha" (the template's) or "array" (mask=; the tool's "file"); the
    time is never printed (the tool's only with --timing). A Result without
    its Run leaves out what the Run tells."""
    run = r.run
    turns = run is not None and run.angles != (0.0, 0.0)
    if r.evaluations == 0:
        lines = ["no pose: nothing was evaluated at full resolution"]
    else:
        x, y, s = r.pose
        fw, fh = r.footprint
        # The angle as the tool prints it: -0 as 0; not known in a hand-made
        # Result of a run with rotation (angle None).
        angle = f" angle={(r.pose.angle or 0.0) + 0.0:.6g}" if turns else ""
        lines = [f"x={x} y={y} s={s:.6g}{angle} footprint {fw}x{fh} "
                 f"centre ({x + 0.5 * fw:.1f}, {y + 0.5 * fh:.1f}) error {r.error:.6g}"]
    v = r.verdict
    rival = "none" if v.rival_score == -1.0 else f"{v.rival_score:.4f}"
    lines.append(f"verdict: {'reliable' if v.reliable else 'not reliable'}, score {v.score:.4f}, "
                 f"rival {rival}, {'settled' if v.settled else 'not settled'} (thresholds: "
                 f"score >= {RELIABLE_SCORE:g}, 1 - rival >= {RELIABLE_RIVAL_RATIO:g} "
                 "(1 - score), settled)")
    if r.certified or (run is not None and run.certify):
        over = ("every footprint, position and angle of the proof's grid"
                if run is not None and run.angles[0] != run.angles[1] else "every footprint and position")
        lines.append("proof: " + (f"certified, the objective's exact minimum over {over}" if r.certified
                                  else "not finished within the budget"))
    if run is None:
        lines.append(f"{r.method} (objective {r.objective}): {r.evaluations} evaluations at full "
                     f"resolution and {r.preprocess_evaluations} coarse; {r.stop_text}")
        lines.append(f"pixel comparisons: {r.pixel_comparisons}, "
                     f"{r.preprocess_pixel_comparisons} of them coarse")
        return lines
    mask = "" if run.mask == "none" else f", mask {run.mask}"
    angles = f", angles {run.angles[0]:g},{run.angles[1]:g}" if turns else ""
    lines.append(f"{r.method} ({run.preprocess}, objective {r.objective}{mask}{angles}): "
                 f"{r.evaluations} evaluations at full resolution (budget {run.budget}) and "
                 f"{r.preprocess_evaluations} coarse; {r.stop_text}")
    pixel_budget = f"budget {run.pixel_budget}" if run.pixel_budget else "no budget"
    lines.append(f"pixel comparisons: {r.pixel_comparisons}, {r.preprocess_pixel_comparisons} "
                 f"of them coarse ({pixel_budget})")
    limit = f"limit {run.workspace_limit}" if run.workspace_limit else "no limit"
    lines.append(f"workspace: {run.workspace} bytes ({limit})")
    return lines


@dataclasses.dataclass(frozen=True)
class Evaluation:
    """The objective at one pose (evoreg_evaluation)."""
    error: float
    footprint: typing.Tuple[int, int]   # (fw, fh)
    n_in: int                           # footprint pixels inside the scene
    n_out: int                          # and outside it


# ---- Arguments -------------------------------------------------------------------

ANGLE_LIMIT = 180.0  # cfg.angle_min and angle_max lie in [-180, 180] degrees


def _angles(angles: Sequence[float]) -> Tuple[float, float]:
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
    out: List[float] = []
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
    return out[0], out[1]


def _int32(value: Any, what: str) -> int:
    try:
        v = operator.index(value)
    except TypeError:
        raise TypeError(f"{what} must be an integer, got {type(value).__name__}") from None
    if not -2**31 <= v <= _INT32_MAX:
        raise ValueError(f"{what} = {v} does not fit a 32-bit int")
    return v


def _real(value: Any, what: str) -> float:
    if not isinstance(value, numbers.Real):
        raise TypeError(f"{what} must be a real number, got {type(value).__name__}")
    return float(value)


# ---- Images: gray, colour, alpha -------------------------------------------------

# A colour pixel's gray, as the tool's image loader (stb_image's
# stbi__compute_y, tools/image_io.h) makes it of a PNG's: the BT.601 weights
# in eighths of 256, truncated, (77 R + 150 G + 29 B) >> 8, so that a colour
# array registers as the tool registers the PNG it came from.
GRAY_WEIGHTS = (77, 150, 29)
GRAY_SHIFT = 8
# The channels of a 3-D array: what each count holds, in order.
_CHANNELS = {1: "gray", 2: "gray, alpha", 3: "R, G, B", 4: "R, G, B, alpha"}
# A PIL image's modes whose array is one of those (the others' arrays are
# palette indices, another colour space, padding for alpha or not uint8).
_PIL_MODES = ("L", "LA", "RGB", "RGBA")


def _pil_mode(image: Any, what: str) -> Optional[str]:
    """A PIL-like image's mode (an object with __array_interface__ and a
    str mode), refused where its array is no gray or R, G, B; None for any
    other array-like."""
    if isinstance(image, np.ndarray):  # np.memmap has a mode of its own, "r+"
        return None
    mode = getattr(image, "mode", None)
    if not isinstance(mode, str) or not hasattr(image, "__array_interface__"):
        return None
    if mode not in _PIL_MODES:
        raise TypeError(f"{what} is an image of mode {mode!r}, whose array is not gray, or "
                        f"R, G, B with or without alpha (modes {', '.join(_PIL_MODES)}): "
                        "convert it first, image.convert('RGBA') (transparency kept) or "
                        "image.convert('L')")
    return mode


def _planes(image: Any, what: str) -> Tuple[GrayArray, Optional[GrayArray]]:
    """(gray, alpha) of an image argument: a uint8 array-like of shape
    (height, width), gray, or (height, width, C) with the channels of
    _CHANNELS[C]; gray the 2-D array to register (the image itself where it
    is 2-D, channel 0 of C = 1 or 2, else GRAY_WEIGHTS' new array), alpha
    the last channel's view for C = 2 and 4, else None."""
    _pil_mode(image, what)
    a = image if isinstance(image, np.ndarray) else np.asarray(image)
    if a.dtype != np.uint8:
        raise TypeError(f"{what} must be an array of dtype uint8, got dtype {a.dtype}"
                        + ("" if isinstance(image, np.ndarray) else
                           f" (from {type(image).__name__})"))
    if a.ndim == 2:
        return a, None
    if a.ndim != 3 or a.shape[2] not in _CHANNELS:
        kinds = [f"{c} ({name})" for c, name in _CHANNELS.items()]
        raise ValueError(f"{what} must be 2-D (height, width), or (height, width, C) with C = "
                         f"{', '.join(kinds[:-1])} or {kinds[-1]}; got {a.ndim}-D shape "
                         f"{a.shape}")
    channels = a.shape[2]
    gray = a[..., 0] if channels <= 2 else _gray_of_rgb(a)
    return gray, (a[..., channels - 1] if channels in (2, 4) else None)


def _gray_of_rgb(a: GrayArray) -> GrayArray:
    """GRAY_WEIGHTS' gray of a[..., :3], a new 2-D uint8 array; in uint16,
    which holds the sum (at most 256 x 255)."""
    gray = a[..., 0].astype(np.uint16)
    gray *= GRAY_WEIGHTS[0]
    term = np.empty_like(gray)
    for k in (1, 2):
        term[...] = a[..., k]
        term *= GRAY_WEIGHTS[k]
        gray += term
    gray >>= GRAY_SHIFT
    return gray.astype(np.uint8)


def to_gray(image: ImageLike) -> GrayArray:
    """The 2-D uint8 array that register() and evaluate() read of `image`:
    a (height, width) array itself (np.asarray's); of (height, width, 3)
    R, G, B or (height, width, 4) R, G, B, alpha a new array of the tool's
    gray (evoreg register's, stb_image's), (77 R + 150 G + 29 B) >> 8,
    truncated; of (height, width, 2) gray, alpha or (height, width, 1) the
    gray channel. A PIL image is read through np.asarray() (modes L, LA,
    RGB, RGBA; any other raises TypeError: convert it first). The alpha is
    not in the gray: a template's is its mask (register()'s mask=)."""
    return _planes(image, "image")[0]


def _image(array: Any, what: str) -> Tuple[_lib.Image, GrayArray]:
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
        raise ValueError(f"{what} must be 2-D (height, width), got {a.ndim}-D shape {a.shape}"
                         + (" (evoreg.to_gray() makes a colour image gray)"
                            if a.ndim == 3 and what == "image" else ""))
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


def _walk_fields(struct: Any, prefix: str = "") -> typing.Iterator[Tuple[str, Any]]:
    for name, ctype in struct._fields_:
        if isinstance(ctype, type) and issubclass(ctype, ctypes.Structure):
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
_UNSIGNED = {ctypes.c_uint32: 32, ctypes.c_uint64: 64}


def _mask(mask: Any, tmpl: _lib.Image) -> Tuple[_lib.Image, Optional[GrayArray]]:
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


class _Inputs(typing.NamedTuple):
    scene: _lib.Image
    template: _lib.Image
    mask: _lib.Image
    keep: Tuple[Any, ...]   # the arrays the images point into: alive for the call
    mask_source: str        # Run.mask: "none", "alpha", "array"


def _inputs(scene: Any, template: Any, mask: Any) -> _Inputs:
    """The images of the arguments scene, template and mask, as the tool
    takes its files: a scene's alpha is dropped, a template's is its mask
    unless mask= is given (an array) or False (none: every pixel counts,
    the tool's --no-mask)."""
    s_gray, _ = _planes(scene, "scene")
    t_gray, alpha = _planes(template, "template")
    s_img, s_keep = _image(s_gray, "scene")
    t_img, t_keep = _image(t_gray, "template")
    if isinstance(mask, (bool, np.bool_)):
        if mask:
            raise TypeError("mask=True means nothing: give an array of the template's shape "
                            "(nonzero counts), None (the template's alpha, if it has one) or "
                            "False (every pixel counts)")
        mask, source = None, "none"
    elif mask is None and alpha is not None:
        mask, source = alpha, "alpha"
    elif mask is None:
        _no_unseen_transparency(template)
        source = "none"
    else:
        source = "array"
    m_img, m_keep = _mask(mask, t_img)
    return _Inputs(s_img, t_img, m_img, (s_keep, t_keep, m_keep), source)


def _no_unseen_transparency(template: Any) -> None:
    """Refuse a PIL-like template whose transparency its array does not
    hold (a gray or RGB PNG's tRNS colour, in info["transparency"]): the
    tool would take it as the mask, the array would count every pixel."""
    info = getattr(template, "info", None)
    if (_pil_mode(template, "template") in ("L", "RGB") and isinstance(info, dict)
            and info.get("transparency") is not None):
        raise ValueError("the template, an image of mode "
                         f"{template.mode!r}, has a transparent colour (info['transparency']) "
                         "that its array does not hold: convert it, template.convert('LA') "
                         "or ('RGBA'), for its transparency as the mask (as the tool takes "
                         "the PNG's), or give mask=False to count every pixel")


class Bounds(typing.NamedTuple):
    """The inclusive range of the footprint's top-left corner, in scene
    pixels (cfg.x_min, y_min, x_max, y_max), in the order of the tool's
    --bounds X0,Y0,X1,Y1: Bounds(x0, y0, x1, y1), or by name,
    Bounds(x_min=0, x_max=150, y_min=0, y_max=150)."""
    x_min: int
    y_min: int
    x_max: int
    y_max: int


_BOUND_NAMES = Bounds._fields


def _bounds(bounds: Any) -> Dict[str, Any]:
    """{x_min: ..., y_min: ..., x_max: ..., y_max: ...} of the bounds=
    argument: by name (a Bounds, a mapping with those four keys, any
    object with those four attributes: another named tuple), never by
    position alone. A plain sequence of four is refused: it meant (x_min,
    x_max, y_min, y_max) here before, (x0, y0, x1, y1) in the tool."""
    usage = ("bounds must be evoreg.Bounds(x0, y0, x1, y1) (the tool's --bounds order), or name "
             "the four: evoreg.Bounds(x_min=..., y_min=..., x_max=..., y_max=...), a dict or "
             "another named tuple with the keys x_min, y_min, x_max, y_max")
    if isinstance(bounds, collections.abc.Mapping):
        keys = set(bounds)
        if keys != set(_BOUND_NAMES):
            missing = [k for k in _BOUND_NAMES if k not in keys]
            other = sorted(map(repr, keys - set(_BOUND_NAMES)))
            raise ValueError(f"{usage}; got a mapping"
                             + (f" without {', '.join(missing)}" if missing else "")
                             + (" and" if missing and other else "")
                             + (f" with {', '.join(other)}" if other else ""))
        return {name: bounds[name] for name in _BOUND_NAMES}
    if all(hasattr(bounds, name) for name in _BOUND_NAMES):
        return {name: getattr(bounds, name) for name in _BOUND_NAMES}
    if isinstance(bounds, (str, bytes)) or not isinstance(bounds, collections.abc.Iterable):
        raise TypeError(f"{usage}; got {type(bounds).__name__} {bounds!r}")
    items = tuple(bounds)
    if len(items) == 4:
        a, b, c, d = items
        raise TypeError(
            f"bounds={bounds!r}, four numbers by position, is ambiguous: earlier versions of "
            f"this binding read them as (x_min, x_max, y_min, y_max), x in [{a}, {b}] and y "
            f"in [{c}, {d}], the tool's --bounds reads X0,Y0,X1,Y1, x in [{a}, {c}] and y in "
            f"[{b}, {d}]; say which: evoreg.Bounds({a}, {b}, {c}, {d}) (the tool's order), or "
            f"by name, evoreg.Bounds(x_min={a}, x_max={b}, y_min={c}, y_max={d}) (the old "
            "reading)")
    raise TypeError(f"{usage}; got {type(bounds).__name__} of {len(items)} items: {bounds!r}")


def _set_field(cfg: _lib.Config, name: Any, value: Any) -> None:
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


def _config(scene: _lib.Image, tmpl: _lib.Image, method: str = "auto", preprocess: Any = None,
            scale_min: Any = None, scale_max: Any = None, bounds: Any = None,
            budget: Any = None, pixel_budget: Any = None, seed: Any = None,
            penalty: Any = None, swarm_preset: Any = None, objective: Any = None,
            config: Any = None, mask: Optional[_lib.Image] = None,
            angles: Any = None) -> _lib.Config:
    """evoreg_config_init() for the images, then the keywords, then config;
    mask: the evoreg_image of _mask() (None: evoreg_config_init()'s, none);
    angles: (angle_min, angle_max) (None: evoreg_config_init()'s, [0, 0])."""
    cfg = _lib.Config()
    _check(_LIB.evoreg_config_init(ctypes.byref(cfg), scene.width, scene.height,
                                   tmpl.width, tmpl.height), "evoreg_config_init")
    assert cfg.size == ctypes.sizeof(_lib.Config)  # the layout check made it so
    fields: Dict[str, Any] = {"method": _enum_number(METHODS, method, "method")}  # value
    keyword = {"method": "method"}                                 # field: its keyword
    for name, table, value in (("preprocess", PREPROCESS, preprocess),
                               ("objective", OBJECTIVES, objective)):
        if value is not None:
            fields[name] = _enum_number(table, value, name)
            keyword[name] = name
    if swarm_preset is not None:
        _check(_LIB.evoreg_swarm_set_preset(
            ctypes.byref(cfg.swarm),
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
        fields.update(_bounds(bounds))
        keyword.update(dict.fromkeys(_BOUND_NAMES, "bounds"))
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


def _workspace(cfg: _lib.Config, scene: _lib.Image,
               tmpl: _lib.Image) -> Tuple[GrayArray, int]:
    need = ctypes.c_size_t()
    _check(_LIB.evoreg_workspace_size(ctypes.byref(cfg), scene.width, scene.height,
                                      tmpl.width, tmpl.height, ctypes.byref(need)),
           "evoreg_workspace_size")
    return np.empty(max(need.value, 1), dtype=np.uint8), need.value


# ---- The API ---------------------------------------------------------------------

# The progress callback: progress(evaluations, best_error, best_pose) -> bool.
ProgressCallback = Callable[[int, float, Pose], Any]


class NamedBounds(typing.Protocol):
    """An object with the four bounds by name: another named tuple."""
    @property
    def x_min(self) -> int: ...
    @property
    def y_min(self) -> int: ...
    @property
    def x_max(self) -> int: ...
    @property
    def y_max(self) -> int: ...


# bounds=: a Bounds, or by name (a mapping, another named tuple).
BoundsLike = Union[Bounds, Mapping[str, int], NamedBounds]


def register(scene: ImageLike, template: ImageLike, method: str = "auto", *,
             preprocess: Optional[str] = None, scale_min: Optional[float] = None,
             scale_max: Optional[float] = None, bounds: Optional[BoundsLike] = None,
             budget: Optional[int] = None, pixel_budget: Optional[int] = None,
             seed: Optional[int] = None, penalty: Optional[float] = None,
             swarm_preset: Optional[str] = None, objective: Optional[str] = None,
             mask: Union[None, bool, npt.ArrayLike] = None,
             angles: Optional[Tuple[float, float]] = None,
             config: Optional[Mapping[str, Any]] = None,
             progress: Optional[ProgressCallback] = None) -> Result:
    """Register `template` into `scene` and return a Result; print it for
    the text `evoreg register` prints.

    scene, template: uint8 array-likes (a PIL image too): (height, width)
    gray, (height, width, 3) R, G, B or (height, width, 4) R, G, B, alpha,
    made gray by the tool's rule, (77 R + 150 G + 29 B) >> 8 (to_gray()).
    The scene's alpha is not read; the template's is its mask (nonzero
    alpha counts, as the tool takes a PNG template's) unless mask= says
    otherwise. method: "auto" (default), "simplex", "annealing", "genetic",
    "swarm" or "exhaustive". preprocess: "none", "grid" or "pyramid" (the
    methods' own default otherwise). scale_min, scale_max: the scale
    limits. bounds: the range of the footprint's top-left corner, by name
    or in the tool's order: evoreg.Bounds(x0, y0, x1, y1),
    Bounds(x_min=..., y_min=..., x_max=..., y_max=...), or a dict with
    those keys; a plain sequence of four raises TypeError (it meant
    (x_min, x_max, y_min, y_max) before). budget: most evaluations;
    pixel_budget: most pixel comparisons (0: no limit); seed; penalty: the
    error per footprint pixel off the scene. swarm_preset: "paper" or
    "constriction". objective: "ssd" or "zncc" (evoreg.OBJECTIVES; default
    evoreg_config_init()'s, "zncc" where built), Result.objective says
    which ran. mask: which template pixels count, a 2-D bool or integer
    array-like of the template's shape whose nonzero elements count (an
    occluder's or a background's pixels 0); None (the default) for the
    template's alpha if it has one, else all; False for all, its alpha
    ignored (the tool's --no-mask). The objective, the search and the
    verdict then read only the footprint pixels that count
    (include/evoreg.h, the mask field). A mask of another shape raises
    ValueError naming both shapes, before the library is called; one with
    no nonzero element evoreg.Error ERR_MASK (from the library); an
    all-nonzero mask gives the results of none. angles: (min, max), the
    range of the footprint's turn in degrees, -180 <= min <= max <= 180
    (cfg.angle_min, angle_max; positive angles turn clockwise on screen, y
    down); None (the default) for [0, 0], no rotation; (-180, 180) for any
    turn. The result's pose.angle says the turn found, its centre the
    point turned about (include/evoreg.h, evoreg_turned_pose). Anything but
    two finite numbers in that order and range raises TypeError or
    ValueError before the library is called. With rotation the library
    refuses (evoreg.Error ERR_CONFIG) the simplex's grid pre-processing;
    the exhaustive method and certify prove over a grid of angles (a step
    that moves the rim at most half a pixel), not the continuous angle,
    slowly (README, "The API in short"); the default budget (None: the library's,
    evoreg_budget()) is 4000 evaluations with rotation, 1000 without
    (README, Turned templates). config: any other field of
    evoreg_config by its C name, e.g. {"swarm.inertia": 0.7,
    "cache_slots": 8} (enum fields take names too). Unset values keep
    evoreg_config_init()'s defaults for the images' sizes.

    progress: a callable progress(evaluations, best_error, best_pose) -> bool
    called as the run goes; a true return stops it (stop_name "callback").
    An exception raised by it stops the run and is re-raised here. Its
    best_pose carries the best pose's angle (evoreg_progress's
    best_angle): 0.0 without rotation, with it the turn at which the best
    so far lies, so that evaluate() at best_pose (with the run's objective
    and mask) gives best_error again.
    """
    return _run(scene, template, method, preprocess, scale_min, scale_max, bounds, budget,
                pixel_budget, seed, penalty, swarm_preset, objective, mask, config,
                progress, angles=angles)[0]


MAX_MATCHES = 16  # EVOREG_MAX_CANDIDATES: the most matches register_all() returns


def register_all(scene: ImageLike, template: ImageLike, matches: int = 4,
                 method: str = "auto", *, min_score: Optional[float] = None,
                 preprocess: Optional[str] = None, scale_min: Optional[float] = None,
                 scale_max: Optional[float] = None, bounds: Optional[BoundsLike] = None,
                 budget: Optional[int] = None, pixel_budget: Optional[int] = None,
                 seed: Optional[int] = None, penalty: Optional[float] = None,
                 swarm_preset: Optional[str] = None, objective: Optional[str] = None,
                 mask: Union[None, bool, npt.ArrayLike] = None,
                 angles: Optional[Tuple[float, float]] = None,
                 config: Optional[Mapping[str, Any]] = None,
                 progress: Optional[ProgressCallback] = None) -> List[Result]:
    """Every instance of `template` in `scene` (evoreg_register_all): a list
    of up to `matches` (1..MAX_MATCHES) Results, the first register()'s for
    the same arguments, the others from a search for every instance (the
    pyramid search's, each band's candidates carried to full resolution)
    and the registration's candidates, best error first, no two the same
    match (evoreg.h, "Every instance").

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
                int(matches), angles=angles)


def _run(scene: Any, template: Any, method: Any, preprocess: Any, scale_min: Any,
         scale_max: Any, bounds: Any, budget: Any, pixel_budget: Any, seed: Any,
         penalty: Any, swarm_preset: Any, objective: Any, mask: Any, config: Any,
         progress: Any, matches: Optional[int] = None, angles: Any = None) -> List[Result]:
    """register()'s call (matches None: evoreg_register) or register_all()'s."""
    images = _inputs(scene, template, mask)
    cfg = _config(images.scene, images.template, method, preprocess, scale_min, scale_max,
                  bounds, budget, pixel_budget, seed, penalty, swarm_preset, objective, config,
                  images.mask, angles)
    raised: List[BaseException] = []
    callback = None
    if progress is not None:
        if not callable(progress):
            raise TypeError(f"progress must be callable, got {type(progress).__name__}")

        def trampoline(_user: Any, p: Any) -> int:
            if raised:
                return 1
            try:
                pr = p.contents
                pose = Pose(pr.best_pose.x, pr.best_pose.y, pr.best_pose.s, pr.best_angle)
                return 1 if progress(pr.evaluations, pr.best_error, pose) else 0
            except BaseException as e:  # KeyboardInterrupt too: stop, re-raise below
                raised.append(e)
                return 1
        callback = _lib.ProgressFn(trampoline)
        cfg.progress = callback
    workspace, size = _workspace(cfg, images.scene, images.template)
    out = (_lib.Result * (matches or 1))()
    count = ctypes.c_uint32(1)
    s_ref, t_ref, c_ref = (ctypes.byref(x) for x in (images.scene, images.template, cfg))
    # The GIL is released for the call; the callback takes it back.
    if matches is None:
        name = "evoreg_register"
        st = _LIB.evoreg_register(s_ref, t_ref, c_ref, workspace.ctypes.data, size, out)
    else:
        name = "evoreg_register_all"
        st = _LIB.evoreg_register_all(s_ref, t_ref, c_ref, workspace.ctypes.data, size, out,
                                      matches, ctypes.byref(count))
    mask_source = images.mask_source
    del images, workspace, callback
    if raised:
        raise raised[0]
    _check(st, name)
    method_name = _METHOD_BY_NUMBER.get(cfg.method, str(cfg.method))
    objective_name = _OBJECTIVE_BY_NUMBER.get(cfg.objective, str(cfg.objective))
    run = Run(preprocess=_preprocess_run(cfg.method, cfg.preprocess),
              budget=_LIB.evoreg_budget(ctypes.byref(cfg)),
              pixel_budget=cfg.pixel_budget, angles=(cfg.angle_min, cfg.angle_max),
              mask=mask_source, certify=bool(cfg.certify), workspace=size,
              workspace_limit=cfg.workspace_limit)
    return [Result._from_c(out[k], method_name, objective_name, run)
            for k in range(count.value)]


def evaluate(scene: ImageLike, template: ImageLike,
             pose: Union[Pose, Tuple[int, int, float], Sequence[Any]], *,
             angle: Optional[float] = None, angles: Optional[Tuple[float, float]] = None,
             scale_min: Optional[float] = None, scale_max: Optional[float] = None,
             penalty: Optional[float] = None, objective: Optional[str] = None,
             mask: Union[None, bool, npt.ArrayLike] = None,
             config: Optional[Mapping[str, Any]] = None) -> Evaluation:
    """The objective at pose (x, y, s): an Evaluation (error, footprint,
    n_in, n_out). scene and template as for register() (gray, RGB or
    RGBA). s must lie within the scale limits (by default
    evoreg_config_init()'s for the images, else evoreg.Error ERR_POSE).
    objective: "ssd" or "zncc", and mask, as for register() (the template's
    alpha by default); with a mask the error reads only the footprint
    pixels that count, and n_in, n_out count those alone (at scale 1 the
    mask's nonzero pixels inside and outside the scene).

    angle: the footprint turned about its centre by `angle` degrees
    (evoreg_evaluate_turned; positive clockwise on screen, y down); a Pose
    whose angle is not 0 (a result's) gives its own, and angle= then must
    agree with it. Without an angle, evoreg_evaluate; angle 0 gives its
    results exactly. footprint stays the unturned (fw, fh); n_in and n_out
    count the turned footprint's pixels. The angle must lie within angles
    (register()'s argument), which without angles= or a config angle_min,
    angle_max is [-180, 180] for an angle other than 0, else [0, 0];
    outside it (or not finite) evoreg.Error ERR_POSE."""
    images = _inputs(scene, template, mask)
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
    config_keys = set(config.keys()) if isinstance(config, collections.abc.Mapping) else set()
    if (angles is None and angle is not None and angle != 0 and
            not {"angle_min", "angle_max"} & config_keys):
        angles = (-ANGLE_LIMIT, ANGLE_LIMIT)
    cfg = _config(images.scene, images.template, scale_min=scale_min, scale_max=scale_max,
                  penalty=penalty, objective=objective, config=config, mask=images.mask,
                  angles=angles)
    workspace, size = _workspace(cfg, images.scene, images.template)
    out = _lib.Evaluation()
    s_ref, t_ref, c_ref = (ctypes.byref(v) for v in (images.scene, images.template, cfg))
    if angle is None:
        name = "evoreg_evaluate"
        st = _LIB.evoreg_evaluate(s_ref, t_ref, c_ref, _lib.Pose(x, y, s),
                                  workspace.ctypes.data, size, ctypes.byref(out))
    else:
        name = "evoreg_evaluate_turned"
        st = _LIB.evoreg_evaluate_turned(s_ref, t_ref, c_ref, _lib.TurnedPose(x, y, s, angle),
                                         workspace.ctypes.data, size, ctypes.byref(out))
    del images, workspace
    _check(st, name)
    return Evaluation(out.error, (out.fw, out.fh), out.n_in, out.n_out)


def footprint(width: int, height: int, s: float) -> Tuple[int, int]:
    """(fw, fh) of a width x height template at scale s:
    max(1, round(width * s)) by max(1, round(height * s)), halves up."""
    fw, fh = ctypes.c_int32(), ctypes.c_int32()
    _check(_LIB.evoreg_footprint(_int32(width, "width"), _int32(height, "height"),
                                 _real(s, "s"), ctypes.byref(fw), ctypes.byref(fh)),
           "evoreg_footprint")
    return fw.value, fh.value


def distance(width: int, height: int, a: Union[Pose, Sequence[Any]],
             b: Union[Pose, Sequence[Any]]) -> float:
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
                                poses[0], poses[1], ctypes.byref(d)), "evoreg_distance")
    return d.value


def resample(image: npt.ArrayLike, width: int, height: int) -> GrayArray:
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
    st = _LIB.evoreg_resample(ctypes.byref(src), dst.ctypes.data, width, height, width)
    del keep
    _check(st, "evoreg_resample")
    return dst


def version() -> str:
    """The loaded library's version, "major.minor.patch" (evoreg_version)."""
    n = _LIB.evoreg_version()
    return f"{n // 10000}.{n // 100 % 100}.{n % 100}"


__version__ = version()
