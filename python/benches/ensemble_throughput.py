"""Ensemble throughput of a Dask LocalCluster of two worker processes against the command's
threaded run on two threads.

Paired, alternating runs (this machine's wall clock swings 2-4x within seconds, so only pairs
run back to back compare): each pair times one `tracksim ensemble --threads 2 --json` run of
the command (the whole process: start, loading, samples, report) and one
`tracksim.dask.ensemble(client, ...)` on a `LocalCluster(n_workers=2, processes=True,
threads_per_worker=1)` over TCP (submit to merged report; the cluster is started once, before
the pairs). The order within a pair alternates, and each pair checks that the two reports hold
the same numbers. Prints samples/s of both and the median and quartiles of the pairs' ratios
Dask / command, and the CPU time (user + system) each side spent per sample: the command's
process; the Dask workers, their nannies and this process (client and scheduler). The CPU
figure does not depend on what else the machine runs; the wall-clock one does.

    python python/benches/ensemble_throughput.py --bin target/release/tracksim --pairs 6

Use a wheel and a binary of the same checkout and profile.
"""

import argparse
import json
import resource
import statistics
import subprocess
import time

import tracksim
import tracksim.dask


def _cpu_s(who):
    r = resource.getrusage(who)
    return r.ru_utime + r.ru_stime


def _cpu_here():
    return _cpu_s(resource.RUSAGE_SELF)


def _numbers(report):
    """The report without its timing, for the equality check."""
    return {k: v for k, v in report.items() if k != "timing"}


def main() -> None:
    from distributed import Client, LocalCluster

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True, help="the tracksim binary")
    ap.add_argument("--pairs", type=int, default=6)
    ap.add_argument("--samples", type=int, default=32)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--speeds", default="15,30,45", help="target speeds, km/h")
    ap.add_argument("--vary", default="vehicle,course",
                    help="groups of bands that vary (the figures in docs/python.md vary these two)")
    ap.add_argument("--shards", type=int, default=None, help="Dask tasks (default: 4 per worker)")
    a = ap.parse_args()
    speeds = [float(s) for s in a.speeds.split(",")]

    t0 = time.perf_counter()
    cluster = LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, protocol="tcp", dashboard_address=None
    )
    client = Client(cluster)
    start_s = time.perf_counter() - t0

    def cluster_cpu():
        workers = sum(client.run(_cpu_here).values())
        nannies = sum(client.run(_cpu_here, nanny=True).values())
        return workers + nannies + _cpu_here()

    def command_run():
        c = _cpu_s(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        out = subprocess.run(
            [a.bin, "ensemble", "--samples", str(a.samples), "--seed", str(a.seed),
             "--speeds", a.speeds, "--vary", a.vary, "--threads", "2", "--json"],
            capture_output=True, text=True, check=True,
        )
        wall = time.perf_counter() - t
        cpu_per_sample.setdefault("command", []).append(
            (_cpu_s(resource.RUSAGE_CHILDREN) - c) / a.samples
        )
        return wall, json.loads(out.stdout)

    def dask_run():
        c = cluster_cpu()
        t = time.perf_counter()
        rep = tracksim.dask.ensemble(
            client, samples=a.samples, seed=a.seed, speeds=speeds, shards=a.shards,
            vary=a.vary.split(","),
        )
        wall = time.perf_counter() - t
        cpu_per_sample.setdefault("dask", []).append((cluster_cpu() - c) / a.samples)
        return wall, rep

    cpu_per_sample = {}

    # warm up: the workers import tracksim, the page cache holds the binary
    tracksim.dask.ensemble(client, samples=2, seed=a.seed, speeds=speeds[:1],
                           vary=a.vary.split(","))
    subprocess.run([a.bin, "bands"], capture_output=True, check=True)
    cpu_per_sample.clear()

    cli_rate, dask_rate, ratios = [], [], []
    for i in range(a.pairs):
        if i % 2 == 0:
            (qw, qr), (pw, pr) = command_run(), dask_run()
        else:
            (pw, pr), (qw, qr) = dask_run(), command_run()
        if _numbers(qr) != _numbers(pr):
            raise SystemExit("the Dask report differs from the command's")
        cli_rate.append(a.samples / qw)
        dask_rate.append(a.samples / pw)
        ratios.append((a.samples / pw) / (a.samples / qw))
        print(f"pair {i + 1}: command {a.samples / qw:.3f}/s "
              f"({cpu_per_sample['command'][-1]:.3f} CPU s/sample), dask {a.samples / pw:.3f}/s "
              f"({cpu_per_sample['dask'][-1]:.3f} CPU s/sample)", flush=True)
    client.close()
    cluster.close()
    qs = statistics.quantiles(ratios, n=4) if len(ratios) > 1 else [ratios[0]] * 3
    print(json.dumps({
        "pairs": a.pairs,
        "samples": a.samples,
        "speeds_kph": speeds,
        "cluster_start_s": start_s,
        "command_samples_per_s_median": statistics.median(cli_rate),
        "dask_samples_per_s_median": statistics.median(dask_rate),
        "ratio_median": statistics.median(ratios),
        "ratio_q1": qs[0],
        "ratio_q3": qs[2],
        "ratio_min": min(ratios),
        "ratios": ratios,
        "command_cpu_s_per_sample_median": statistics.median(cpu_per_sample["command"]),
        "dask_cpu_s_per_sample_median": statistics.median(cpu_per_sample["dask"]),
    }, indent=2))


if __name__ == "__main__":
    main()
