"""blastsim_participant — a blastsim participant in Python (docs/COUPLING.md).

A ctypes binding of the C interface common/coupling/blast_participant.h, whose comments are
the contract of each call. Copy this one file beside your solver (or put its folder on
PYTHONPATH: a build copies it to build/<preset>/lib/, beside the library); it needs only the
standard library and libblast_participant.so, which it looks for in this order:

1. the path in the environment variable BLAST_PARTICIPANT_LIBRARY;
2. libblast_participant.so in the folder of this file;
3. libblast_participant.so through the dynamic loader (LD_LIBRARY_PATH, ldconfig).

A gas solver in outline (the complete one: tests/coupling/participants/linear_gas.py):

    import sys
    import blastsim_participant as bp

    def main():
        if bp.describe_if_asked(DESCRIPTION):      # EXE ARGS --describe
            return 0
        with bp.Participant() as p:                 # reads --blast-* from sys.argv
            rate = p.option_double("rate")
            p.declare_scalar("energy_in", bp.ENERGY_IN)
            p.initialize(writes=["pressure"], reads=["solid_volume"])
            while p.is_coupling_ongoing():
                dt = min(my_dt, p.max_time_step_size())
                ...
                w = p.write_data("pressure")         # fill every value, every window
                p.write_scalar("energy_in", e)
                p.advance(dt)
            p.finalize()
        return 0

    sys.exit(main())

Every failure raises BlastError (or a subclass) carrying the library's message; `with
Participant()` reports an exception of the solver to the coupler (abort) before it
propagates, so that the run stops with that message.
"""
import ctypes
import json
import os
import sys
from collections import namedtuple

__all__ = [
    "BlastError", "Aborted", "ProtocolError", "OptionMissing", "OptionWrongType",
    "Participant", "Grid", "describe_if_asked", "load_library",
    "DIAGNOSTIC", "BALANCE_ERROR", "ENERGY_IN", "ENERGY_OUT", "INTERFACE_WORK_DONE",
    "INTERFACE_WORK_RECEIVED",
]

# enum blast_status
OK, ABORTED, PROTOCOL_ERROR, ERROR, OPTION_MISSING, OPTION_WRONG_TYPE, BUFFER_TOO_SMALL = range(7)

# enum blast_scalar_role: what a scalar means to the end-of-run summary.
DIAGNOSTIC = 0               # a column of histories.csv, nothing more
BALANCE_ERROR = 1            # a relative balance error: its largest |.| is reported
ENERGY_IN = 2                # energy that entered the scene so far (J)
ENERGY_OUT = 3               # energy stored, dissipated or carried out so far (J)
INTERFACE_WORK_DONE = 4      # work done on the other participants across the interface (J)
INTERFACE_WORK_RECEIVED = 5  # work received from the other participants (J)

LIBRARY_NAME = "libblast_participant.so"
_STRING_START = 256  # first buffer for option_string; doubled while it is too small

Grid = namedtuple("Grid", "nx ny origin cell_size thickness")
Grid.__doc__ = "The interface grid: nx x ny square cells of side cell_size (m) from origin."


class BlastError(Exception):
    """A call failed; `status` is the blast_status code, `message` the library's message."""

    def __init__(self, status, message):
        super().__init__(message)
        self.status = status
        self.message = message


class Aborted(BlastError):
    """The run was stopped elsewhere (the coupler or a peer failed): exit non-zero."""


class ProtocolError(BlastError):
    """Calls out of order, an undeclared name, or a segment of another protocol version."""


class OptionMissing(BlastError, KeyError):
    """Nothing at that path of the participant's scene section."""

    def __str__(self):
        return self.message


class OptionWrongType(BlastError, TypeError):
    """The option's value is not of the type asked for."""


_ERRORS = {ABORTED: Aborted, PROTOCOL_ERROR: ProtocolError, OPTION_MISSING: OptionMissing,
           OPTION_WRONG_TYPE: OptionWrongType}
_REQUIRED = object()  # no default given to an option reader

_P, _D, _S, _I = ctypes.c_void_p, ctypes.c_double, ctypes.c_size_t, ctypes.c_int
_STR = ctypes.c_char_p
_STRS = ctypes.POINTER(ctypes.c_char_p)
_DBL = ctypes.POINTER(ctypes.c_double)


class _CGrid(ctypes.Structure):
    _fields_ = [("nx", ctypes.c_int64), ("ny", ctypes.c_int64), ("origin", _D * 2),
                ("cell_size", _D), ("thickness", _D)]


_SIGNATURES = {
    "blast_describe_if_asked": (_I, [_I, _STRS, _STR]),
    "blast_participant_create": (_P, [_I, _STRS]),
    "blast_participant_destroy": (None, [_P]),
    "blast_participant_last_error": (_STR, [_P]),
    "blast_participant_name": (_STR, [_P]),
    "blast_participant_grid": (None, [_P, ctypes.POINTER(_CGrid)]),
    "blast_participant_node_count": (_S, [_P]),
    "blast_participant_scene_file": (_STR, [_P]),
    "blast_participant_has_data": (_I, [_P, _STR]),
    "blast_participant_option_double": (_I, [_P, _STR, _DBL]),
    "blast_participant_option_int64": (_I, [_P, _STR, ctypes.POINTER(ctypes.c_int64)]),
    "blast_participant_option_bool": (_I, [_P, _STR, ctypes.POINTER(_I)]),
    "blast_participant_option_string": (_I, [_P, _STR, ctypes.c_char_p, _S]),
    "blast_participant_option_count": (_I, [_P, _STR, ctypes.POINTER(_S)]),
    "blast_participant_declare_scalar": (_I, [_P, _STR, _I]),
    "blast_participant_declare_target": (_I, [_P, _STR, _D]),
    "blast_participant_declare_field_file": (_I, [_P, _STR]),
    "blast_participant_initialize": (_I, [_P, _STRS, _S, _STRS, _S, _STRS, _S]),
    "blast_participant_is_coupling_ongoing": (_I, [_P]),
    "blast_participant_max_time_step_size": (_D, [_P]),
    "blast_participant_advance": (_I, [_P, _D]),
    "blast_participant_finalize": (_I, [_P]),
    "blast_participant_abort": (_I, [_P, _STR]),
    "blast_participant_time": (_D, [_P]),
    "blast_participant_window_start": (_D, [_P]),
    "blast_participant_window_end": (_D, [_P]),
    "blast_participant_window_index": (ctypes.c_uint64, [_P]),
    "blast_participant_requires_output": (_I, [_P]),
    "blast_participant_requires_writing_checkpoint": (_I, [_P]),
    "blast_participant_requires_reading_checkpoint": (_I, [_P]),
    "blast_participant_set_max_next_window": (_I, [_P, _D]),
    "blast_participant_read_data": (_DBL, [_P, _STR]),
    "blast_participant_is_end_data_available": (_I, [_P]),
    "blast_participant_read_data_at": (_I, [_P, _STR, _D, _DBL, _S]),
    "blast_participant_write_data": (_DBL, [_P, _STR]),
    "blast_participant_write_scalar": (_I, [_P, _STR, _D]),
}

_library = None


def _candidates():
    """Where the library may be, in the order of the module's docstring."""
    env = os.environ.get("BLAST_PARTICIPANT_LIBRARY")
    if env:
        return [env]  # given explicitly: nothing else is tried
    beside = os.path.join(os.path.dirname(os.path.abspath(__file__)), LIBRARY_NAME)
    return ([beside] if os.path.exists(beside) else []) + [LIBRARY_NAME]


def load_library():
    """The loaded libblast_participant.so (loaded once); BlastError naming where it looked."""
    global _library
    if _library is not None:
        return _library
    tried = []
    for path in _candidates():
        try:
            lib = ctypes.CDLL(path)
        except OSError as e:
            tried.append(f"{path}: {e}")
            continue
        for name, (restype, argtypes) in _SIGNATURES.items():
            f = getattr(lib, name)
            f.restype, f.argtypes = restype, argtypes
        _library = lib
        return lib
    raise BlastError(ERROR, "cannot load libblast_participant.so (" + "; ".join(tried) +
                     "): set BLAST_PARTICIPANT_LIBRARY to its path (build/<preset>/lib/"
                     "libblast_participant.so) or copy this module beside it")


def _c_strings(items):
    items = [s.encode() if isinstance(s, str) else bytes(s) for s in items]
    return (ctypes.c_char_p * max(len(items), 1))(*items), len(items)


def describe_if_asked(description, argv=None):
    """True (after printing `description` on stdout) if argv has --describe; else False.

    `description` is the --describe document of docs/COUPLING.md, a dict or a JSON string.
    The caller then returns 0 without creating a Participant."""
    argv = sys.argv if argv is None else argv
    if "--describe" not in argv[1:]:
        return False
    text = description if isinstance(description, str) else json.dumps(description)
    c_argv, n = _c_strings(argv)
    status = load_library().blast_describe_if_asked(n, c_argv, text.encode())
    if status < 0:
        raise BlastError(ERROR, "the --describe document is not a JSON object with "
                                "'blastsim_describe' and 'models' (docs/COUPLING.md)")
    return status == 1


class Participant:
    """One participant of a blastsim run; the methods are those of blast_participant.h."""

    def __init__(self, argv=None):
        """Attaches to the run named by --blast-segment/--blast-participant in argv
        (default sys.argv); the other arguments are left to the solver."""
        self._lib = load_library()
        argv = sys.argv if argv is None else argv
        c_argv, n = _c_strings(argv)
        self._p = self._lib.blast_participant_create(n, c_argv)
        if not self._p:
            raise ProtocolError(PROTOCOL_ERROR, "cannot attach to the run (the reason is on "
                                "stderr above); participants are started by the coupler")
        self._n = self._lib.blast_participant_node_count(self._p)

    # --- resources ------------------------------------------------------------------------
    def close(self):
        """Detaches (blast_participant_destroy); unfinalized, the coupler sees a failure."""
        if self._p:
            self._lib.blast_participant_destroy(self._p)
            self._p = None

    def __enter__(self):
        return self

    def __exit__(self, kind, error, traceback):
        if error is not None and self._p and not isinstance(error, Aborted):
            try:
                self.abort(f"{kind.__name__}: {error}")
            except BlastError:
                pass  # the run is already over; the original error propagates
        self.close()
        return False

    def __del__(self):
        if getattr(self, "_p", None):
            self.close()

    def _check(self, status):
        if status != OK:
            message = self._lib.blast_participant_last_error(self._p).decode()
            raise _ERRORS.get(status, BlastError)(status, message)

    # --- about the run --------------------------------------------------------------------
    @property
    def name(self):
        """The participant's scene section, e.g. "gas"."""
        return self._lib.blast_participant_name(self._p).decode()

    @property
    def grid(self):
        g = _CGrid()
        self._lib.blast_participant_grid(self._p, ctypes.byref(g))
        return Grid(g.nx, g.ny, (g.origin[0], g.origin[1]), g.cell_size, g.thickness)

    @property
    def node_count(self):
        """(nx + 1)(ny + 1); node (i, j) is at index i + (nx + 1) j of every field."""
        return self._n

    @property
    def scene_file(self):
        """The resolved scene (JSON) of the run, in the results folder."""
        return self._lib.blast_participant_scene_file(self._p).decode()

    def has_data(self, field):
        return self._lib.blast_participant_has_data(self._p, field.encode()) == 1

    # --- the scene section's keys ---------------------------------------------------------
    def _option(self, path, default, make, call):
        out = make()
        try:
            self._check(call(self._p, path.encode(), ctypes.byref(out)))
        except OptionMissing:
            if default is _REQUIRED:
                raise
            return default
        return out.value

    def option_double(self, path, default=_REQUIRED):
        """The number at dotted `path` of this participant's section ("rate",
        "options.rate", "probes.0.x"); `default` if given and nothing is there."""
        return self._option(path, default, ctypes.c_double,
                            self._lib.blast_participant_option_double)

    def option_int(self, path, default=_REQUIRED):
        return self._option(path, default, ctypes.c_int64,
                            self._lib.blast_participant_option_int64)

    def option_bool(self, path, default=_REQUIRED):
        value = self._option(path, default, ctypes.c_int, self._lib.blast_participant_option_bool)
        return value if value is default else bool(value)

    def option_count(self, path, default=_REQUIRED):
        """Elements of the array (members of the object) at `path`."""
        return self._option(path, default, ctypes.c_size_t,
                            self._lib.blast_participant_option_count)

    def option_string(self, path, default=_REQUIRED):
        size = _STRING_START
        while True:
            buf = ctypes.create_string_buffer(size)
            status = self._lib.blast_participant_option_string(self._p, path.encode(), buf, size)
            if status != BUFFER_TOO_SMALL:
                break
            size *= 2
        if status == OPTION_MISSING and default is not _REQUIRED:
            return default
        self._check(status)
        return buf.value.decode()

    # --- declaring and initializing -------------------------------------------------------
    def declare_scalar(self, name, role):
        """Before initialize: a scalar with its role (DIAGNOSTIC, ENERGY_IN, ...)."""
        self._check(self._lib.blast_participant_declare_scalar(self._p, name.encode(), int(role)))

    def declare_target(self, name, target):
        """Before initialize: the target (largest |.|, > 0) of a BALANCE_ERROR scalar declared
        with declare_scalar, judged by the coupler's end summary."""
        self._check(self._lib.blast_participant_declare_target(self._p, name.encode(),
                                                               float(target)))

    def declare_field_file(self, file_name):
        """Before initialize: an HDF5 file it writes into the results folder (bare, .h5)."""
        self._check(self._lib.blast_participant_declare_field_file(self._p, file_name.encode()))

    def initialize(self, writes, reads=(), scalars=()):
        """Declares fields and scalars (scalars given here are DIAGNOSTIC unless declared
        with a role); blocks until the coupler sends the first window."""
        w, nw = _c_strings(writes)
        r, nr = _c_strings(reads)
        s, ns = _c_strings(scalars)
        self._check(self._lib.blast_participant_initialize(self._p, w, nw, r, nr, s, ns))

    # --- the coupling loop ----------------------------------------------------------------
    def is_coupling_ongoing(self):
        return self._lib.blast_participant_is_coupling_ongoing(self._p) == 1

    def max_time_step_size(self):
        return self._lib.blast_participant_max_time_step_size(self._p)

    def advance(self, dt):
        self._check(self._lib.blast_participant_advance(self._p, dt))

    def finalize(self):
        self._check(self._lib.blast_participant_finalize(self._p))

    def abort(self, message):
        """Reports a failure of this participant; the coupler stops the run with `message`."""
        self._check(self._lib.blast_participant_abort(self._p, str(message).encode()))

    @property
    def time(self):
        return self._lib.blast_participant_time(self._p)

    @property
    def window_start(self):
        return self._lib.blast_participant_window_start(self._p)

    @property
    def window_end(self):
        return self._lib.blast_participant_window_end(self._p)

    @property
    def window_index(self):
        return self._lib.blast_participant_window_index(self._p)

    def requires_output(self):
        return self._lib.blast_participant_requires_output(self._p) == 1

    def requires_writing_checkpoint(self):
        """Implicit coupling: save the state now (docs/COUPLING.md section 13)."""
        return self._lib.blast_participant_requires_writing_checkpoint(self._p) == 1

    def requires_reading_checkpoint(self):
        """Implicit coupling: restore the state saved at the window start now."""
        return self._lib.blast_participant_requires_reading_checkpoint(self._p) == 1

    def set_max_next_window(self, seconds):
        self._check(self._lib.blast_participant_set_max_next_window(self._p, seconds))

    # --- data: ctypes arrays of node_count doubles, valid until the next advance ----------
    def _view(self, pointer):
        if not pointer:
            self._check(ERROR)
        return ctypes.cast(pointer, ctypes.POINTER(_D * self._n)).contents

    def read_data(self, field):
        """The partner's values at the window start, in shared memory (do not write)."""
        return self._view(self._lib.blast_participant_read_data(self._p, field.encode()))

    def is_end_data_available(self):
        return self._lib.blast_participant_is_end_data_available(self._p) == 1

    def read_data_at(self, field, tau, out=None):
        """The partner's values at window start + tau, into `out` (a new array if None)."""
        out = (_D * self._n)() if out is None else out
        self._check(self._lib.blast_participant_read_data_at(self._p, field.encode(), tau,
                                                             out, self._n))
        return out

    def write_data(self, field):
        """This participant's slot for the window-end values, in shared memory: fill all."""
        return self._view(self._lib.blast_participant_write_data(self._p, field.encode()))

    def write_scalar(self, name, value):
        self._check(self._lib.blast_participant_write_scalar(self._p, name.encode(), value))
