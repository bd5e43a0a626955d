"""The cost of steering as bands: a fan chart of the steering delta (with-steer over W/O-steer
fuel, %) against target speed (km/h), P5-P95 shaded, P50 drawn, the source paper's Table 1
points on top, from a quasi-dynamic ensemble over the vehicle and course bands.

Runs the ensemble on a Dask cluster: a local one (``--workers`` worker processes on this
machine) or the one whose scheduler is at ``--scheduler tcp://HOST:8786``. Needs the tracksim
package with its extras: ``pip install "./python[dask,plot]"``.

    python examples/steering_cost.py --samples 64 --out steering_cost.png
    python examples/steering_cost.py --scheduler tcp://10.0.0.5:8786 --samples 1024
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import tracksim
import tracksim.dask


def fan_chart(report: dict, out: Path) -> None:
    """Draws the steering delta's P5-P50-P95 against target speed and saves it as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = report["rows"]
    x = [r["target_kph"] for r in rows]
    band = [r["steer_delta_pct"] for r in rows]
    fig, ax = plt.subplots(figsize=(7.5, 4.5), dpi=120)
    ax.fill_between(x, [b["p5"] for b in band], [b["p95"] for b in band],
                    color="tab:blue", alpha=0.25, label="P5-P95 of the samples")
    ax.plot(x, [b["p50"] for b in band], color="tab:blue", marker="o", label="P50")
    paper = [(r["target_kph"], r["paper"]["steer_delta_pct"]) for r in rows if r.get("paper")]
    if paper:
        ax.plot(*zip(*paper), linestyle="none", marker="s", color="tab:red",
                label="source paper, Table 1")
    ax.set_xlabel("target speed, km/h")
    ax.set_ylabel("steering delta (with-steer over W/O-steer fuel), %")
    varied = ", ".join(report["vary"])
    ax.set_title(
        f"Steering cost on {report.get('course', 'the course')}: {report['succeeded']} of "
        f"{report['samples']} samples, seed {report['seed']}, "
        f"{len(report['parameters'])} bands ({varied})",
        fontsize=9,
    )
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://10.0.0.5:8786 "
                    "(default: a local cluster)")
    ap.add_argument("--workers", type=int, default=2,
                    help="worker processes of the local cluster (default 2)")
    ap.add_argument("--samples", type=int, default=64, help="ensemble samples N (default 64)")
    ap.add_argument("--seed", type=int, default=1, help="design seed (default 1)")
    ap.add_argument("--speeds", default=",".join(f"{s:g}" for s in tracksim.TABLE1_SPEEDS_KPH),
                    help="target speeds, km/h, comma-separated (default: Table 1's)")
    ap.add_argument("--vehicle", help="vehicle file (TOML; default: the embedded Bradley)")
    ap.add_argument("--course", default="munson",
                    help="course: a built-in name or a segment-TOML file (default munson)")
    ap.add_argument("--out", type=Path, default=Path("steering_cost.png"), help="PNG to write")
    ap.add_argument("--json", type=Path, help="also write the ensemble report (JSON) here")
    a = ap.parse_args()

    from distributed import Client, LocalCluster

    speeds = [float(s) for s in a.speeds.split(",")]
    vehicle = tracksim.load_vehicle(a.vehicle)
    if a.scheduler:
        client, cluster = Client(a.scheduler), None
    else:
        cluster = LocalCluster(n_workers=a.workers, processes=True, threads_per_worker=1,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        report = tracksim.dask.ensemble(client, samples=a.samples, seed=a.seed, speeds=speeds,
                                        vehicle=vehicle, course=a.course)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    report["course"] = Path(a.course).name
    if a.json:
        a.json.write_text(json.dumps(report, indent=2))
    fan_chart(report, a.out)
    t = report["timing"]
    print(f"{a.out}: {report['succeeded']} of {report['samples']} samples in {t['wall_s']:.1f} s "
          f"({t['samples_per_s']:.2f} samples/s on {t['threads']} worker threads)")


if __name__ == "__main__":
    main()
