"""Type hints of the native module tracksim._tracksim (use the tracksim module, which wraps it)."""

from typing import List, Optional, Sequence, Tuple

__version__: str

class Error(Exception):
    """Base class of every tracksim error; the message is the one the command prints."""

class InputError(Error):
    """Bad input: unreadable file, bad key or value, an argument the run cannot use."""

class SimulationError(Error):
    """A run that ended early: a stall, a numerical blow-up, no transmission solution."""

class Vehicle:
    """A validated vehicle spec."""

    @property
    def name(self) -> str:
        """The file it was read from (``<embedded vehicles/bradley-m2a2.toml>`` by default)."""
    @property
    def toml(self) -> str:
        """The vehicle file's TOML text."""
    @property
    def embedded(self) -> bool:
        """True for the embedded M2A2 Bradley."""

class Course:
    """A course centreline resampled at 1 m."""

    @property
    def source(self) -> str:
        """What it was loaded from: a built-in name or a file path."""
    @property
    def name(self) -> str: ...
    @property
    def length_m(self) -> float:
        """Centreline length, m."""
    @property
    def closed(self) -> bool:
        """True for a closed loop."""
    @property
    def direction(self) -> Optional[str]:
        """``"cw"`` or ``"ccw"`` for a loop with net turning, else ``None``."""

class Driver:
    """A driver file: path-follower parameters and the speed-loop gain schedule."""

    @property
    def path(self) -> Optional[str]:
        """The file it was read from (``None``: the embedded pid-follower)."""

class SignalColumns:
    """Recorded signals, one float64 column each (time s, distance m, elevation m, signals)."""

    def __len__(self) -> int: ...
    @property
    def rows(self) -> int: ...
    @property
    def names(self) -> List[str]: ...
    @property
    def labels(self) -> List[str]: ...
    @property
    def units(self) -> List[str]: ...
    def buffer(self, i: int) -> Tuple[int, int]:
        """``(address, bytes)`` of column ``i``; valid while this object lives."""
    @property
    def events(self) -> List[Tuple[float, str, str]]: ...

def load_vehicle(path: Optional[str] = None) -> Vehicle: ...
def vehicle_from_text(name: str, text: str) -> Vehicle: ...
def load_course(name_or_path: str = "munson") -> Course: ...
def load_course_turned(name_or_path: str, direction: Optional[str] = None) -> Course: ...
def load_driver(path: Optional[str] = None) -> Driver: ...
def lap(
    vehicle: Vehicle,
    course: Course,
    speed_kph: float,
    laps: int = 1,
    direction: Optional[str] = None,
    driver: Optional[Driver] = None,
    rrd: Optional[str] = None,
    record_hz: float = 50.0,
    signals: bool = True,
) -> Tuple[str, Optional[SignalColumns]]:
    """One lap at ``speed_kph`` (km/h): the ``tracksim lap --json`` report as JSON text and the
    recorded signals (``None`` when ``signals`` is false)."""
def quasi(
    vehicle: Vehicle,
    course: Course,
    speeds_kph: Sequence[float],
    direction: Optional[str] = None,
    start: str = "standing",
    turn_limit_g: Optional[float] = None,
    threads: Optional[int] = None,
) -> str:
    """The ``tracksim quasi --json`` report as JSON text."""
def compare(
    vehicle: Vehicle,
    course: Course,
    speeds_kph: Sequence[float],
    direction: Optional[str] = None,
    driver: Optional[Driver] = None,
    rrd: Optional[str] = None,
    plots: Optional[str] = None,
    threads: Optional[int] = None,
    record_hz: float = 50.0,
) -> str:
    """The ``tracksim compare --json`` report as JSON text."""
def bands(vehicle: Vehicle, course: str = "munson", driver: Optional[str] = None) -> str:
    """The ``tracksim bands --json`` report (every band: nominal, low, high in the value's
    units, distribution, source) as JSON text."""
def ensemble(
    vehicle: Vehicle,
    samples: int,
    seed: int,
    speeds_kph: Sequence[float],
    method: str = "quasi",
    course: str = "munson",
    direction: Optional[str] = None,
    vary: Sequence[str] = ("vehicle", "course", "curvature"),
    shard: Optional[Tuple[int, int]] = None,
    threads: Optional[int] = None,
    driver: Optional[str] = None,
    course_descriptor: Optional[str] = None,
    condition_speeds: Optional[float] = None,
) -> str:
    """``samples`` samples of seed ``seed`` at ``speeds_kph`` (km/h): the
    ``tracksim ensemble --json`` report as JSON text; with ``shard`` = (I, N), shard I's
    samples file text instead. ``driver`` and ``course_descriptor`` are file paths."""
def ensemble_merge(
    shards: Sequence[Tuple[str, str]], condition_speeds: Optional[float] = None
) -> str:
    """Merges (name, samples file text) pairs into the ``tracksim ensemble merge --json``
    report (JSON text)."""
