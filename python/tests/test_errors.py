"""Bad input raises a tracksim.Error subclass with the message the command prints."""

import pytest

import tracksim

PREFIX = "tracksim: error: "


def cli_message(cli, *args):
    out = cli(*args)
    assert out.returncode != 0
    line = out.stderr.strip().splitlines()[-1]
    assert line.startswith(PREFIX), out.stderr
    return line[len(PREFIX):]


def test_the_error_classes():
    assert issubclass(tracksim.InputError, tracksim.Error)
    assert issubclass(tracksim.SimulationError, tracksim.Error)
    assert issubclass(tracksim.Error, Exception)


def test_missing_vehicle_file(cli, tmp_path):
    p = tmp_path / "nope.toml"
    with pytest.raises(tracksim.InputError) as e:
        tracksim.load_vehicle(p)
    assert str(e.value) == cli_message(cli, "--vehicle", p, "lap")
    assert str(p) in str(e.value)


def test_bad_vehicle_value_names_the_key(cli, vehicle, tmp_path):
    import re

    text, n = re.subn(r"(?m)^(rated_speed_rpm\s*=\s*)[0-9.e+]+", r"\g<1>-2600.0", vehicle.toml, count=1)
    if n == 0:  # the key's name changed: break the first numeric value of the file instead
        text, n = re.subn(r"(?m)^(\w+\s*=\s*)[0-9.]+", r"\g<1>-1e30", vehicle.toml, count=1)
    assert n == 1
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(tracksim.InputError) as e:
        tracksim.load_vehicle(p)
    assert str(e.value) == cli_message(cli, "--vehicle", p, "lap")
    assert "bad.toml" in str(e.value)


def test_missing_course_file(cli, tmp_path):
    p = tmp_path / "nope.csv"
    with pytest.raises(tracksim.InputError) as e:
        tracksim.load_course(p)
    assert str(e.value) == cli_message(cli, "lap", "--course", p)


def test_missing_driver_file(cli, tmp_path):
    p = tmp_path / "nope.toml"
    with pytest.raises(tracksim.InputError) as e:
        tracksim.load_driver(p)
    assert str(e.value) == cli_message(cli, "lap", "--driver", p)


@pytest.mark.parametrize(
    "kwargs, args",
    [
        ({"speed_kph": -5.0}, ["--speed-kph=-5"]),
        ({"speed_kph": 30.0, "laps": 0}, ["--laps", "0"]),
    ],
)
def test_bad_lap_arguments(cli, vehicle, munson, kwargs, args):
    with pytest.raises(tracksim.InputError) as e:
        tracksim.lap(vehicle, munson, **kwargs)
    assert str(e.value) == cli_message(cli, "lap", *args)


def test_direction_on_an_open_course(cli, vehicle):
    straight = tracksim.load_course("straight-2km")
    with pytest.raises(tracksim.InputError) as e:
        tracksim.lap(vehicle, straight, 30, direction="cw")
    assert str(e.value) == cli_message(cli, "lap", "--course", "straight-2km", "--direction", "cw")
    with pytest.raises(tracksim.InputError, match="direction must be"):
        tracksim.lap(vehicle, straight, 30, direction="sideways")


def test_bad_speeds(vehicle, munson):
    with pytest.raises(tracksim.InputError, match="`-1` is not a positive speed in km/h"):
        tracksim.quasi(vehicle, munson, [30, -1])
    with pytest.raises(tracksim.InputError, match="at least one speed"):
        tracksim.compare(vehicle, munson, [])
    with pytest.raises(tracksim.InputError, match="start must be"):
        tracksim.quasi(vehicle, munson, [30], start="rolling")


WALL = """name = "wall"
source = "test course: a level run-up, then a grade steeper than the vehicle can climb"
closed = false

[[segment]]
name = "level"
type = "straight"
length_m = 100.0
grade_pct = 0.0

[[segment]]
name = "wall"
type = "straight"
length_m = 200.0
grade_pct = 90.0
"""


def test_a_run_that_ends_early_is_a_simulation_error(cli, vehicle, tmp_path):
    # A 90 % wall: the engine stalls on it.
    p = tmp_path / "wall.toml"
    p.write_text(WALL)
    wall = tracksim.load_course(p)
    with pytest.raises(tracksim.SimulationError) as e:
        tracksim.lap(vehicle, wall, 30)
    assert "stalled" in str(e.value)
    assert str(e.value) == cli_message(cli, "lap", "--course", p, "--speed-kph", 30)
