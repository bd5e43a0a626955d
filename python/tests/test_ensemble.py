"""Bands and ensembles: the same reports as `tracksim bands` / `tracksim ensemble`, shards that
merge into the one run, the command's messages on bad input, and a run on a Dask LocalCluster
of two worker processes over TCP."""

import re
from pathlib import Path

import pytest

import tracksim
from helpers import assert_same
from test_errors import PREFIX, cli_message

# Small, so the tests take seconds: 8 samples of seed 5 at two targets.
SAMPLES = 8
SEED = 5
SPEEDS = (15.0, 45.0)
SPEEDS_ARG = "15,45"


REPO = Path(__file__).resolve().parents[2]


def _with_test_bands(text, bands):
    """`text` (TOML) with its own `*_band` keys taken out and `bands` put in: {table: line}."""
    text = "\n".join(
        line for line in text.splitlines()
        if not re.match(r"\s*\w+_band\s*=", line)
    )
    for table, line in bands.items():
        head = f"\n{table}\n"
        at = text.index(head) + len(head)
        text = text[:at] + line + "\n" + text[at:]
    return text


@pytest.fixture(scope="module")
def banded(tmp_path_factory):
    """The embedded vehicle and the Munson course file with a known set of test bands (so the
    test does not move when the files' own bands are revised): (vehicle path, course path)."""
    d = tmp_path_factory.mktemp("banded")
    v = d / "vehicle.toml"
    c = d / "course.toml"
    v.write_text(_with_test_bands(tracksim.load_vehicle().toml, {
        "[surfaces.secondary_road]":
            'mu_lateral_band = { low = 0.5, high = 0.7, source = "test band" }',
        "[steering]":
            'k1_slope_band = { low = 0.15, high = 0.30, distribution = "triangular", '
            'source = "test band" }',
    }))
    c.write_text(_with_test_bands((REPO / "courses" / "munson.toml").read_text(), {
        "[calibration]":
            'radius_scale_band = { low = 0.60, high = 0.67, distribution = "normal", '
            'source = "test band" }',
    }))
    return v, c


def run_args(banded):
    """The common keyword arguments of the package's ensemble calls."""
    return dict(
        samples=SAMPLES, seed=SEED, speeds=SPEEDS, course=str(banded[1]),
        vehicle=tracksim.load_vehicle(banded[0]),
    )


def cli_args(banded, *extra, seed=SEED):
    """The same run's command line."""
    return (
        "--vehicle", banded[0], "ensemble", "--course", banded[1], "--samples", SAMPLES,
        "--seed", seed, "--speeds", SPEEDS_ARG, *extra,
    )


@pytest.fixture(scope="module")
def cli_ensemble(cli_json, banded):
    """`tracksim ensemble` with the module's inputs, seed and N."""
    return cli_json(*cli_args(banded, "--threads", 2))


def test_bands_equal_the_command(cli_json, banded):
    v, c = banded
    assert_same(tracksim.bands(), cli_json("bands"))
    py = tracksim.bands(tracksim.load_vehicle(v), c)
    assert_same(py, cli_json("--vehicle", v, "bands", "--course", c))
    keys = {p["key"] for p in py["parameters"]}
    assert {"surfaces.secondary_road.mu_lateral", "steering.k1_slope"} <= keys, keys
    # the same bands from a Course object and an explicit driver file
    drv = REPO / "drivers" / "pid-follower.toml"
    again = tracksim.bands(tracksim.load_vehicle(v), tracksim.load_course(c), drv)
    assert_same(again, cli_json("--vehicle", v, "bands", "--course", c, "--driver", drv))


def test_ensemble_equals_the_command(cli_ensemble, banded):
    py = tracksim.ensemble(**run_args(banded), threads=1)
    assert_same(py, cli_ensemble)
    assert py["samples"] == SAMPLES and py["succeeded"] == SAMPLES
    assert [r["target_kph"] for r in py["rows"]] == list(SPEEDS)
    # the three test bands and, by default, the curvature group's GPS noise
    assert len(py["parameters"]) == 4
    assert py["parameters"][-1]["name"] == "gps_sigma_m"
    assert py["vary"] == ["vehicle", "course", "curvature"]
    assert py["timing"]["threads"] == 1 and py["timing"]["samples_per_s"] > 0.0
    d = py["rows"][1]["steer_delta_pct"]
    assert d["p5"] < d["p95"], "the bands move the steering delta"


def test_shards_merge_into_the_one_run(cli, cli_ensemble, banded, tmp_path):
    texts = [tracksim.ensemble(**run_args(banded), shard=(i, 2), threads=1) for i in (1, 2)]
    assert all(isinstance(t, str) and '"tracksim-ensemble-samples"' in t for t in texts)
    merged = tracksim.ensemble_merge([texts[1], texts[0].encode()])
    assert merged["timing"] is None
    assert_same(merged, cli_ensemble)
    # a shard the command wrote merges with the package's, given by path
    p = tmp_path / "s1.json"
    out = cli(*cli_args(banded, "--shard", "1/2", "--out", p))
    assert out.returncode == 0, out.stderr
    assert_same(tracksim.ensemble_merge([p, texts[1]]), cli_ensemble)
    # a missing shard: the command's message
    with pytest.raises(tracksim.InputError) as e:
        tracksim.ensemble_merge([p])
    assert str(e.value) == cli_message(cli, "ensemble", "merge", p)
    assert "missing shard" in str(e.value)
    # a shard of another seed: the same message, naming the file
    other = tmp_path / "other.json"
    out = cli(*cli_args(banded, "--shard", "8/8", "--out", other, seed=SEED + 1))
    assert out.returncode == 0, out.stderr
    with pytest.raises(tracksim.InputError) as e:
        tracksim.ensemble_merge([p, other])
    assert str(e.value) == cli_message(cli, "ensemble", "merge", p, other)
    assert "seed" in str(e.value) and "other.json" in str(e.value)
    with pytest.raises(tracksim.InputError, match="not an ensemble samples file"):
        tracksim.ensemble_merge(["{}"])


def test_a_conditioned_ensemble_equals_the_command(cli_json, banded):
    py = tracksim.ensemble(**run_args(banded), threads=1, condition_speeds=3.0)
    assert_same(py, cli_json(*cli_args(banded, "--condition-speeds", 3, "--threads", 1)))
    c = py["conditioning"]
    assert c["tolerance_pct"] == 3.0 and c["accepted"] <= c["judged"] == SAMPLES, c
    texts = [tracksim.ensemble(**run_args(banded), shard=(i, 2), threads=1) for i in (1, 2)]
    assert_same(tracksim.ensemble_merge(texts, condition_speeds=3.0), py)
    with pytest.raises(tracksim.Error, match="--condition-speeds"):
        tracksim.ensemble(**run_args(banded), condition_speeds=0.0)


def test_a_descriptor_ensemble_equals_the_command(cli_json):
    desc = REPO / "courses" / "munson-like.toml"
    kw = dict(samples=2, seed=SEED, speeds=(15.0,), vary=["course"], threads=1)
    py = tracksim.ensemble(**kw, course_descriptor=desc)
    cli = cli_json("ensemble", "--course-descriptor", desc, "--samples", 2, "--seed", SEED,
                   "--speeds", 15, "--vary", "course", "--threads", 1)
    assert_same(py, cli)
    assert py != tracksim.ensemble(**kw), "the generated courses are not Munson"


def test_a_dynamic_ensemble_drives_with_the_given_driver(cli_json, tmp_path):
    # the embedded driver with a planned lateral acceleration of 0.3 g instead of its own
    text = (REPO / "drivers" / "pid-follower.toml").read_text()
    line = next(x for x in text.splitlines() if x.startswith("lateral_accel_max_g"))
    drv = tmp_path / "driver.toml"
    drv.write_text(text.replace(line, "lateral_accel_max_g = 0.3 # test value"))
    kw = dict(samples=2, seed=SEED, speeds=(40.0,), method="dynamic", vary=["vehicle"],
              threads=1)
    py = tracksim.ensemble(**kw, driver=drv)
    cli = cli_json("ensemble", "--driver", drv, "--method", "dynamic", "--samples", 2,
                   "--seed", SEED, "--speeds", 40, "--vary", "vehicle", "--threads", 1)
    assert_same(py, cli)
    assert py["succeeded"] == 2, py["failures"]
    default = tracksim.ensemble(**kw)
    slow, own = py["rows"][0]["steer"], default["rows"][0]["steer"]
    assert slow["avg_speed_kph"]["p50"] < own["avg_speed_kph"]["p50"], (slow, own)


@pytest.mark.parametrize(
    "kwargs, args",
    [
        ({"vary": ["tyres"]}, ["--vary", "tyres"]),
        ({"samples": 0}, ["--samples", "0"]),
        ({"samples": 70000}, ["--samples", "70000"]),
        ({"course": "circle-50m.csv"}, ["--course", "circle-50m.csv"]),
    ],
)
def test_bad_ensemble_arguments(cli, kwargs, args):
    with pytest.raises(tracksim.InputError) as e:
        tracksim.ensemble(**{"samples": 4, "speeds": SPEEDS, **kwargs})
    assert str(e.value) == cli_message(cli, "ensemble", "--speeds", SPEEDS_ARG, *args)


def test_bad_shard_is_the_commands_message(cli):
    with pytest.raises(tracksim.InputError) as e:
        tracksim.ensemble(samples=4, speeds=SPEEDS, shard=(3, 2))
    out = cli("ensemble", "--shard", "3/2", "--out", "never.json")
    assert out.returncode != 0 and str(e.value) in out.stderr, (str(e.value), out.stderr)


def test_dask_local_cluster_equals_the_command(cli_ensemble, banded):
    distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed")
    import tracksim.dask

    with distributed.LocalCluster(
        n_workers=2,
        processes=True,
        threads_per_worker=1,
        protocol="tcp",
        dashboard_address=None,
    ) as cluster, distributed.Client(cluster) as client:
        assert client.scheduler.address.startswith("tcp://")
        assert len(client.nthreads()) == 2
        with distributed.get_task_stream(client) as stream:
            report = tracksim.dask.ensemble(client, **run_args(banded))
        # where the shards ran: every shard a task, on both worker processes
        ran = [t for t in stream.data if "_run_shard" in str(t.get("key"))]
        workers = {t["worker"] for t in ran}
        conditioned = tracksim.dask.ensemble(client, **run_args(banded), condition_speeds=3.0)
    assert conditioned["conditioning"]["tolerance_pct"] == 3.0
    assert_same(conditioned, tracksim.ensemble(**run_args(banded), condition_speeds=3.0))
    assert_same(report, cli_ensemble)
    assert report["timing"]["shards"] == tracksim.dask.SHARDS_PER_THREAD * 2
    assert report["timing"]["threads"] == 2
    assert len(ran) == report["timing"]["shards"], stream.data
    assert len(workers) == 2, workers


def test_ensemble_releases_the_gil():
    import threading
    import time

    done = threading.Event()
    result = {}

    def run():
        result["report"] = tracksim.ensemble(samples=2, speeds=(15.0,), threads=1)
        done.set()

    t = threading.Thread(target=run)
    t0 = time.perf_counter()
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    wall = time.perf_counter() - t0
    # Holding the GIL for the whole run would leave this loop one or two ticks.
    assert result["report"]["succeeded"] == 2
    assert wall > 0.05
    assert ticks > 20, f"{ticks} ticks in {wall:.2f} s"
