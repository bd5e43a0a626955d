"""Lap.signals: every recorded signal, with units, as the recordings hold them."""

import csv
import math
import re

import pyarrow as pa
import pytest

import tracksim


def test_one_column_per_signal_with_units(munson_lap):
    t = munson_lap.signals
    assert isinstance(t, pa.Table)
    names = t.column_names
    assert names[:3] == ["time", "distance", "elevation"]
    assert len(names) == len(set(names))
    for f in t.schema:
        assert f.type == pa.float64()
        assert f.metadata[b"unit"], f.name
        assert f.metadata[b"label"], f.name
    unit = {f.name: f.metadata[b"unit"].decode() for f in t.schema}
    assert unit["time"] == "s"
    assert unit["engine/speed"] == "rpm"
    assert unit["vehicle/speed"] == "km/h"
    assert unit["fuel/rate"] == "L/h"
    # 50 Hz over the whole run, run-in included.
    time = t.column("time").to_pylist()
    dt = [b - a for a, b in zip(time, time[1:])]
    assert all(abs(d - 0.02) < 1e-9 for d in dt)
    assert abs(time[-1] - munson_lap.summary["sim_time_s"]) < 0.03
    # The fuel signal ends where the summary's fuel (measured part only) says it grew.
    fuel = t.column("fuel/cumulative").to_pylist()
    assert fuel[-1] >= munson_lap.summary["fuel_l"] > 0.0


def test_columns_wrap_the_simulator_memory(munson_lap):
    cols = munson_lap._columns
    t = munson_lap.signals
    for i, name in enumerate(cols.names):
        buf = t.column(name).chunks[0].buffers()[1]
        assert buf.address == cols.buffer(i)[0], name
    # The table keeps the memory alive without the Lap.
    lap = tracksim.lap(tracksim.load_vehicle(), tracksim.load_course("straight-2km"), 20)
    table = lap.signals
    want = table.column("vehicle/speed").to_pylist()
    del lap
    import gc

    gc.collect()
    assert table.column("vehicle/speed").to_pylist() == want


def test_signals_equal_the_commands_csv(cli, tmp_path):
    course = tracksim.load_course("straight-2km")
    lap = tracksim.lap(tracksim.load_vehicle(), course, 20)
    path = tmp_path / "lap.csv"
    out = cli("lap", "--course", "straight-2km", "--speed-kph", 20, "--csv", path)
    assert out.returncode == 0, out.stderr
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header, data = rows[0], rows[1:]
    t = lap.signals
    unit = {f.name: f.metadata[b"unit"].decode() for f in t.schema}
    # Every CSV column `entity [unit]` (and the time, distance and elevation of the pose) is a
    # column of the table with the same unit and, row for row, the same values.
    pose = {"time_s": ("time", "s"), "distance_m": ("distance", "m"), "z_m": ("elevation", "m")}
    seen = set()
    for j, h in enumerate(header):
        m = re.fullmatch(r"(.+) \[(.+)\]", h)
        if m:
            key, u = m.groups()
        elif h in pose:
            key, u = pose[h]
        else:
            continue  # x_m, y_m, heading_rad: the signals vehicle/x, vehicle/y, vehicle/heading
        assert key in unit, f"CSV column {h} is not in Lap.signals"
        assert unit[key] == u, h
        col = t.column(key).to_pylist()
        assert len(col) == len(data), h
        for k, row in enumerate(data):
            x, y = float(row[j]), col[k]
            assert x == y or (math.isnan(x) and math.isnan(y)), (h, k, x, y)
        seen.add(key)
    assert seen == set(t.column_names), sorted(set(t.column_names) ^ seen)
