# Problems from Python: B3 solved to its known optimum, check(), dicts and files agreeing,
# overrides, solver options, warm starts, callbacks and time limits.
import math

import numpy as np
import pytest

import belay


def test_b3_reaches_the_known_optimum(b3):
    r = belay.load(b3).solve()
    assert r.success and r.status == "Solve_Succeeded"
    assert r.parameters["T"] == pytest.approx(1.8016, abs=1e-3)
    assert r.final_time == pytest.approx(r.parameters["T"], rel=1e-12)
    assert r.objective == pytest.approx(1.8016, abs=1e-3)
    # Trajectories by name, sized by the horizon (40 intervals, 41 nodes).
    assert sorted(r.states) == ["v", "x", "y"] and list(r.controls) == ["theta"]
    assert r.time.shape == (41,) and r.states["x"].shape == (41,)
    assert r.controls["theta"].shape == (40,)
    assert r.states["x"][0] == pytest.approx(0, abs=1e-8)
    assert r.states["x"][-1] == pytest.approx(10, abs=1e-6)
    assert r.states["y"][-1] == pytest.approx(5, abs=1e-6)
    # Multipliers and the decision vector have the NLP's sizes.
    assert r.decision_vector.size == r.nlp["variables"]
    assert r.multipliers["constraints"].size == r.nlp["constraints"]
    assert r.multipliers["bounds"].size == r.nlp["variables"]
    assert isinstance(r.stats["iterations"], int) and r.stats["iterations"] > 0
    assert r.stats["setup_time"] > 0


def test_check_gives_the_cli_summary(cli_data, run_belay):
    import json

    s = belay.load(cli_data / "good.yaml").check()
    assert s["variables"] == 104
    fam = {f["family"]: f["rows"] for f in s["families"]}
    assert fam["continuity"] == 80
    cli = json.loads(run_belay("check", "--json", cli_data / "good.yaml").stdout)
    assert s == cli


def test_from_dict_equals_load(b3):
    file_problem = belay.load(b3)
    d = file_problem.config
    dict_problem = belay.Problem.from_dict(d)
    assert dict_problem.file is None and file_problem.file == str(b3)
    assert dict_problem.check()["fingerprint"] == file_problem.check()["fingerprint"]


def test_overrides_as_dict_list_and_string(b3):
    n80 = belay.load(b3, set={"horizon.intervals": 80}).check()
    assert n80 == belay.load(b3, set=["horizon.intervals=80"]).check()
    assert n80 == belay.load(b3, set="horizon.intervals=80").check()
    assert n80["variables"] == 81 * 3 + 80 + 1  # nodes x states, intervals x controls, T
    d = belay.Problem.from_dict(belay.load(b3).config, set={"horizon.T_bounds": [0.5, 20.0]})
    assert d.config["horizon"]["T_bounds"] == [0.5, 20.0]
    # numpy values in a dict, and a set value of None (back to the default: 1 substep).
    cfg = belay.load(b3).config
    cfg["guess"]["states"]["from"] = np.array([0.0, 10.0, 0.0])
    cfg["horizon"]["intervals"] = np.int64(30)
    n = belay.Problem.from_dict(cfg, set={"integrator.options.substeps": None})
    assert n.config["guess"]["states"]["from"] == [0.0, 10.0, 0.0]
    assert n.check()["variables"] == 31 * 3 + 30 + 1


def test_from_dict_with_a_base_overlay(b3):
    p = belay.Problem.from_dict({"base": b3.name, "horizon": {"intervals": 20}},
                                directory=b3.parent)
    assert p.config["horizon"]["intervals"] == 20
    assert p.config["model"]["plugin"] == "brachistochrone"
    assert p.check()["variables"] == 21 * 3 + 20 + 1


def test_solver_and_options(b3):
    p = belay.load(b3)
    r = p.solve(options={"max_iter": 2, "print_level": 0})
    assert not r.success and r.stats["iterations"] <= 2
    assert r.config["solver"]["options"]["max_iter"] == 2
    assert r.config["solver"]["options"]["tol"] == 1e-8  # merged over the config's
    with pytest.raises(belay.ConfigError) as e:
        p.solve(options={"max_itr": 2})
    assert e.value.key == "solver.options.max_itr"
    with pytest.raises(belay.ConfigError) as e:
        p.solve(solver="ipot")
    assert e.value.key == "solver.plugin" and "ipopt" in str(e.value)


def test_warm_start_from_a_result_and_a_file(b3, tmp_path):
    p = belay.load(b3)
    cold = p.solve()
    warm = p.solve(warm_start=cold)
    assert warm.success and warm.stats["iterations"] < cold.stats["iterations"]
    assert warm.parameters["T"] == pytest.approx(cold.parameters["T"], abs=1e-8)
    file = cold.save(tmp_path / "cold")
    warm2 = p.solve(warm_start=file, warm_duals=True)
    assert warm2.success and warm2.stats["iterations"] <= warm.stats["iterations"]
    assert warm2.document["warm_start"] == {"file": str(file), "duals": True}


def test_callback_sees_every_iteration_and_can_stop(b3):
    seen = []
    r = belay.load(b3).solve(callback=lambda it, f, pr, du: seen.append((it, f)) or len(seen) < 3)
    assert len(seen) == 3 and [s[0] for s in seen] == [0, 1, 2]
    assert not r.success and r.status != "interrupted"
    assert np.all(np.isfinite(r.decision_vector))

    def boom(*args):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        belay.load(b3).solve(callback=boom)

    # A solve from inside a solve's callback is refused (one solve at a time), not a deadlock.
    inner = belay.load(b3)
    with pytest.raises(RuntimeError, match="SolveStop: one already exists"):
        belay.load(b3).solve(callback=lambda *a: inner.solve())


def test_time_limit_keeps_the_last_iterate(b3):
    r = belay.load(b3).solve(time_limit=1e-9)
    assert r.status == "time_limit" and not r.success
    assert r.solver_status != "time_limit"
    assert r.decision_vector.size == r.nlp["variables"]
    with pytest.raises(belay.InvalidInput, match="time_limit"):
        belay.load(b3).solve(time_limit=math.inf)


def test_plugins_lists_kinds_and_schemas():
    listing = belay.plugins()
    by_name = {(p["kind"], p["name"]): p for p in listing["plugins"]}
    assert ("model", "brachistochrone") in by_name
    ipopt = by_name[("nlp_solver", "ipopt")]
    tol = [o for o in ipopt["options"] if o["name"] == "tol"]
    assert tol and tol[0]["doc"] and tol[0]["expected"]
    assert listing["search_path"]


def test_plugins_reports_refused_libraries(tmp_path):
    # A shared library that is not a plugin, in a directory searched first: listed with why.
    import os
    import shutil

    run_lib = os.path.join(os.environ["BELAY_BUILD_DIR"], "core", "run", "libbelay_run.so")
    shutil.copy(os.path.realpath(run_lib), tmp_path / "libnot_a_plugin.so")
    listing = belay.plugins(plugin_dirs=[tmp_path])
    assert listing["search_path"][0] == str(tmp_path)
    refused = [p for p in listing["problems"] if p["path"].endswith("libnot_a_plugin.so")]
    assert refused and "not a belay plugin" in refused[0]["reason"], listing["problems"]
    # The usable plugins are still there.
    assert any(p["name"] == "ipopt" for p in listing["plugins"])


def test_threads_and_jit_give_the_same_solve(b3, tmp_path, monkeypatch):
    # belay solve's --threads and --jit: the same iterates to the last bit.
    monkeypatch.setenv("BELAY_JIT_CACHE", str(tmp_path / "jit"))
    plain = belay.load(b3).solve()
    p = belay.load(b3)
    fast = p.solve(threads=2, jit=True)
    assert fast.success
    assert fast.stats["iterations"] == plain.stats["iterations"]
    assert fast.objective == plain.objective
    assert np.array_equal(fast.decision_vector, plain.decision_vector)
    assert any((tmp_path / "jit").iterdir())  # the compiled objects
    # A second solve of the same Problem reuses its native code (and may go back to 1 thread).
    again = p.solve(threads=1, jit=True)
    assert again.objective == plain.objective
    with pytest.raises(ValueError, match="threads must be 1 .. 64, not 0"):
        p.solve(threads=0)
