"""The classical MCA's LeafSystems: thin Drake wrappers around the step functions.

Each system keeps its packed parameters (one set) as an abstract parameter of its Context,
so that a running MCA can be retuned (sp7_drake.mca.live), and calls one compiled step
function per sample; all state lives in the Context (one discrete state vector per system,
layout in channels.py, outputs first). Discrete at the MCA sample period, first update at
t = offset_s (default 0; the twin samples half a plant step after the plant's steps). Outputs are state output ports, so reading them costs no Python.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from sp7_drake.mca.channels import (
    ROTATIONAL_STATE, TILT_STATE, TRANSLATIONAL_STATE, RotationalArrays, ScalingArrays,
    TiltArrays, TranslationalArrays, rotational_update, scale_update, tilt_update,
    translational_update)
from sp7_drake.mca.envelope import EnvelopeArrays, envelope_reference, initial_envelope_state


def _require_single(arrays, name: str) -> None:
    count = next(v for v in arrays if isinstance(v, np.ndarray)).shape[0]
    if count != 1:
        raise ValueError(f"{name} takes the arrays of one parameter set, got {count}")


class _TunableSystem(LeafSystem):
    """A LeafSystem whose packed parameter arrays live in the Context (parameter 0)."""

    def _declare_arrays(self, arrays) -> None:
        _require_single(arrays, type(self).__name__)
        self._dt = arrays.dt if hasattr(arrays, "dt") else None
        self._arrays_index = self.DeclareAbstractParameter(AbstractValue.Make(arrays))

    def arrays(self, context):
        """The packed parameter arrays in context."""
        return context.get_abstract_parameter(self._arrays_index).get_value()

    def set_arrays(self, context, arrays) -> None:
        """Replace the parameter arrays in context (same kind, one set, same sample period);
        they act from the next sample on."""
        _require_single(arrays, type(self).__name__)
        if type(arrays) is not type(self.arrays(context)):
            raise TypeError(f"{type(self).__name__} takes {type(self.arrays(context)).__name__}")
        if self._dt is not None and arrays.dt != self._dt:
            raise ValueError(f"{type(self).__name__}: the sample period is fixed at build time "
                             f"({self._dt} s), got {arrays.dt} s")
        context.get_mutable_abstract_parameter(self._arrays_index).set_value(arrays)


def _warm_up(update, arrays, state_size: int, *inputs: int) -> None:
    """Call the compiled update once on scratch data, so that loading (or compiling) the
    kernel happens while the Diagram is built, not during the first simulated step."""
    update(arrays, np.zeros(state_size), *[np.zeros(n) for n in inputs])


class InputScaling(_TunableSystem):
    """vehicle_motion (6) -> scaled_motion (6): hard limits, then linear or knee scaling.

    Stateless; units of each element are kept (m/s^2 for 0:3, rad/s for 3:6).
    """

    def __init__(self, arrays: ScalingArrays):
        super().__init__()
        self._declare_arrays(arrays)
        self._input = self.DeclareVectorInputPort("vehicle_motion", 6)
        self.DeclareVectorOutputPort("scaled_motion", 6, self._calc)
        scale_update(arrays, np.zeros(6), np.zeros(6))

    def _calc(self, context, output):
        scale_update(self.arrays(context), self._input.Eval(context), output.get_mutable_value())


class _WashoutChannel(_TunableSystem):
    """scaled_motion (6), platform_reference (12) -> state: one washout channel, whose step
    function also reads the previous sample's platform reference."""

    def __init__(self, arrays, update, state_size: int, offset_s: float = 0.0):
        super().__init__()
        self._declare_arrays(arrays)
        self._step = update
        self._scaled = self.DeclareVectorInputPort("scaled_motion", 6)
        self._reference = self.DeclareVectorInputPort("platform_reference", 12)
        state = self.DeclareDiscreteState(state_size)
        self.DeclareStateOutputPort("state", state)
        self.DeclarePeriodicDiscreteUpdateEvent(arrays.dt, offset_s, self._update)
        _warm_up(update, arrays, state_size, 6, 12)

    def _update(self, context, discrete_state):
        self._step(self.arrays(context), discrete_state.get_mutable_value(),
                   self._scaled.Eval(context), self._reference.Eval(context))


class TranslationalChannel(_WashoutChannel):
    """scaled_motion (6), platform_reference (12) -> state (24).

    state[0:6] = [x, y, z] excursion from neutral in W [m] and its rate [m/s]; the rest is
    the linear channel (channels.py). The previous sample's platform orientation
    (platform_reference[3:6]) rotates the acceleration into W.
    """

    def __init__(self, arrays: TranslationalArrays, offset_s: float = 0.0):
        super().__init__(arrays, translational_update, TRANSLATIONAL_STATE, offset_s)


class RotationalChannel(_WashoutChannel):
    """scaled_motion (6), platform_reference (12) -> state (18).

    state[0:6] = this channel's roll, pitch, yaw [rad] and their rates [rad/s]. The previous
    sample's orientation (platform_reference[3:6]) feeds the Euler-rate transform.
    """

    def __init__(self, arrays: RotationalArrays, offset_s: float = 0.0):
        super().__init__(arrays, rotational_update, ROTATIONAL_STATE, offset_s)


class TiltCoordination(_TunableSystem):
    """scaled_motion (6) -> state (10): low-pass, tilt angles, perception-rate limiter.

    state[0:4] = tilt [roll, pitch] [rad] and their rates [rad/s]; |rate| and |acceleration|
    stay below the configured perception thresholds at every sample.
    """

    def __init__(self, arrays: TiltArrays, offset_s: float = 0.0):
        super().__init__()
        self._declare_arrays(arrays)
        self._scaled = self.DeclareVectorInputPort("scaled_motion", 6)
        state = self.DeclareDiscreteState(TILT_STATE)
        self.DeclareStateOutputPort("state", state)
        self.DeclarePeriodicDiscreteUpdateEvent(arrays.dt, offset_s, self._update)
        _warm_up(tilt_update, arrays, TILT_STATE, 6)

    def _update(self, context, discrete_state):
        tilt_update(self.arrays(context), discrete_state.get_mutable_value(),
                    self._scaled.Eval(context))


class MotionEnvelope(_TunableSystem):
    """washout_pose (12) -> platform_reference (12): the motion envelope (envelope.py).

    The output is computed from the input and the state (the previous output and target)
    without delay; each periodic update stores it. rest_pose (6): where the envelope
    starts, at rest (the MCA's neutral pose).
    """

    def __init__(self, arrays: EnvelopeArrays, rest_pose, offset_s: float = 0.0):
        super().__init__()
        self._declare_arrays(arrays)
        self._target = self.DeclareVectorInputPort("washout_pose", 12)
        self._state = self.DeclareDiscreteState(initial_envelope_state(rest_pose)[0])
        self._output = self.DeclareVectorOutputPort(
            "platform_reference", 12, self._calc,
            prerequisites_of_calc={self.xd_ticket(), self.all_input_ports_ticket()})
        self.DeclarePeriodicDiscreteUpdateEvent(arrays.dt, offset_s, self._update)
        envelope_reference(arrays, 0, initial_envelope_state(rest_pose)[0], np.zeros(12),
                           np.zeros(12))  # load the compiled kernel while building

    def _calc(self, context, output):
        envelope_reference(self.arrays(context), 0,
                           context.get_discrete_state(self._state).get_value(),
                           self._target.Eval(context), output.get_mutable_value())

    def _update(self, context, discrete_state):
        state = discrete_state.get_mutable_value()
        state[0:12] = self._output.Eval(context)
        state[12:18] = self._target.Eval(context)[0:6]
