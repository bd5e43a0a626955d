"""tracksim: fuel use of a tracked vehicle on a test course, steering included.

The default vehicle is the M2A2 Bradley with its HMPT500-3 hydromechanical steering
transmission, the default course the Munson fuel-economy loop. The functions here run the same
Rust code as the ``tracksim`` command and return what its ``--json`` prints, as Python objects;
the GIL is released while Rust runs, so threads can run laps side by side.

Units: speeds in km/h, fuel in L and L/100 km, distances in m, times in s, as in the command's
JSON. Each column of :attr:`Lap.signals` carries its unit in its field metadata (``unit``).

>>> import tracksim
>>> lap = tracksim.lap(tracksim.load_vehicle(), tracksim.load_course(), 30)
>>> lap.summary["fuel_l_per_100km"]          # doctest: +SKIP
>>> lap.signals.column("engine/speed")       # rpm  # doctest: +SKIP

Errors: bad input raises :class:`InputError`, a run that ends early (a stall, a blow-up)
:class:`SimulationError`; both derive from :class:`Error` and carry the message the command
prints.
"""

from __future__ import annotations

import json
import os
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Sequence, Tuple, Union

from . import _tracksim
from ._tracksim import (
    Course,
    Driver,
    Error,
    InputError,
    SignalColumns,
    SimulationError,
    Vehicle,
    __version__,
)

if TYPE_CHECKING:  # pragma: no cover
    import pyarrow

__all__ = [
    "Course",
    "Driver",
    "Error",
    "InputError",
    "Lap",
    "SimulationError",
    "TABLE1_SPEEDS_KPH",
    "Vehicle",
    "__version__",
    "bands",
    "compare",
    "ensemble",
    "ensemble_merge",
    "lap",
    "load_course",
    "load_driver",
    "load_vehicle",
    "quasi",
]

PathLike = Union[str, "os.PathLike[str]"]

#: The source paper's Table 1 target speeds, km/h (the commands' default ``--speeds``).
TABLE1_SPEEDS_KPH = (15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0)

#: Default recording rate of :attr:`Lap.signals`, Hz (the command's ``--record-hz``).
DEFAULT_RECORD_HZ = 50.0


def load_vehicle(path: Optional[PathLike] = None) -> Vehicle:
    """Load a vehicle file (TOML); with no path, the embedded M2A2 Bradley.

    Raises :class:`InputError` naming the file, key or line when the file cannot be read or a
    value is missing or outside its allowed range.
    """
    return _tracksim.load_vehicle(None if path is None else os.fspath(path))


def load_course(name_or_path: PathLike = "munson") -> Course:
    """Load a course: a built-in name (``munson``, ``straight-2km``, ``circle-50m``,
    ``figure-eight``, ``grade-ramp``, ``double-lane-change``) or a CSV / GPX / segment-TOML
    file. The centreline is resampled at 1 m; :attr:`Course.length_m` is in m.
    """
    return _tracksim.load_course(os.fspath(name_or_path))


def load_driver(path: Optional[PathLike] = None) -> Driver:
    """Load a driver file (TOML): the path follower's lateral and speed-planning parameters and
    its speed-loop gain schedule; with no path, the embedded ``drivers/pid-follower.toml``."""
    return _tracksim.load_driver(None if path is None else os.fspath(path))


def _fspath(p: Optional[PathLike]) -> Optional[str]:
    return None if p is None else os.fspath(p)


class Lap:
    """One dynamic lap: its summary and every recorded signal.

    ``summary`` holds the fields of ``tracksim lap --json``: ``course``, ``target_kph`` (km/h),
    ``completed``, ``distance_m`` (m), ``lap_time_s`` (s, per lap), ``avg_speed_kph`` (km/h),
    ``fuel_l`` (L), ``fuel_l_per_100km`` (L/100 km), ``cross_track_rms_m`` and
    ``cross_track_max_m`` (m), ``pedal_crossings``, ``sim_time_s`` (s, run-in included),
    ``wall_time_s`` (s, the simulation alone), ``audit`` (the energy audit, J) and
    ``speed_loop`` (the speed loop's gains and their source).
    """

    __slots__ = ("summary", "_columns", "_table")

    def __init__(self, summary: Dict[str, Any], columns: Optional[SignalColumns]) -> None:
        self.summary: Dict[str, Any] = summary
        self._columns = columns
        self._table: Optional["pyarrow.Table"] = None

    def _recorded(self) -> SignalColumns:
        if self._columns is None:
            raise Error(
                "this lap ran with signals=False: it kept no signals or events "
                "(run tracksim.lap(..., signals=True), the default, to keep them)"
            )
        return self._columns

    @property
    def signals(self) -> "pyarrow.Table":
        """Every recorded signal at the recording rate as a :class:`pyarrow.Table`.

        One ``float64`` column per signal: ``time`` (s), ``distance`` (m, course distance
        driven), ``elevation`` (m, ground under the hull), then each signal of the recording
        under its entity path (``engine/speed``, ``fuel/rate``, ``tracks/left/force``, ...).
        Each field's metadata holds ``unit`` (``rpm``, ``km/h``, ``L/h``, ``kN``; ``1`` for a
        ratio) and ``label``. The columns wrap the simulator's memory without a copy, so
        ``.to_pandas()`` and ``polars.from_arrow`` copy only where they must.
        """
        if self._table is None:
            self._table = _signals_table(self._recorded(), self.summary)
        return self._table

    @property
    def events(self) -> List[Dict[str, Any]]:
        """The run's events in order: ``{"time_s", "level", "text"}`` (range shifts, adhesion
        warnings); ``time_s`` (s) is NaN for an event of the run as a whole."""
        return [
            {"time_s": t, "level": level, "text": text}
            for (t, level, text) in self._recorded().events
        ]

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"tracksim.Lap({s['course']!r} at {s['target_kph']} km/h: "
            f"{s['fuel_l_per_100km']:.1f} L/100 km, "
            f"{'no signals' if self._columns is None else f'{self._columns.rows} rows'})"
        )


def _signals_table(columns: SignalColumns, summary: Dict[str, Any]) -> "pyarrow.Table":
    import pyarrow as pa

    rows = columns.rows
    arrays = []
    fields = []
    for i, (name, label, unit) in enumerate(
        zip(columns.names, columns.labels, columns.units)
    ):
        address, nbytes = columns.buffer(i)
        buf = pa.foreign_buffer(address, nbytes, base=columns)
        arrays.append(pa.Array.from_buffers(pa.float64(), rows, [None, buf]))
        fields.append(
            pa.field(name, pa.float64(), metadata={"unit": unit, "label": label})
        )
    meta = {
        "course": str(summary.get("course", "")),
        "target_kph": json.dumps(summary.get("target_kph")),
    }
    return pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata=meta))


def lap(
    vehicle: Vehicle,
    course: Course,
    speed_kph: float,
    *,
    laps: int = 1,
    direction: Optional[str] = None,
    driver: Optional[Driver] = None,
    rrd: Optional[PathLike] = None,
    record_hz: float = DEFAULT_RECORD_HZ,
    signals: bool = True,
) -> Lap:
    """Drive ``course`` at ``speed_kph`` (km/h) with the PID path follower, as ``tracksim lap``.

    ``laps`` measured laps follow a 300 m run-in on a loop; ``direction`` (``"cw"`` or
    ``"ccw"``) turns a loop round; ``driver`` defaults to the embedded driver file; ``rrd``
    also writes the Rerun recording to that file; ``record_hz`` (Hz) is the signals' rate.
    ``signals=False`` keeps no signals in memory (:attr:`Lap.signals` and :attr:`Lap.events`
    then raise :class:`Error`): the lap costs what ``tracksim lap --json`` costs, for sweeps
    that need only the summary.
    """
    summary, columns = _tracksim.lap(
        vehicle,
        course,
        float(speed_kph),
        laps=laps,
        direction=direction,
        driver=driver,
        rrd=_fspath(rrd),
        record_hz=float(record_hz),
        signals=bool(signals),
    )
    return Lap(json.loads(summary), columns)


def quasi(
    vehicle: Optional[Vehicle] = None,
    course: Optional[Course] = None,
    speeds_kph: Sequence[float] = TABLE1_SPEEDS_KPH,
    *,
    direction: Optional[str] = None,
    start: str = "standing",
    turn_limit_g: Optional[float] = None,
    threads: Optional[int] = None,
) -> Dict[str, Any]:
    """The source paper's quasi-dynamic method at each target speed (km/h), as
    ``tracksim quasi --json``: ``course``, ``start``, ``rows`` (per target: ``no_steer`` and
    ``steer`` with ``avg_speed_kph`` in km/h and ``fuel_l_per_100km`` in L/100 km, the steering
    delta ``steer_delta_pct`` in %, the paper's row), ``tables`` (steady points built, seconds),
    ``turn_limit_g`` (g) and ``wall_time_s`` (s).

    ``start`` is ``"standing"`` (from rest, Table 1's) or ``"flying"``; ``turn_limit_g`` caps
    the lateral acceleration in turns (g); ``threads`` defaults to all cores. The vehicle and
    course default to the embedded Bradley and Munson.
    """
    report = _tracksim.quasi(
        vehicle if vehicle is not None else load_vehicle(),
        course if course is not None else load_course(),
        [float(s) for s in speeds_kph],
        direction=direction,
        start=start,
        turn_limit_g=turn_limit_g,
        threads=threads,
    )
    return json.loads(report)


def compare(
    vehicle: Optional[Vehicle] = None,
    course: Optional[Course] = None,
    speeds_kph: Sequence[float] = TABLE1_SPEEDS_KPH,
    *,
    direction: Optional[str] = None,
    driver: Optional[Driver] = None,
    rrd: Optional[PathLike] = None,
    plots: Optional[PathLike] = None,
    threads: Optional[int] = None,
    record_hz: float = DEFAULT_RECORD_HZ,
) -> Dict[str, Any]:
    """Dynamic laps (standing start) and the quasi method at each target speed (km/h) beside
    the paper's Table 1, as ``tracksim compare --json``: ``course``, ``start``, ``rows`` (per
    target: ``quasi_no_steer``, ``quasi_steer``, ``dynamic`` with speeds in km/h, fuel in L and
    L/100 km, cross-track error in m and the fuel ``breakdown`` in L; the differences in %),
    ``timing`` (s) and ``written`` (files).

    ``rrd`` writes every lap to that Rerun file; ``plots`` writes the PNG plots into that
    folder; ``threads`` defaults to all cores.
    """
    report = _tracksim.compare(
        vehicle if vehicle is not None else load_vehicle(),
        course if course is not None else load_course(),
        [float(s) for s in speeds_kph],
        direction=direction,
        driver=driver,
        rrd=_fspath(rrd),
        plots=_fspath(plots),
        threads=threads,
        record_hz=float(record_hz),
    )
    return json.loads(report)


#: The groups of bands an ensemble varies by default (``--vary``).
DEFAULT_VARY = ("vehicle", "course", "curvature")


def _course_source(course: Union[PathLike, Course]) -> str:
    if isinstance(course, Course):
        return course.source
    return os.fspath(course)


def _driver_path(driver: Union[None, PathLike, Driver]) -> Optional[str]:
    if isinstance(driver, Driver):
        return None if driver.path is None else os.fspath(driver.path)
    return _fspath(driver)


def bands(
    vehicle: Optional[Vehicle] = None,
    course: Union[PathLike, Course] = "munson",
    driver: Union[None, PathLike, Driver] = None,
) -> Dict[str, Any]:
    """Every parameter band of the vehicle, course and driver files, as
    ``tracksim bands --json``: ``{"parameters": [...]}``, vehicle file first, then course,
    then driver. Each entry has ``group``, ``name``, ``file``, ``key``, ``nominal``, ``low``
    and ``high`` (in the value's own units, e.g. N, m, kW; or a factor / offset for a
    whole-curve ``scale`` / ``shift``), ``distribution``, ``applies`` and ``source``.

    ``course`` is a built-in name, a segment-TOML file or a :class:`Course` (a CSV or GPX track
    has no bands); ``driver`` a driver file or :class:`Driver` (default: the embedded
    ``drivers/pid-follower.toml``); ``vehicle`` defaults to the embedded Bradley.
    """
    report = _tracksim.bands(
        vehicle if vehicle is not None else load_vehicle(),
        course=_course_source(course),
        driver=_driver_path(driver),
    )
    return json.loads(report)


def _shard(shard: Union[None, str, Tuple[int, int]]) -> Optional[Tuple[int, int]]:
    if shard is None:
        return None
    if isinstance(shard, str):
        i, sep, n = shard.partition("/")
        try:
            return (int(i), int(n))
        except ValueError:
            raise InputError(f"--shard {shard}: expected I/N, e.g. 1/2") from None
    i, n = shard
    return (int(i), int(n))


def ensemble(
    samples: int = 256,
    seed: int = 1,
    method: str = "quasi",
    course: Union[PathLike, Course] = "munson",
    vary: Sequence[str] = DEFAULT_VARY,
    speeds: Sequence[float] = TABLE1_SPEEDS_KPH,
    shard: Union[None, str, Tuple[int, int]] = None,
    threads: Optional[int] = None,
    *,
    vehicle: Optional[Vehicle] = None,
    direction: Optional[str] = None,
    driver: Union[None, PathLike, Driver] = None,
    course_descriptor: Optional[PathLike] = None,
    condition_speeds: Optional[float] = None,
) -> Union[Dict[str, Any], str]:
    """Table 1 as bands, as ``tracksim ensemble --json``: the quasi-dynamic method, the
    dynamic laps with the PID driver, or both, over a scrambled Sobol sample of ``samples`` points (N; a power of two stratifies every band
    exactly) with design seed ``seed``, at each target speed in ``speeds`` (km/h).

    Returns the report: the run's header (``format``, ``version``, ``method``, ``seed``,
    ``samples``, ``vary``, ``targets_kph`` in km/h, ``inputs_digest``), ``succeeded``,
    ``parameters`` (the varied bands, as :func:`bands` lists them), ``methods`` (per model:
    ``method``, ``succeeded``, ``sensitivity_noise_floor``), ``rows`` (per model ``method``
    and target ``target_kph``; P5-P50-P95 of ``no_steer`` / ``steer`` average speed in km/h and fuel in
    L/100 km, of ``steer_delta_pct`` in %; the paper's values with their percentile among the
    samples), ``sensitivity_method``, ``sensitivity`` (first-order indices, 0-1),
    ``failures`` and ``timing`` (``wall_s`` in s, ``samples_per_s``, ``threads``, ...).

    ``method`` is ``"quasi"``, ``"dynamic"`` (per target a standing-start lap of the course
    and one of the course straightened, the no-steer reference) or ``"both"``;
    ``course`` a built-in name, a segment-TOML file or a :class:`Course`; ``vary`` the groups
    of bands that vary (``"vehicle"``, ``"course"``, ``"curvature"``: the GPS noise per
    horizontal axis, each sample's course GPS-sampled and refitted; default all three);
    ``threads`` defaults to all cores and does not change the numbers; ``vehicle`` defaults to
    the embedded Bradley; ``direction`` (``"cw"``/``"ccw"``) turns the loop round; ``driver``
    (a driver file or :class:`Driver`, default the embedded ``drivers/pid-follower.toml``)
    drives the dynamic laps; ``course_descriptor`` (a descriptor file, as ``tracksim course
    generate`` reads) gives each sample a course generated from it (seed ``seed``, stream the
    sample index) instead of ``course``; ``condition_speeds`` (%, as ``--condition-speeds``)
    keeps only the samples whose quasi-dynamic average speeds meet Table 1's within that many
    per cent and says so in ``conditioning``.

    With ``shard`` = ``(I, N)`` or ``"I/N"`` only shard I of N runs (the samples split in N
    contiguous parts) and the result is that shard's samples file as JSON text (what
    ``tracksim ensemble --shard I/N --out FILE`` writes); :func:`ensemble_merge` joins the N
    texts into the whole run's report.
    """
    out = _tracksim.ensemble(
        vehicle if vehicle is not None else load_vehicle(),
        int(samples),
        int(seed),
        [float(s) for s in speeds],
        method=method,
        course=_course_source(course),
        direction=direction,
        vary=[str(v) for v in vary],
        shard=_shard(shard),
        threads=threads,
        driver=_driver_path(driver),
        course_descriptor=_fspath(course_descriptor),
        condition_speeds=None if condition_speeds is None else float(condition_speeds),
    )
    return out if shard is not None else json.loads(out)


def ensemble_merge(
    shards: Sequence[Union[str, bytes, "os.PathLike[str]"]],
    condition_speeds: Optional[float] = None,
) -> Dict[str, Any]:
    """Merge shards of one ensemble run into its report, as
    ``tracksim ensemble merge FILE... --json`` (``timing`` is ``None``): the same numbers as
    the one run with the same seed and N.

    Each shard is a samples file's text (``str`` or ``bytes``, as :func:`ensemble` returns it
    in shard mode) or the path of a samples file (an :class:`os.PathLike`, e.g.
    :class:`pathlib.Path`). Raises :class:`InputError` when the shards come from different
    runs, a sample is missing or held twice, or a text is not a samples file.
    ``condition_speeds`` is as for :func:`ensemble`.
    """
    named: List[Tuple[str, str]] = []
    for k, s in enumerate(shards):
        if isinstance(s, bytes):
            named.append((f"shard {k + 1} (bytes)", s.decode("utf-8")))
        elif isinstance(s, str):
            named.append((f"shard {k + 1} (text)", s))
        else:
            path = os.fspath(s)
            try:
                with open(path, encoding="utf-8") as f:
                    named.append((path, f.read()))
            except OSError as e:
                raise InputError(f"{path}: cannot read: {e.strerror}") from None
    cond = None if condition_speeds is None else float(condition_speeds)
    return json.loads(_tracksim.ensemble_merge(named, cond))
