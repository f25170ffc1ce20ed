"""Sweeps on Dask workers (issue 13): a real two-process LocalCluster gives the in-process results in
design order, whole histories or only the summary rows (swept on the workers), and Table 3.6's fits;
a worker killed mid-sweep is retried; a chunk that cannot run leaves its designs failed with the reason;
bad schedulers are refused. Reference: the in-process sweep (the same integrator)."""

import os
import threading

import numpy as np
import pytest

from hpmodel import cli, cluster, configs, excitation, simulation, vehicle
from hpmodel.params import Parameters

pytest.importorskip("distributed")
#: Dask clusters start in seconds and a killed worker is waited for (19 s measured): out of the quick run
pytestmark = pytest.mark.slow
P = Parameters()
SYSTEM = vehicle.VehicleSystem(configs.get("IC-I"), P, "derived", assumptions=vehicle.THESIS)
BUMP = excitation.RoadPulse("out")
SCHEDULER = "local:2"


@pytest.fixture(scope="module")
def workers():
    yield cluster.client(SCHEDULER)
    cluster.close(SCHEDULER)


def sweep(count, **kw):
    areas = np.linspace(0.5, 2.0, count) * configs.get("IC-I").orifice_area
    return simulation.sweep(SYSTEM, BUMP, 10.0, {"strut.orifice_area": areas}, 0.01, **kw)


def test_cluster_sweep_equals_the_in_process_sweep_in_design_order(workers):
    here, there = sweep(23), sweep(23, scheduler=SCHEDULER, chunk=5)  # 5 chunks, the last one short
    assert there.success.all() and there.messages == here.messages
    for name in ("theta_s", "x_s"):
        assert there.peak(name) == pytest.approx(here.peak(name), rel=1e-9, abs=1e-12)
    assert np.array_equal(there.designs, here.designs)


def test_a_worker_killed_mid_sweep_is_retried(workers):
    before = set(workers.run(os.getpid).values())
    victim = next(iter(workers.scheduler_info()["workers"]))

    def kill():
        try:
            workers.run(os._exit, 1, workers=[victim])
        except Exception:  # noqa: BLE001 - the worker dies before it can answer
            pass

    timer = threading.Timer(0.3, kill)
    timer.start()
    result = sweep(400, scheduler=SCHEDULER, chunk=10)
    timer.join()
    workers.wait_for_workers(2)
    after = set(workers.run(os.getpid).values())
    assert before != after  # the nanny restarted the killed worker
    here = sweep(400)
    assert result.success.all()
    assert result.peak("theta_s") == pytest.approx(here.peak("theta_s"), rel=1e-9, abs=1e-12)


def test_a_chunk_that_cannot_run_leaves_its_designs_failed(workers, monkeypatch):
    # a worker with another casadi refuses the chunk: every design says why, none is missing (the client's
    # own model is loaded first: its generated code's stamp check reads the same casadi version)
    sweep(2)
    monkeypatch.setattr(cluster.ca, "__version__", "0.0.0")
    result = sweep(6, scheduler=SCHEDULER, chunk=3)
    assert len(result.messages) == 6 and not result.success.any()
    assert all("casadi 0.0.0 on the client" in m for m in result.messages)


def test_summaries_swept_on_the_workers_equal_the_in_process_summaries(workers, tmp_path, capsys):
    # each chunk swept whole on a worker (integration, judging, summaries): only the rows travel
    areas = np.linspace(0.5, 2.0, 23) * configs.get("IC-I").orifice_area
    values = {"strut.orifice_area": areas}
    here = simulation.sweep(SYSTEM, BUMP, 10.0, values, 0.01).summaries()
    there = simulation.sweep_summaries(SYSTEM, BUMP, 10.0, values, 0.01, scheduler=SCHEDULER, chunk=5)
    assert [r["strut.orifice_area"] for r in there] == [r["strut.orifice_area"] for r in here]
    assert [r["message"] for r in there] == [r["message"] for r in here]
    for a, b in zip(here, there):
        assert b["peak_magnitude_theta_s_rad"] == pytest.approx(a["peak_magnitude_theta_s_rad"], rel=1e-9)
        assert b["min_pressure_pa"] == pytest.approx(a["min_pressure_pa"], rel=1e-9)
    table = tmp_path / "designs.csv"
    assert (
        cli.main(
            [
                "simulate",
                "--config",
                "IC-I",
                "--excitation",
                "bump-out-of-phase",
                "--duration",
                "1",
                "--sweep",
                "strut.orifice_area=5e-5:1e-4:4",
                "--scheduler",
                SCHEDULER,
                "--summaries",
                str(table),
                "--json",
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert '"swept": "strut.orifice_area"' in out and len(table.read_text().splitlines()) == 5
    assert (
        cli.main(
            [
                "simulate",
                "--config",
                "IC-I",
                "--excitation",
                "bump-out-of-phase",
                "--duration",
                "1",
                "--sweep",
                "strut.orifice_area=5e-5:1e-4:2",
                "--scheduler",
                SCHEDULER,
                "--jit",
            ]
        )
        == 2
    )
    assert "--jit goes with in-process sweeps" in capsys.readouterr().err


def test_a_summary_chunk_that_cannot_run_leaves_its_designs_rows_with_the_reason(workers, monkeypatch):
    sweep(2)  # the client's own model loaded first
    monkeypatch.setattr(cluster.ca, "__version__", "0.0.0")
    areas = np.linspace(0.5, 2.0, 5) * configs.get("IC-I").orifice_area
    rows = simulation.sweep_summaries(SYSTEM, BUMP, 1.0, {"strut.orifice_area": areas}, scheduler=SCHEDULER, chunk=2)
    assert [r["strut.orifice_area"] for r in rows] == pytest.approx(list(areas))
    assert not any(r["success"] for r in rows) and all("casadi 0.0.0 on the client" in r["message"] for r in rows)
    assert all(r["peak_magnitude_theta_s_rad"] is None for r in rows)


def test_fronts_on_workers_equal_the_in_process_fronts(workers):
    # design.fronts with a scheduler: one task per configuration and valve (cluster.map_tasks), rows in
    # task order and equal to the in-process ones; a failed task keeps its row with the reason
    from hpmodel import design

    road = ("C", 25.0, 0.5, 1)
    here = design.fronts(("IC-I", "UC"), factors=(), road=road, params=P)
    there = design.fronts(("IC-I", "UC"), factors=(), road=road, params=P, scheduler=SCHEDULER)
    assert [(r["config"], r["valve"]) for r in there] == [(r["config"], r["valve"]) for r in here]
    for a, b in zip(here, there):
        assert b["weighted_rms_vertical_m_per_s2"] == pytest.approx(a["weighted_rms_vertical_m_per_s2"], rel=1e-9)
        assert b["peak_roll_rad"] == pytest.approx(a["peak_roll_rad"], rel=1e-9)
    failed = cluster.map_tasks(divmod, [(7, 2), (1, 0)], SCHEDULER, "test")
    assert failed[0] == (3, 1) and isinstance(failed[1], cluster.ClusterError) and "ZeroDivisionError" in str(failed[1])


def test_table_3_6_fits_on_workers_equal_the_in_process_fits(workers, capsys):
    # one Dask task per configuration (cluster.map_tasks); a fit whose worker fails keeps its entry
    from hpmodel.thesis import identification

    here = identification.identify_interconnection_valves(P)
    there = identification.identify_interconnection_valves(P, names=("IC-I", "IC-IIa", "IC-III"), scheduler=SCHEDULER)
    for name in ("IC-I", "IC-IIa"):
        assert there[name].success and there[name].estimates == pytest.approx(here[name].estimates, rel=1e-9)
    lost = there["IC-III"]
    assert not lost.success and lost.estimates == {} and "the task's worker failed" in lost.message
    assert cli.main(["identify", "--table", "3.5", "--scheduler", SCHEDULER]) == 2
    assert "--scheduler local:2 goes with --table 3.6, not --table 3.5" in capsys.readouterr().err


def test_bad_schedulers_are_refused(capsys):
    for bad in ("", "local:0", "local:many", "somewhere"):
        with pytest.raises(cluster.SchedulerError):
            cluster.parse(bad)
    assert cluster.parse("local:3") == ("local", 3) and cluster.parse("tcp://10.0.0.1:8786")[0] == "tcp://10.0.0.1:8786"
    with pytest.raises(cluster.SchedulerError, match="chunk"):
        sweep(2, scheduler=SCHEDULER, chunk=0)
    assert cli.main(["simulate", "--config", "UC", "--excitation", "bump-out-of-phase", "--scheduler", "local"]) == 2
    assert "--scheduler local goes with --sweep" in capsys.readouterr().err
    assert (
        cli.main(
            [
                "simulate",
                "--config",
                "UC",
                "--excitation",
                "bump-out-of-phase",
                "--duration",
                "1",
                "--sweep",
                "strut.orifice_area=5e-5:1e-4:2",
                "--scheduler",
                "local:banana",
            ]
        )
        == 2
    )
    assert "WORKERS must be a whole number" in capsys.readouterr().err
