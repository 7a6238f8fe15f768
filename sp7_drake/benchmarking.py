"""Same-run references for the benchmarks: a Diagram's shape rebuilt from Drake's C++ systems,
so that a figure travels between machines as a ratio (our Diagram against its C++ twin, timed
in the same run on the same machine).

``cpp_replica(diagram, period)`` keeps every subsystem's ports (sizes), connections, nesting
and discrete-state size, and replaces each leaf by C++ systems only: a Multiplexer of its
inputs, a discrete LinearSystem of its state size updated every ``period`` seconds (a
MatrixGain when it has no state), and a Demultiplexer to its outputs. The replica does no useful work; its time is what the
framework costs for that shape, so ``ours / replica`` is the share our LeafSystems' Python adds.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import (Diagram, DiagramBuilder, InputPortIndex, LeafSystem,
                                       OutputPortIndex)
from pydrake.systems.primitives import Demultiplexer, LinearSystem, MatrixGain, Multiplexer

def _state_size(system) -> int:
    context = system.CreateDefaultContext()
    return sum(context.get_discrete_state(i).size()
               for i in range(context.num_discrete_state_groups()))


def _leaf_replica(builder: DiagramBuilder, leaf, period: float, name: str):
    """C++ systems with leaf's ports; (input ports, output ports) of the replica, in order."""
    inputs = [leaf.get_input_port(i).size() for i in range(leaf.num_input_ports())]
    outputs = [leaf.get_output_port(i).size() for i in range(leaf.num_output_ports())]
    n_in, n_out, states = sum(inputs), sum(outputs), _state_size(leaf)
    if states:
        core = LinearSystem(0.5 * np.eye(states), np.full((states, max(n_in, 1)), 1e-3),
                            np.full((max(n_out, 1), states), 1e-3),
                            np.zeros((max(n_out, 1), max(n_in, 1))), period)
    else:
        core = MatrixGain(np.full((max(n_out, 1), max(n_in, 1)), 1e-3))
    core = builder.AddNamedSystem(f"{name}_core", core)
    in_ports, out_ports = [], []
    if len(inputs) == 1:
        in_ports = [core.get_input_port()]
    elif inputs:
        mux = builder.AddNamedSystem(f"{name}_in", Multiplexer(inputs))
        builder.Connect(mux.get_output_port(), core.get_input_port())
        in_ports = [mux.get_input_port(i) for i in range(len(inputs))]
    if len(outputs) == 1:
        out_ports = [core.get_output_port()]
    elif outputs:
        demux = builder.AddNamedSystem(f"{name}_out", Demultiplexer(outputs))
        builder.Connect(core.get_output_port(), demux.get_input_port())
        out_ports = [demux.get_output_port(i) for i in range(len(outputs))]
    return in_ports, out_ports


def cpp_replica(diagram: Diagram, period: float) -> Diagram:
    """The C++ twin of diagram (see the module docstring): same ports, connections, nesting
    and discrete-state sizes, every leaf replaced by Drake C++ systems."""
    builder = DiagramBuilder()
    ports = {}
    for system in diagram.GetSystems():
        name = system.get_name()
        if isinstance(system, Diagram):
            inner = builder.AddNamedSystem(name, cpp_replica(system, period))
            ports[name] = ([inner.get_input_port(i) for i in range(inner.num_input_ports())],
                           [inner.get_output_port(i) for i in range(inner.num_output_ports())])
        else:
            ports[name] = _leaf_replica(builder, system, period, name)
    for (to_system, to_index), (from_system, from_index) in diagram.connection_map().items():
        builder.Connect(ports[from_system.get_name()][1][int(from_index)],
                        ports[to_system.get_name()][0][int(to_index)])
    for i in range(diagram.num_input_ports()):
        exported = None
        for system, index in diagram.GetInputPortLocators(InputPortIndex(i)):
            port = ports[system.get_name()][0][int(index)]
            if exported is None:
                exported = builder.ExportInput(port, diagram.get_input_port(i).get_name())
            else:
                builder.ConnectInput(exported, port)
    for i in range(diagram.num_output_ports()):
        system, index = diagram.get_output_port_locator(OutputPortIndex(i))
        builder.ExportOutput(ports[system.get_name()][1][int(index)],
                             diagram.get_output_port(i).get_name())
    replica = builder.Build()
    replica.set_name(f"{diagram.get_name()}_cpp_replica")
    return replica


def python_leaves(diagram: Diagram) -> list[str]:
    """Names of the diagram's LeafSystems written in Python (at any depth)."""
    names = []
    for system in diagram.GetSystems():
        if isinstance(system, Diagram):
            names += python_leaves(system)
        elif isinstance(system, LeafSystem) and \
                not type(system).__module__.startswith("pydrake"):
            names.append(system.get_name())
    return names
