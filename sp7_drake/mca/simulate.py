"""Run the MCA Diagram on a sampled vehicle motion: the library entry behind `sp7 mca`."""

from __future__ import annotations

import dataclasses
import time

import numpy as np
from pydrake.systems.analysis import Simulator

from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.pipeline import MakeMcaPipeline


@dataclasses.dataclass(frozen=True)
class McaRun:
    """One MCA run. Row k of every array belongs to input sample k at time t[k]."""

    t: np.ndarray                   # (K,) s
    vehicle_motion: np.ndarray      # (K, 6) the input, SI, vehicle frame
    platform_reference: np.ndarray  # (K, 12) x y z [m], roll pitch yaw [rad], their rates
    tilt: np.ndarray                # (K, 2) tilt roll, pitch [rad]
    sample_rate_hz: float           # MCA rate [Hz]
    build_time_s: float             # building the Diagram and Simulator [s]
    wall_time_s: float              # Simulator.AdvanceTo [s]
    cueing: str = "classical"       # which cueing ran (sp7_drake.mpc.system.CUEING)
    mpc: dict | None = None         # the MPC's solver statistics (MpcStatistics.summary)

    @property
    def duration_s(self) -> float:
        """Simulated time: K sample periods [s]."""
        return len(self.t) / self.sample_rate_hz

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second of the simulation loop."""
        return self.duration_s / self.wall_time_s if self.wall_time_s > 0 else float("inf")


def simulate_mca(params: ClassicalMcaParams, vehicle_motion: np.ndarray,
                 t0: float = 0.0, meshcat=None, realtime_rate: float = 0.0,
                 on_sample=None, cueing=None) -> McaRun:
    """Run the MCA Diagram from rest on vehicle_motion (K, 6) sampled at params' rate.

    The input is held constant over each sample period (a zero-order hold centred on the
    sample times, so that the MCA's update at t_k reads exactly sample k). meshcat: draw the
    reference there; realtime_rate > 0 paces the run (1.0: wall-clock time); on_sample(diagram,
    context), if given, is called half a sample before every update (live tuning); cueing
    (sp7_drake.mca.pipeline.Cueing): the MPC instead of the classical MCA.
    """
    u = np.asarray(vehicle_motion, dtype=float)
    if u.ndim != 2 or u.shape[1] != 6 or u.shape[0] < 1:
        raise ValueError(f"vehicle_motion must be (K >= 1, 6), got {u.shape}")
    if not np.all(np.isfinite(u)):
        raise ValueError("vehicle_motion has NaN or infinite values")
    start = time.perf_counter()
    dt = 1.0 / params.sample_rate_hz
    k_count = u.shape[0]
    pipeline = MakeMcaPipeline(params, u, meshcat, cueing)
    reference_log, tilt_log = pipeline.reference_log, pipeline.tilt_log
    simulator = Simulator(pipeline.diagram)
    simulator.set_target_realtime_rate(realtime_rate)
    simulator.Initialize()
    built = time.perf_counter()
    if on_sample is not None:
        for k in range(1, k_count + 1):
            simulator.AdvanceTo((k - 0.5) * dt)
            on_sample(pipeline.diagram, simulator.get_mutable_context())
    # The log taken at t_(k+1) holds the state after the update at t_k, i.e. the answer to
    # input sample k; stop a quarter sample after t_K so that t_K is logged.
    simulator.AdvanceTo((k_count + 0.25) * dt)
    done = time.perf_counter()
    context = simulator.get_context()
    reference = reference_log.FindLog(context).data().T[1:k_count + 1]
    tilt = tilt_log.FindLog(context).data().T[1:k_count + 1]
    if reference.shape[0] != k_count:
        raise RuntimeError(f"logged {reference.shape[0]} samples, expected {k_count}")
    if not (np.all(np.isfinite(reference)) and np.all(np.isfinite(tilt))):
        raise RuntimeError("the MCA produced non-finite values (a bug: validated parameters "
                           "and finite inputs must give finite outputs)")
    return McaRun(t=t0 + np.arange(k_count) * dt, vehicle_motion=u,
                  platform_reference=reference, tilt=tilt,
                  sample_rate_hz=params.sample_rate_hz,
                  build_time_s=built - start, wall_time_s=done - built,
                  cueing="classical" if cueing is None else cueing.kind,
                  mpc=None if pipeline.mpc is None else pipeline.mpc.statistics.summary())
