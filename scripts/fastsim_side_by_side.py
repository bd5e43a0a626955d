#!/usr/bin/env python3
"""Simulated seconds per wall second: FASTSim 3.1's in-process UDDS run against whole tracksim
processes, in paired, alternating runs.

    python3 -m venv /tmp/fastsim && /tmp/fastsim/bin/pip install fastsim==3.1.0
    /tmp/fastsim/bin/python scripts/fastsim_side_by_side.py --pairs 10

Each pair times, back to back, (1) FASTSim's `SimDrive.run()` (its walk) of the UDDS cycle (1,369 s) with
the 2012 Ford Fusion resource vehicle and no per-step history, in this process, and (2) a whole
`tracksim quasi --speeds 30 --json` process (start-up, tables, recovery runs and both laps; its
simulated time is one lap, the with-steering lap's length over its average speed) or (3) a whole
`tracksim lap --speed-kph 30 --json` process (simulated time: run-in and lap, `sim_time_s`).
The order inside a pair alternates, so a change of the machine's speed hits both sides alike;
the ratio of each pair is printed with the median and quartiles over the pairs.
"""

import argparse
import json
import statistics
import subprocess
import time
from pathlib import Path


def fastsim_walk():
    """One in-process UDDS walk: (simulated s, wall s)."""
    import fastsim

    veh = fastsim.Vehicle.from_resource("2012_Ford_Fusion.yaml").to_dict()
    veh["save_interval"] = None  # no per-step history, the fastest way FASTSim walks
    vehicle = fastsim.Vehicle.from_dict(veh)
    cycle = fastsim.Cycle.from_resource("udds.csv")
    duration = cycle.to_dict()["time_seconds"][-1]
    sd = fastsim.SimDrive(vehicle, cycle)
    t0 = time.perf_counter()
    sd.run()
    return duration, time.perf_counter() - t0


def tracksim_run(exe, args):
    """A whole tracksim process: (parsed JSON, wall s)."""
    t0 = time.perf_counter()
    out = subprocess.run([exe, *args], check=True, capture_output=True, text=True).stdout
    return json.loads(out), time.perf_counter() - t0


def quartiles(xs):
    q = statistics.quantiles(xs, n=4) if len(xs) > 1 else [xs[0]] * 3
    return q[0], statistics.median(xs), q[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    root = Path(__file__).resolve().parent.parent
    ap.add_argument("--tracksim", default=str(root / "target" / "release" / "tracksim"))
    ap.add_argument("--pairs", type=int, default=10)
    ap.add_argument("--speed-kph", type=float, default=30.0)
    a = ap.parse_args()
    v = f"{a.speed_kph:g}"
    lap_len_m = tracksim_run(a.tracksim, ["lap", "--speed-kph", v, "--json"])[0]["distance_m"]

    def quasi():
        rep, wall = tracksim_run(a.tracksim, ["quasi", "--speeds", v, "--json"])
        steer_kph = rep["rows"][0]["steer"]["avg_speed_kph"]
        return lap_len_m / (steer_kph / 3.6), wall

    def lap():
        rep, wall = tracksim_run(a.tracksim, ["lap", "--speed-kph", v, "--json"])
        return rep["sim_time_s"], wall

    fastsim_walk()  # warm-up: imports and the extension's first load
    for name, run in [(f"quasi --speeds {v}", quasi), (f"lap --speed-kph {v}", lap)]:
        ratios, fs_rates, ts_rates = [], [], []
        for i in range(a.pairs):
            order = [fastsim_walk, run] if i % 2 == 0 else [run, fastsim_walk]
            res = {f: f() for f in order}
            (fs_sim, fs_wall), (ts_sim, ts_wall) = res[fastsim_walk], res[run]
            fs_rates.append(fs_sim / fs_wall)
            ts_rates.append(ts_sim / ts_wall)
            ratios.append(ts_rates[-1] / fs_rates[-1])
            print(
                f"pair {i + 1}: FASTSim {fs_rates[-1]:,.0f}x real time, "
                f"tracksim {name} {ts_rates[-1]:,.0f}x, ratio {ratios[-1]:.3f}"
            )
        lo, med, hi = quartiles(ratios)
        print(
            f"== tracksim {name} / FASTSim UDDS walk, {a.pairs} pairs: median ratio {med:.3f} "
            f"(quartiles {lo:.3f}-{hi:.3f}); FASTSim median {statistics.median(fs_rates):,.0f}x, "
            f"tracksim median {statistics.median(ts_rates):,.0f}x real time"
        )


if __name__ == "__main__":
    main()
