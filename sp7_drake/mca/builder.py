"""MakeClassicalMca: the classical MCA as one Drake Diagram (builds, never simulates)."""

from __future__ import annotations

import numpy as np

from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import AffineSystem, MatrixGain, Multiplexer

from sp7_drake.mca.channels import ROTATIONAL_STATE, TILT_STATE, TRANSLATIONAL_STATE
from sp7_drake.mca.packing import pack
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.systems import (
    InputScaling, MotionEnvelope, RotationalChannel, TiltCoordination, TranslationalChannel)


def MakeClassicalMca(params: ClassicalMcaParams | None = None, offset_s: float = 0.0) -> Diagram:
    """The classical washout MCA, discrete at params.sample_rate_hz, first update at
    offset_s [s].

    Input port ``vehicle_motion`` (6): linear acceleration [m/s^2] (gravity not included)
    and angular velocity [rad/s] of the vehicle in its body frame (x forward, y left, z up).
    Output ports ``platform_reference`` (12): x, y, z [m] of the platform in W, roll, pitch,
    yaw [rad] (Drake RollPitchYaw), then their rates [m/s, rad/s]; ``tilt`` (2): the
    tilt-coordination roll and pitch [rad].
    The output at time t_k holds the response to the inputs up to t_(k-1): the washout
    channels' states, combined and passed through the motion envelope (the platform's speed
    and acceleration limits, params.envelope).
    """
    params = params if params is not None else ClassicalMcaParams()
    packed = pack(params)
    builder = DiagramBuilder()
    scaling = builder.AddNamedSystem("input_scaling", InputScaling(packed.scaling))
    translational = builder.AddNamedSystem("translational_channel",
                                           TranslationalChannel(packed.translational, offset_s))
    rotational = builder.AddNamedSystem("rotational_channel",
                                        RotationalChannel(packed.rotational, offset_s))
    tilt = builder.AddNamedSystem("tilt_coordination", TiltCoordination(packed.tilt, offset_s))
    mux = builder.AddNamedSystem(
        "combiner_inputs", Multiplexer([TRANSLATIONAL_STATE, ROTATIONAL_STATE, TILT_STATE]))
    combiner = builder.AddNamedSystem(
        "combiner", AffineSystem(D=packed.combiner_d, y0=packed.combiner_y0[0]))
    envelope = builder.AddNamedSystem(
        "motion_envelope", MotionEnvelope(packed.envelope, packed.combiner_y0[0, 0:6], offset_s))
    tilt_out = builder.AddNamedSystem("tilt_output", MatrixGain(np.eye(2, TILT_STATE)))

    builder.ExportInput(scaling.GetInputPort("vehicle_motion"), "vehicle_motion")
    for channel in (translational, rotational, tilt):
        builder.Connect(scaling.GetOutputPort("scaled_motion"),
                        channel.GetInputPort("scaled_motion"))
    for i, channel in enumerate((translational, rotational, tilt)):
        builder.Connect(channel.GetOutputPort("state"), mux.get_input_port(i))
    builder.Connect(mux.get_output_port(0), combiner.get_input_port())
    builder.Connect(combiner.get_output_port(), envelope.GetInputPort("washout_pose"))
    reference = envelope.GetOutputPort("platform_reference")
    for channel in (translational, rotational):
        builder.Connect(reference, channel.GetInputPort("platform_reference"))
    builder.Connect(tilt.GetOutputPort("state"), tilt_out.get_input_port())
    builder.ExportOutput(reference, "platform_reference")
    builder.ExportOutput(tilt_out.get_output_port(), "tilt")
    diagram = builder.Build()
    diagram.set_name("classical_mca")
    return diagram
