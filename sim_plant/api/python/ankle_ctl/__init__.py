# SPDX-License-Identifier: Apache-2.0
"""ankle_ctl: the ankle controller from Python, over libankle (sim_plant/api/ankle_api.h).

A thin layer with cffi in ABI mode: every torque, fault and measure comes
from the C core (ctl_step, the profile loader, the SIL); nothing here
computes one. Errors are exceptions carrying the library's message (a
profile's reads "FILE:LINE:COL: error: MESSAGE").

    import ankle_ctl
    prof = ankle_ctl.Profile("profiles/pow.yaml")
    ctl = ankle_ctl.Controller(prof, rate_hz=500)
    ctl.enable()
    out = ctl.step(t_s, angle_rad, velocity_rad_s, load_n)
    out.torque_nm  # command it

The library: $ANKLE_CTL_LIBRARY if set, else where `make install` put it,
else libankle.so.1 on the loader's search path.
"""
import dataclasses
import math
import os
import re

import cffi

__all__ = [
    "API_VERSION", "AnkleError", "ArgumentError", "ProfileError", "SilError",
    "Profile", "Controller", "Output", "SilResult", "InjectedFault", "api_version", "build_version",
    "fault_names", "run_sil",
]

# The declarations of sim_plant/api/ankle_api.h (tests/sim_plant/api check both agree, and the
# structs' sizes are checked against the library's at import).
_CDEF = """
uint32_t ankle_api_version(void);
const char *ankle_build_version(void);
typedef enum { ANKLE_OK = 0, ANKLE_E_ARG = 1, ANKLE_E_PROFILE = 2, ANKLE_E_SIL = 3,
               ANKLE_E_NOMEM = 4 } ankle_status;
size_t ankle_api_sizeof(int which);
typedef struct ankle_profile ankle_profile;
ankle_status ankle_profile_load(const char *path, ankle_profile **out, char *err, size_t err_len);
void ankle_profile_free(ankle_profile *p);
const char *ankle_profile_name(const ankle_profile *p);
double ankle_profile_torque_max_nm(const ankle_profile *p);
typedef struct ankle_controller ankle_controller;
typedef struct {
    double t_s;
    double angle_rad;
    double velocity_rad_s;
    double load_n;
    double torque_meas_nm;
    double temp_c;
} ankle_input;
typedef enum { ANKLE_STATE_DAMPING = 0, ANKLE_STATE_ACTIVE = 1,
               ANKLE_STATE_FAULT = 2 } ankle_state;
typedef struct {
    double torque_nm;
    double torque_ff_nm;
    double torque_pd_nm;
    double torque_request_nm;
    double phase;
    double period_s;
    uint32_t faults;
    int32_t state;
    int32_t walking;
    int32_t stance;
    int32_t heel_strike;
} ankle_output;
ankle_status ankle_controller_new(const ankle_profile *p, double rate_hz, ankle_controller **out,
                                  char *err, size_t err_len);
void ankle_controller_free(ankle_controller *c);
ankle_status ankle_controller_enable(ankle_controller *c, int enable);
ankle_status ankle_controller_reset(ankle_controller *c);
ankle_status ankle_controller_step(ankle_controller *c, const ankle_input *in, ankle_output *out);
const char *ankle_fault_name(uint32_t bit);
typedef struct ankle_sil_options ankle_sil_options;
typedef struct ankle_sil_result ankle_sil_result;
ankle_status ankle_sil_options_new(ankle_sil_options **out);
void ankle_sil_options_free(ankle_sil_options *o);
ankle_status ankle_sil_options_set(ankle_sil_options *o, const char *name, const char *value,
                                   char *err, size_t err_len);
ankle_status ankle_sil_run(const ankle_sil_options *o, ankle_sil_result **out, char *err,
                           size_t err_len);
void ankle_sil_result_free(ankle_sil_result *r);
ankle_status ankle_sil_result_get(const ankle_sil_result *r, const char *name, double *value,
                                  char *err, size_t err_len);
const char *ankle_sil_result_measure(const ankle_sil_result *r, size_t i);
ankle_status ankle_sil_result_fault(const ankle_sil_result *r, size_t i, const char **name,
                                    double *t_s, double *t_applied_s, int *already_safe,
                                    double *time_to_safe_ms);
uint32_t ankle_sil_result_faults(const ankle_sil_result *r);
const char *ankle_sil_result_final_state(const ankle_sil_result *r);
const char *ankle_sil_result_outcome(const ankle_sil_result *r, int *exit_status,
                                     const char **why);
ankle_status ankle_sil_result_clipped(const ankle_sil_result *r, size_t i, const char **name,
                                      double *cycles, double *fraction, double *max_nm,
                                      double *mean_nm);
"""

API_VERSION = (1, 1)  # the API this module was written for (major, minor)
_ERR_LEN = 1024
_NUM_FAULT_BITS = 32


def _library_path():
    path = os.environ.get("ANKLE_CTL_LIBRARY")
    if path:
        return path
    try:
        from ankle_ctl import _library  # written by make install
        return _library.LIBRARY
    except ImportError:
        return "libankle.so.1"


_ffi = cffi.FFI()
_ffi.cdef(_CDEF)
try:
    _lib = _ffi.dlopen(_library_path())
except OSError as e:
    raise ImportError("ankle_ctl: cannot load libankle (%s; set ANKLE_CTL_LIBRARY to its path, "
                      "e.g. build/libankle.so.1 after make): %s" % (_library_path(), e)) from e


class AnkleError(Exception):
    """An error the library returned: its message."""


class ArgumentError(AnkleError, ValueError):
    """A value the library refused (out of range, unknown name)."""


class ProfileError(AnkleError):
    """A profile file refused; file, line and col (1-based) name where, as in
    the message "FILE:LINE:COL: error: MESSAGE" (None where it has none)."""

    def __init__(self, message):
        super().__init__(message)
        m = re.match(r"^(.*?):(\d+):(\d+): error: ", message)
        self.file = m.group(1) if m else None
        self.line = int(m.group(2)) if m else None
        self.col = int(m.group(3)) if m else None


class SilError(AnkleError):
    """A SIL run that could not run."""


_ERRORS = {_lib.ANKLE_E_ARG: ArgumentError, _lib.ANKLE_E_PROFILE: ProfileError,
           _lib.ANKLE_E_SIL: SilError}


def _check(status, err=None, what=""):
    if status == _lib.ANKLE_OK:
        return
    text = _ffi.string(err).decode("utf-8", "replace") if err is not None else ""
    if status == _lib.ANKLE_E_NOMEM:
        raise MemoryError(text or what)
    raise _ERRORS.get(status, AnkleError)(text or "%s failed (status %d)" % (what, status))


def _text(p):
    return None if p == _ffi.NULL else _ffi.string(p).decode("utf-8", "replace")


def api_version():
    """The library's API version as (major, minor)."""
    v = _lib.ankle_api_version()
    return (v >> 16, v & 0xFFFF)


def build_version():
    """The firmware version the library was built from (git describe)."""
    return _text(_lib.ankle_build_version())


def _check_library():
    major, minor = api_version()
    if major != API_VERSION[0] or minor < API_VERSION[1]:
        raise ImportError("ankle_ctl needs libankle API %d.%d or a later %d.x, %s has %d.%d"
                          % (API_VERSION + (API_VERSION[0], _library_path(), major, minor)))
    for which, name in ((0, "ankle_input"), (1, "ankle_output")):
        if _lib.ankle_api_sizeof(which) != _ffi.sizeof(name):
            raise ImportError("ankle_ctl: %s is %d bytes here, %d in %s"
                              % (name, _ffi.sizeof(name), _lib.ankle_api_sizeof(which),
                                 _library_path()))


_check_library()


def fault_names(mask):
    """The names of the fault bits set in mask, lowest bit first."""
    return [_text(_lib.ankle_fault_name(1 << i)) for i in range(_NUM_FAULT_BITS)
            if mask & (1 << i)]


class Profile:
    """A profile file, loaded and checked by the firmware's strict loader
    (schema, ranges, the checksum trailer). Raises ProfileError."""

    def __init__(self, path):
        err = _ffi.new("char[]", _ERR_LEN)
        out = _ffi.new("ankle_profile **")
        _check(_lib.ankle_profile_load(os.fsencode(path), out, err, _ERR_LEN), err)
        self._p = _ffi.gc(out[0], _lib.ankle_profile_free)
        self.path = path

    @property
    def name(self):
        return _text(_lib.ankle_profile_name(self._p))

    @property
    def torque_max_nm(self):
        """The profile's torque limit: no command exceeds it."""
        return _lib.ankle_profile_torque_max_nm(self._p)


_STATES = {_lib.ANKLE_STATE_DAMPING: "damping", _lib.ANKLE_STATE_ACTIVE: "active",
           _lib.ANKLE_STATE_FAULT: "fault"}


@dataclasses.dataclass(frozen=True)
class Output:
    """One step's result (ankle_output): torque_nm is the command."""
    torque_nm: float
    torque_ff_nm: float
    torque_pd_nm: float
    torque_request_nm: float
    phase: float
    period_s: float
    faults: int
    state: str  # "damping", "active" or "fault"
    walking: bool
    stance: bool
    heel_strike: bool

    @property
    def fault_names(self):
        return fault_names(self.faults)


class Controller:
    """The controller (ctl_step) for a profile at rate_hz (500..2000), the
    rate the caller steps it at. Starts in the "damping" state."""

    def __init__(self, profile, rate_hz=1000.0):
        err = _ffi.new("char[]", _ERR_LEN)
        out = _ffi.new("ankle_controller **")
        _check(_lib.ankle_controller_new(profile._p, float(rate_hz), out, err, _ERR_LEN), err)
        self._c = _ffi.gc(out[0], _lib.ankle_controller_free)
        self._in = _ffi.new("ankle_input *")
        self._out = _ffi.new("ankle_output *")
        self._last_torque_nm = 0.0
        self.rate_hz = float(rate_hz)

    def enable(self, on=True):
        """Torque on (after the soft start) or off, from the next step."""
        _check(_lib.ankle_controller_enable(self._c, 1 if on else 0), what="enable")

    def reset(self):
        """Ask to clear the latched faults at the next step (only if no cause remains)."""
        _check(_lib.ankle_controller_reset(self._c), what="reset")

    def step(self, t_s, angle_rad, velocity_rad_s, load_n, torque_meas_nm=None, temp_c=25.0):
        """One control cycle. torque_meas_nm: the drive's torque estimate
        (default: the last command). A bad reading latches a fault: the
        result is then the safe state, never an exception."""
        i = self._in
        i.t_s = float(t_s)
        i.angle_rad = float(angle_rad)
        i.velocity_rad_s = float(velocity_rad_s)
        i.load_n = float(load_n)
        i.torque_meas_nm = float(self._last_torque_nm if torque_meas_nm is None
                                 else torque_meas_nm)
        i.temp_c = float(temp_c)
        _check(_lib.ankle_controller_step(self._c, i, self._out), what="step")
        o = self._out
        self._last_torque_nm = o.torque_nm
        return Output(o.torque_nm, o.torque_ff_nm, o.torque_pd_nm, o.torque_request_nm,
                      o.phase, o.period_s, o.faults, _STATES.get(o.state, "unknown"),
                      bool(o.walking), bool(o.stance), bool(o.heel_strike))


@dataclasses.dataclass(frozen=True)
class InjectedFault:
    """One injected fault of a SIL run (ankle-sil --json's time_to_safe_ms)."""
    fault: str
    t_s: float
    t_applied_s: float  # None: never took effect (no verdict)
    already_safe: bool  # the firmware was already safe then (no verdict)
    time_to_safe_ms: float  # from taking effect; None: never safe


class SilResult:
    """A SIL run's summary: measures by ankle-sil --json's names (r[name],
    r.measures), the latched controller faults, the final state, the
    injected faults with their times (r.injected), how the run ended
    (r.outcome "walked", "fault" or "fell", r.exit_status as ankle-sil's,
    r.outcome_why) and what the controller clipped by cause (r.clipped, as
    --json's "clipped"; None for a --pil run)."""

    def __init__(self, r):
        self._r = r
        self.measures = {}
        i = 0
        while True:
            name = _text(_lib.ankle_sil_result_measure(r, i))
            if name is None:
                break
            self.measures[name] = self[name]
            i += 1
        self.faults = _lib.ankle_sil_result_faults(r)
        self.final_state = _text(_lib.ankle_sil_result_final_state(r))
        self.injected = list(self._injected())
        status = _ffi.new("int *")
        why = _ffi.new("const char **")
        self.outcome = _text(_lib.ankle_sil_result_outcome(r, status, why))
        self.exit_status = status[0]
        self.outcome_why = _text(why[0])
        self.clipped = self._clipped()

    def _clipped(self):
        name = _ffi.new("const char **")
        v = [_ffi.new("double *") for _ in range(4)]
        out = {}
        while _lib.ankle_sil_result_clipped(self._r, len(out), name, *v) == _lib.ANKLE_OK:
            out[_text(name[0])] = {"cycles": int(v[0][0]), "fraction": v[1][0],
                                   "max_nm": v[2][0], "mean_nm": v[3][0]}
        return out or None

    def _injected(self):
        name = _ffi.new("const char **")
        t, applied, ms = (_ffi.new("double *") for _ in range(3))
        safe = _ffi.new("int *")
        i = 0
        while _lib.ankle_sil_result_fault(self._r, i, name, t, applied, safe, ms) == _lib.ANKLE_OK:
            yield InjectedFault(_text(name[0]), t[0], applied[0] if applied[0] >= 0 else None,
                                bool(safe[0]), ms[0] if ms[0] >= 0 else None)
            i += 1

    def __getitem__(self, name):
        err = _ffi.new("char[]", _ERR_LEN)
        v = _ffi.new("double *")
        status = _lib.ankle_sil_result_get(self._r, name.encode(), v, err, _ERR_LEN)
        if status == _lib.ANKLE_E_ARG:
            raise KeyError(_text(err))
        _check(status, err)
        return v[0]

    @property
    def fault_names(self):
        return fault_names(self.faults)


def _option_text(value):
    if isinstance(value, bool):
        raise ArgumentError("a SIL option is a number or a string, not %r" % value)
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)  # refused by the library, with its message
    return str(value)


def run_sil(faults=(), speed_changes=(), **options):
    """Run the SIL as ankle-sil does with the same options: keyword names are
    ankle-sil's without the dashes, '_' for '-' (plant, walker_params,
    driver, profile, out, push_off_scale, sensor_noise, init_speed, strides,
    duration, rate, seed, stride_time, stop_at, pil, qemu; an unknown name
    is refused with the list); faults and speed_changes are lists of ankle-sil's --fault and
    --speed-change values. Relative paths, and ankle-sil's default walker
    parameters, are from the working directory. Raises ArgumentError for an
    option refused, SilError for a run that could not run."""
    out = _ffi.new("ankle_sil_options **")
    _check(_lib.ankle_sil_options_new(out), what="ankle_sil_options_new")
    opts = _ffi.gc(out[0], _lib.ankle_sil_options_free)
    err = _ffi.new("char[]", _ERR_LEN)
    pairs = [(k.replace("_", "-"), _option_text(v)) for k, v in options.items()]
    pairs += [("fault", f) for f in faults] + [("speed-change", s) for s in speed_changes]
    for name, value in pairs:
        _check(_lib.ankle_sil_options_set(opts, name.encode(), os.fsencode(value), err,
                                          _ERR_LEN), err)
    res = _ffi.new("ankle_sil_result **")
    _check(_lib.ankle_sil_run(opts, res, err, _ERR_LEN), err)
    return SilResult(_ffi.gc(res[0], _lib.ankle_sil_result_free))
