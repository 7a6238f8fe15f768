"""Smoke runs of benchmarks/ scripts in their short modes: they run and print their figures."""

import importlib.util
import pathlib
import sys

REPO = pathlib.Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, REPO / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def test_bench_replay_short_run_reports_its_figures(capsys):
    figures = load("bench_replay").main(["--seconds", "2"])
    assert 150 < figures["frames"] < 200  # 80 Hz frames over the first 2 s
    assert figures["replay_s"] > 0 and figures["at_rest_s"] > 0
    assert figures["replay_over_rest"] > 0
    out = capsys.readouterr().out
    assert "replay / at rest" in out and "seat-axis model" in out


def test_bench_mpc_short_run_reports_both_solvers(capsys):
    figures = load("bench_mpc").main(["--seconds", "3"])
    # a busy machine may run a solve past its wall-clock cap; nothing else may fall back
    assert figures["mpc"]["fallbacks"] <= figures["mpc"]["time_limit_exits"]
    assert figures["mpc"]["realtime"] > 0
    assert figures["daqp_ms"] > 0 and figures["osqp_ms"] > 0
    out = capsys.readouterr().out
    assert "OSQP / DAQP" in out and "mpc-preview: step median" in out


def test_the_cpp_replica_keeps_the_diagrams_shape_without_its_python():
    """The reference of bench_mca: same ports, port sizes, connections and discrete-state size
    as the MCA Diagram, no LeafSystem written in Python, and it runs."""
    import numpy as np
    from pydrake.systems.analysis import Simulator

    from sp7_drake.benchmarking import cpp_replica, python_leaves
    from sp7_drake.mca.params import ClassicalMcaParams
    from sp7_drake.mca.pipeline import MakeMcaPipeline

    params = ClassicalMcaParams()
    mca = next(s for s in MakeMcaPipeline(params, np.zeros((4, 6))).diagram.GetSystems()
               if s.get_name() == "mca")
    replica = cpp_replica(mca, 1.0 / params.sample_rate_hz)

    def sizes(system):
        context = system.CreateDefaultContext()
        return ([system.get_input_port(i).size() for i in range(system.num_input_ports())],
                [system.get_output_port(i).size() for i in range(system.num_output_ports())],
                sorted(context.get_discrete_state(i).size()
                       for i in range(context.num_discrete_state_groups())))

    assert sizes(replica) == sizes(mca)
    assert len(python_leaves(mca)) == 5 and python_leaves(replica) == []
    assert len(replica.connection_map()) >= len(mca.connection_map())  # + muxes inside leaves
    context = replica.CreateDefaultContext()
    replica.get_input_port(0).FixValue(context, np.ones(6))
    simulator = Simulator(replica, context)
    simulator.AdvanceTo(1.0)
    assert all(np.all(np.isfinite(context.get_discrete_state(i).value()))
               for i in range(context.num_discrete_state_groups()))
