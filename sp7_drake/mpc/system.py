"""The MPC cueing as a Drake LeafSystem: a thin wrapper of MpcController (controller.py), and
MakeMpcMca, the Diagram with the classical MCA's ports (the MPC, then the same motion envelope
the classical MCA ends with)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Diagram, DiagramBuilder, LeafSystem

from sp7_drake.mca.packing import pack
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.systems import MotionEnvelope
from sp7_drake.mpc.controller import MpcController
from sp7_drake.mpc.params import CUEING, MpcParams  # noqa: F401  (CUEING: re-exported)
from sp7_drake.perception.params import PerceptionParams

class MpcCueing(LeafSystem):
    """vehicle_motion (6) and the envelope's platform_reference (12, fed back) ->
    washout_pose (12: the MPC's pose and rates, before the envelope) and tilt (2).

    Discrete at the controller's period from offset_s; its state is the controller's state
    vector. preview (K, 6), if given: the vehicle motion sampled at the update times from
    offset_s on, whose next N samples the controller sees (held at the last one beyond
    the end)."""

    def __init__(self, controller: MpcController, offset_s: float = 0.0,
                 preview: np.ndarray | None = None):
        super().__init__()
        self.controller = controller
        self._offset = offset_s
        self._preview = None
        if preview is not None:
            preview = np.asarray(preview, dtype=float)
            tail = np.tile(preview[-1], (controller.n_samples, 1))
            self._preview = np.vstack([preview, tail])
        self._vehicle = self.DeclareVectorInputPort("vehicle_motion", 6)
        self._fed_back = self.DeclareVectorInputPort("platform_reference", 12)
        self._state = self.DeclareDiscreteState(BasicVector(controller.initial_state()))
        self.DeclarePeriodicDiscreteUpdateEvent(controller.dt, offset_s, self._update)
        ticket = {self.discrete_state_ticket(self._state)}
        self.DeclareVectorOutputPort("washout_pose", 12, self._pose, ticket)
        self.DeclareVectorOutputPort("tilt", 2, self._tilt, ticket)

    def _update(self, context, discrete_state):
        state = context.get_discrete_state(self._state).value()
        if self._fed_back.HasValue(context):
            state = self.controller.follow(state, self._fed_back.Eval(context))
        future = None
        if self._preview is not None:
            k = int(round((context.get_time() - self._offset) / self.controller.dt))
            k = min(max(k, 0), len(self._preview) - self.controller.n_samples)
            future = self._preview[k:k + self.controller.n_samples]
        discrete_state.set_value(self._state, self.controller.step(
            state, self._vehicle.Eval(context), future))

    def _pose(self, context, output):
        state = context.get_discrete_state(self._state).value()
        output.SetFromVector(self.controller.reference(state)[0])

    def _tilt(self, context, output):
        state = context.get_discrete_state(self._state).value()
        output.SetFromVector(self.controller.reference(state)[1])


def MakeMpcMca(mpc: MpcParams, mca: ClassicalMcaParams, perception: PerceptionParams,
               head_above_platform_m: float, offset_s: float = 0.0,
               preview: np.ndarray | None = None) -> Diagram:
    """The MPC cueing with the classical MCA's ports: input ``vehicle_motion`` (6), outputs
    ``platform_reference`` (12, after the motion envelope of mca.envelope inside mca's box)
    and ``tilt`` (2). preview: the vehicle motion's future for mpc-preview (MpcCueing)."""
    controller = MpcController(mpc, mca, perception, head_above_platform_m,
                               preview=preview is not None)
    packed = pack(mca)
    builder = DiagramBuilder()
    cueing = builder.AddNamedSystem("mpc_cueing", MpcCueing(controller, offset_s, preview))
    rest = packed.combiner_y0[0, 0:6]
    envelope = builder.AddNamedSystem("motion_envelope",
                                      MotionEnvelope(packed.envelope, rest, offset_s))
    builder.ExportInput(cueing.GetInputPort("vehicle_motion"), "vehicle_motion")
    builder.Connect(cueing.GetOutputPort("washout_pose"), envelope.GetInputPort("washout_pose"))
    reference = envelope.GetOutputPort("platform_reference")
    builder.Connect(reference, cueing.GetInputPort("platform_reference"))
    builder.ExportOutput(reference, "platform_reference")
    builder.ExportOutput(cueing.GetOutputPort("tilt"), "tilt")
    diagram = builder.Build()
    diagram.set_name("mpc_mca")
    return diagram
