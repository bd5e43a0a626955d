"""What a lap costs from Python against the same lap's simulation inside the command.

Paired, alternating runs (this machine's wall clock swings 2-4x within seconds, so only pairs
run back to back compare): each pair times one `tracksim.lap(...)` call in this process (the
whole call: the simulation, the in-memory recording of every signal, the report, and building
`Lap.signals`) and one `tracksim lap --json` run of the command, whose `wall_time_s` is its
simulation alone (no process start, no loading). The order within a pair alternates. Prints the
median and quartiles of the pairs' ratios Python / command.

    python python/benches/lap_overhead.py --bin target/release/tracksim --pairs 20

Use a release wheel and a release binary of the same checkout.
"""

import argparse
import json
import statistics
import subprocess
import time

import tracksim


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True, help="the tracksim binary (release)")
    ap.add_argument("--pairs", type=int, default=20)
    ap.add_argument("--course", default="munson")
    ap.add_argument("--speed-kph", type=float, default=30.0)
    a = ap.parse_args()
    v = tracksim.load_vehicle()
    c = tracksim.load_course(a.course)

    def python_lap() -> float:
        t0 = time.perf_counter()
        lap = tracksim.lap(v, c, a.speed_kph)
        lap.signals
        return time.perf_counter() - t0

    def command_lap() -> float:
        out = subprocess.run(
            [a.bin, "lap", "--course", a.course, "--speed-kph", str(a.speed_kph), "--json"],
            capture_output=True, text=True, check=True,
        )
        return json.loads(out.stdout)["wall_time_s"]

    python_lap(), command_lap()  # warm caches
    ratios, py, cli = [], [], []
    for i in range(a.pairs):
        if i % 2 == 0:
            p, q = python_lap(), command_lap()
        else:
            q, p = command_lap(), python_lap()
        py.append(p)
        cli.append(q)
        ratios.append(p / q)
    qs = statistics.quantiles(ratios, n=4)
    print(
        json.dumps(
            {
                "pairs": a.pairs,
                "python_median_s": statistics.median(py),
                "command_median_s": statistics.median(cli),
                "ratio_median": statistics.median(ratios),
                "ratio_q1": qs[0],
                "ratio_q3": qs[2],
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
