"""Lap.signals holds every signal of the lap's .rrd recording, sample for sample.

Reads the recording with the Rerun SDK (rerun-sdk 0.36.3, which scripts/test-all.sh installs);
skipped with the reason when the SDK cannot be imported.
"""

import math
from collections import defaultdict

import pytest

import tracksim

rerun_experimental = pytest.importorskip(
    "rerun.experimental", reason="rerun-sdk 0.36.3 is needed to read .rrd files"
)


def test_signals_hold_every_series_of_the_rrd(tmp_path):
    path = tmp_path / "lap.rrd"
    lap = tracksim.lap(
        tracksim.load_vehicle(), tracksim.load_course("straight-2km"), 20, rrd=path
    )
    table = lap.signals
    # Every (plot component, instance) series of the recording's `signals` entity, by time.
    series = defaultdict(dict)
    times = []
    for chunk in rerun_experimental.RrdReader(str(path)).stream():
        if str(chunk.entity_path) != "/signals":
            continue
        rb = chunk.to_record_batch()
        if "sim_time" not in rb.schema.names:
            continue
        import pyarrow as pa

        ns = rb.column("sim_time").cast(pa.int64()).to_pylist()
        t = [x * 1e-9 for x in ns]
        times += t
        for name in rb.schema.names:
            if "/" not in name:
                continue
            for row, values in zip(t, rb.column(name).to_pylist()):
                if values is None:
                    continue
                for j, v in enumerate(values):
                    series[(name, j)][row] = v
    assert series, "no signals in the recording"
    times = sorted(times)
    assert len(times) == table.num_rows
    ours = table.column("time").to_pylist()
    assert all(abs(a - b) < 1e-6 for a, b in zip(times, ours))

    unit = {f.name: f.metadata[b"unit"].decode() for f in table.schema}
    signal_names = [n for n in table.column_names if "/" in n]
    columns = {n: table.column(n).to_pylist() for n in signal_names}

    def same(a, b):
        return a == b or (math.isnan(a) and math.isnan(b))

    # Each recorded series is exactly one column of the table, value for value, and each plot
    # component's series share a unit (a plot is one subsystem and one unit).
    matched = {}
    for (component, j), by_time in sorted(series.items()):
        values = [by_time.get(t, math.nan) for t in times]
        hits = [
            n
            for n in signal_names
            if n not in matched.values()
            and n.split("/")[0] == component.split("/")[0]
            and all(same(a, b) for a, b in zip(values, columns[n]))
        ]
        assert hits, f"series {component}[{j}] is no column of Lap.signals"
        matched[(component, j)] = hits[0]
    assert sorted(matched.values()) == sorted(signal_names), "a signal is not in the .rrd"
    by_component = defaultdict(set)
    for (component, _), name in matched.items():
        by_component[component].add(unit[name])
    assert all(len(u) == 1 for u in by_component.values()), by_component
