"""The package's base: the errors and their status mapping, the cffi
handles (ffi, lib), the parameter types, and the helpers that pass
arguments and arrays to C and check options. It imports nothing of the
package, so every other module can import it (see __init__.py's order)."""
import inspect
import math
import sys
from typing import (Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple, TypedDict,
                    TypeVar, Union, cast)

import numpy as np
import numpy.typing as npt

from ._scm_cffi import ffi, lib

# Imported at run time, not only for a type checker, so that
# typing.get_type_hints resolves every annotation (`**refused:
# Unpack[NoOtherKeywords]`); the layers above import it from here.
if sys.version_info >= (3, 11):
    from typing import Unpack
else:
    from typing_extensions import Unpack

__all__ = ["Error", "InvalidArgument", "NoMemory", "SizeMismatch", "NotFinite", "UnknownName",
           "OutOfRange", "InvalidComplex", "NotInComplex", "Mismatch", "LimitExceeded",
           "Unsupported", "NumericError", "IOFailure", "live_allocations"]

# The types of the public API's parameters (py.typed: a user's mypy checks them).
Key = Union[int, str]                               # a name, or its index
Numbers = Union[Sequence[float], npt.NDArray[Any]]  # reals: a list, a tuple, an array
FloatArray = npt.NDArray[np.float64]                # what the library's numbers come back as
Params = Optional[Sequence[Key]]                    # parameters by name or index; None: all


class Error(Exception):
    """A call that libscm refused. `status` is the C status name
    ("SCM_ERR_NOT_FINITE"), the message the library's own."""

    def __init__(self, message: str, status: str) -> None:
        super().__init__(message)
        self.status = status


class InvalidArgument(Error, ValueError):
    """An argument is missing, malformed or out of its domain."""


class NoMemory(Error, MemoryError):
    """An allocation failed; nothing changed."""


class SizeMismatch(Error, ValueError):
    """An array has the wrong number of elements."""


class NotFinite(Error, ValueError):
    """A number is NaN or infinite."""


class UnknownName(Error, KeyError):
    """No symbol, factor, parameter or point has that name."""

    def __str__(self) -> str:  # KeyError would quote the message
        return self.args[0]


class OutOfRange(Error, IndexError):
    """An index is past the end."""


class InvalidComplex(Error, ValueError):
    """Symbols and simplices do not form a valid complex."""


class NotInComplex(Error, ValueError):
    """Weights describe no point of the complex."""


class Mismatch(Error, ValueError):
    """Two objects do not fit together (spaces, structures)."""


class LimitExceeded(Error, ValueError):
    """A size is past one of the library's limits."""


class Unsupported(Error, NotImplementedError):
    """This build or version cannot do that."""


class NumericError(Error, ArithmeticError):
    """A numerical routine failed (an SVD that did not converge)."""


class IOFailure(Error, OSError):
    """A file or stream could not be read or written."""


_CLASSES = {
    lib.SCM_ERR_INVALID_ARGUMENT: InvalidArgument, lib.SCM_ERR_NO_MEMORY: NoMemory,
    lib.SCM_ERR_SIZE: SizeMismatch, lib.SCM_ERR_NOT_FINITE: NotFinite,
    lib.SCM_ERR_UNKNOWN_NAME: UnknownName, lib.SCM_ERR_OUT_OF_RANGE: OutOfRange,
    lib.SCM_ERR_INVALID_COMPLEX: InvalidComplex, lib.SCM_ERR_NOT_IN_COMPLEX: NotInComplex,
    lib.SCM_ERR_MISMATCH: Mismatch, lib.SCM_ERR_LIMIT: LimitExceeded,
    lib.SCM_ERR_UNSUPPORTED: Unsupported, lib.SCM_ERR_NUMERIC: NumericError,
    lib.SCM_ERR_IO: IOFailure,
}


def _err():
    return ffi.new("scm_error *")


# Spare error structs for _call: allocating one per call cost as much as a
# small evaluation. A call takes one off the list while it runs (list.pop
# and list.append are atomic), so each thread, and each call made from a
# callback inside another, has its own.
_spare_errors: List[Any] = []


def _check(status, err):
    if status != lib.SCM_OK:
        name = ffi.string(lib.scm_status_name(status)).decode()
        raise _CLASSES.get(status, Error)(ffi.string(err.message).decode(), name)


def _call(fn, *args):
    """fn(*args, err), raising on failure; a call that fails keeps its
    error struct for the exception's message."""
    err = _spare_errors.pop() if _spare_errors else _err()
    status = fn(*args, err)
    if status != 0:  # SCM_OK
        _check(status, err)
    _spare_errors.append(err)


def live_allocations() -> int:
    """Allocations the bindings made through libscm and have not freed yet."""
    return lib.scm_py_live_allocations()


def _sequence(items: object, what: str) -> List[Any]:
    """items as a list: a sequence of names (or indices), refused when it is
    one string, which list() would split into one-letter names."""
    if isinstance(items, (str, bytes)):
        raise TypeError(f"{what}: expected a sequence of names, got the string {items!r} "
                        f"(write [{items!r}] for one name)")
    try:
        return list(cast(Iterable[Any], items))
    except TypeError:
        raise TypeError(f"{what}: expected a sequence of names, got "
                        f"{type(items).__name__}") from None


def _names(strings: object, what: str = "names"):
    """char*[] for a sequence of names, and the buffers that must outlive
    the call."""
    keep = []
    for i, s in enumerate(_sequence(strings, what)):
        if not isinstance(s, str):
            raise TypeError(f"{what}[{i}]: expected a name (a string), got {s!r}")
        keep.append(ffi.new("char[]", s.encode("utf-8")))
    return ffi.new("char *[]", keep), keep


def _whole(value: object, name: str) -> int:
    """An integer option (not 2.5, "3" or True), in C's int range."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name}: expected an integer, got {value!r}")
    if not -2**31 <= value < 2**31:  # cffi's own words would not name the option
        raise ValueError(f"{name}: {value} is out of range")
    return int(value)


def _real(value: object, name: str) -> float:
    """A number option (not a string or a bool, which float() would take)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name}: expected a number, got {value!r}")
    return float(value)


class NoOtherKeywords(TypedDict):
    """No keys: what **refused of the functions with options is typed as,
    so that a type checker refuses a keyword they do not take ("did you
    mean ...?") while at run time it lands in refused, for _refuse."""


_F = TypeVar("_F", bound=Callable[..., Any])


def _refusing_others(fn: _F) -> _F:
    """Marks fn, whose last parameter **refused catches the keywords it has
    no parameter for, and which begins with `if refused: _refuse(...)`:
    Python's own TypeError would name the stranger but not the keywords fn
    takes. fn itself is returned (nothing is added to a call); its
    signature, as inspect shows it, leaves **refused out."""
    kinds = (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    signature = inspect.signature(fn)
    fn.__scm_keywords__ = tuple(  # type: ignore[attr-defined]
        n for n, p in signature.parameters.items() if p.kind in kinds and n != "self")
    fn.__signature__ = signature.replace(  # type: ignore[attr-defined]
        parameters=[p for p in signature.parameters.values()
                    if p.kind != inspect.Parameter.VAR_KEYWORD])
    return fn


def _refuse(fn: Callable[..., Any], refused: Dict[str, Any]) -> None:
    """The TypeError for keywords fn (marked by _refusing_others) does not
    take, naming them and listing the ones it does."""
    strangers = ", ".join(repr(k) for k in refused)
    raise TypeError(f"scm.{fn.__qualname__}() has no keyword argument {strangers}; its "
                    f"keywords are {', '.join(fn.__scm_keywords__)}")  # type: ignore[attr-defined]


def _string(cdata):
    return ffi.string(cdata).decode("utf-8") if cdata != ffi.NULL else None


def _name_list(count_fn, name_fn, ptr) -> Tuple[str, ...]:
    """The names of an object's symbols, factors, parameters or points
    (every index below the count has one)."""
    return tuple(ffi.string(name_fn(ptr, i)).decode("utf-8") for i in range(count_fn(ptr)))


_F64 = np.dtype(np.float64)  # numpy's own, so `is` tells most arrays apart fast


def _in(array, name: str, length: Optional[int] = None):
    """A float64 C-contiguous buffer for C to read: a C-contiguous float64
    array is used in place; anything else numbers can be read from (integer
    or float32 arrays, strided views, lists, tuples, any array-like) is
    copied into one (so the caller's array is never written). Complex
    numbers, booleans, strings and objects are refused. Returns (array,
    pointer)."""
    if type(array) is np.ndarray and array.dtype is _F64 and array.size == length and length:
        try:  # the per-frame path: from_buffer refuses what is not C-contiguous
            return array, ffi.from_buffer("double[]", array)
        except ValueError:
            pass
    if not (isinstance(array, np.ndarray) and array.dtype == np.float64 and
            array.flags.c_contiguous):
        source = np.asarray(array)
        if source.dtype.kind not in "fiu":
            raise TypeError(f"{name}: expected numbers, got an array of {source.dtype}")
        array = np.ascontiguousarray(source, dtype=np.float64)
    if length is not None and array.size != length:
        raise ValueError(f"{name}: expected {length} numbers, got {array.size}")
    return array, ffi.cast("double *", ffi.from_buffer(array)) if array.size else ffi.NULL


def _out(out, shape, name: str, writable: bool = True):
    """A float64 buffer C uses in place: `out` if given (checked), else
    new. C writes it unless writable is False (a plan's goal, read only)."""
    if out is None:
        out = np.empty(shape, dtype=np.float64)
    else:
        if not (type(out) is np.ndarray and out.dtype is _F64) and (
                not isinstance(out, np.ndarray) or out.dtype != np.float64):
            raise TypeError(f"{name}: expected a float64 numpy array")
        flags = out.flags  # each .flags makes a new object
        if not flags.c_contiguous or (writable and not flags.writeable):
            raise ValueError(f"{name}: the array must be C-contiguous"
                             f"{' and writeable' if writable else ''}")
        if out.size != math.prod(shape):  # np.prod costs microseconds
            raise ValueError(f"{name}: expected {math.prod(shape)} numbers, got {out.size}")
    return out, ffi.from_buffer("double[]", out, require_writable=writable)


def _out_flat(out, n: int, name: str):
    """_out for n values: the per-frame calls' path, checks in the order
    that lets a well-made array through at the least cost."""
    if type(out) is np.ndarray and out.dtype is _F64 and out.size == n:
        try:  # from_buffer refuses what is not C-contiguous or not writeable
            return out, ffi.from_buffer("double[]", out, require_writable=True)
        except ValueError:
            pass  # _out says which
    return _out(out, (n,), name)


def _def(ctype):
    """A def struct from the library's own initialiser (scm_X_def_init(),
    docs/design.md's rule), with the counting allocator where it takes one."""
    d = ffi.new(ctype + " *", getattr(lib, ctype + "_init")())
    if hasattr(d, "allocator"):
        d.allocator = lib.scm_py_allocator()
    return d
