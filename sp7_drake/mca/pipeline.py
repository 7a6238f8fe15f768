"""The MCA-only pipeline as one Diagram: vehicle-motion samples -> the cueing (classical MCA
or MPC, sp7_drake.mpc) -> loggers.

Builds, never simulates (sp7_drake.mca.simulate runs it).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource, VectorLogSink
from pydrake.trajectories import PiecewisePolynomial

from sp7_drake.mca.builder import MakeClassicalMca
from sp7_drake.mca.params import ClassicalMcaParams


@dataclasses.dataclass
class McaPipeline:
    """The built Diagram and its loggers (both sampled at the MCA rate)."""

    diagram: Diagram
    reference_log: VectorLogSink
    tilt_log: VectorLogSink
    mpc: object = None   # the MpcController of an MPC cueing (its statistics), else None


@dataclasses.dataclass(frozen=True)
class Cueing:
    """Which cueing runs: kind one of sp7_drake.mpc.system.CUEING; for the MPC its parameters,
    the judge's models it predicts with and the head's height above the platform [m]."""

    kind: str = "classical"
    mpc: object = None
    perception: object = None
    head_above_platform_m: float = 0.0


def make_cueing(params: ClassicalMcaParams, cueing: Cueing | None, vehicle_motion=None,
                offset_s: float = 0.0):
    """The cueing Diagram with the classical MCA's ports, first update at offset_s [s]
    (vehicle_motion: the input samples, for mpc-preview)."""
    if cueing is None or cueing.kind == "classical":
        return MakeClassicalMca(params, offset_s)
    from sp7_drake.mpc.system import MakeMpcMca

    preview = vehicle_motion if cueing.kind == "mpc-preview" else None
    return MakeMpcMca(cueing.mpc, params, cueing.perception, cueing.head_above_platform_m,
                      offset_s, preview)


def mpc_of(cueing_diagram):
    """The MpcController inside a cueing Diagram of make_cueing, or None (classical)."""
    if cueing_diagram.HasSubsystemNamed("mpc_cueing"):
        return cueing_diagram.GetSubsystemByName("mpc_cueing").controller
    return None


def motion_source(values: np.ndarray, dt: float) -> TrajectorySource:
    """A zero-order hold of the samples (K, 6), centred on t_k = k dt, so that an update at
    t_k reads exactly sample k."""
    k_count = values.shape[0]
    breaks = (np.arange(k_count + 1) - 0.5) * dt
    return TrajectorySource(PiecewisePolynomial.ZeroOrderHold(
        breaks, np.vstack([values, values[-1:]]).T))


def MakeMcaPipeline(params: ClassicalMcaParams, vehicle_motion: np.ndarray,
                    meshcat=None, cueing: Cueing | None = None) -> McaPipeline:
    """Source of vehicle_motion (K, 6) at params' rate -> the cueing (default the classical
    MCA) -> reference and tilt loggers; with meshcat (the caller's), the reference is drawn
    there as the platform's ghost."""
    dt = 1.0 / params.sample_rate_hz
    builder = DiagramBuilder()
    source = builder.AddNamedSystem("vehicle_motion", motion_source(vehicle_motion, dt))
    mca = builder.AddNamedSystem("mca", make_cueing(params, cueing, vehicle_motion))
    builder.Connect(source.get_output_port(), mca.GetInputPort("vehicle_motion"))
    reference_log = LogVectorOutput(mca.GetOutputPort("platform_reference"), builder, dt)
    reference_log.set_name("log_platform_reference")
    tilt_log = LogVectorOutput(mca.GetOutputPort("tilt"), builder, dt)
    tilt_log.set_name("log_tilt")
    if meshcat is not None:
        from sp7_drake.mechanism.geometry import Sp7Geometry
        from sp7_drake.twin.ghost import ReferenceGhost

        ghost = builder.AddNamedSystem("reference_ghost",
                                       ReferenceGhost(meshcat, Sp7Geometry(), offset=(0, 0, 0)))
        builder.Connect(mca.GetOutputPort("platform_reference"),
                        ghost.GetInputPort("platform_reference"))
    diagram = builder.Build()
    diagram.set_name("sp7_mca")
    return McaPipeline(diagram, reference_log, tilt_log, mpc_of(mca))
