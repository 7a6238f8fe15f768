"""Peak use of each workspace axis [%] for every built-in scenario and the lab's X-Plane
recording, for a parameter file (default: the shipped defaults). The check behind the
defaults of params/classical_mca.yaml.

Run: .venv/bin/python analyses/scenario_workspace_use.py [--params FILE] [--out DIR]
Writes DIR/scenario_workspace_use.csv and .png (default DIR: outputs/analyses) and prints
the table; 100 % means the platform reached the box boundary on that axis (it never
leaves the box).
"""

from __future__ import annotations

import argparse
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sp7_drake.mca.batch import run_batch  # noqa: E402
from sp7_drake.mca.loading import load_mca_params  # noqa: E402
from sp7_drake.mca.params import ClassicalMcaParams  # noqa: E402
from sp7_drake.mca.summary import POSE_AXES, tilt_rates, workspace_use  # noqa: E402
from sp7_drake.motion.readers import read_motion  # noqa: E402
from sp7_drake.motion.scenarios import list_scenarios, make_scenario  # noqa: E402
from sp7_drake.motion.signal import resample  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
XPLANE = REPO / "examples" / "xplane_flight.csv"
COLUMNS = POSE_AXES + ("tilt_rate_deg_s", "tilt_acc_deg_s2")


def use_table(params: ClassicalMcaParams) -> dict[str, np.ndarray]:
    """{input name: peak use per pose axis [%] followed by peak tilt rate and acceleration}."""
    fs = params.sample_rate_hz
    inputs = {info.name: make_scenario(info.name, fs).values for info in list_scenarios()}
    inputs["xplane_test3"] = resample(read_motion(XPLANE, "xplane-sp7"), fs).values
    table = {}
    for name, u in inputs.items():
        out = run_batch(params, u)
        use = workspace_use(params, out.platform_reference[0, :, 0:6]).max(axis=0)
        rate, acc = tilt_rates(out.tilt[0], params.dt)
        table[name] = np.concatenate([use, [math.degrees(np.abs(rate).max()),
                                            math.degrees(np.abs(acc).max())]])
    return table


def figure(table: dict[str, np.ndarray]) -> plt.Figure:
    names = list(table)
    use = np.array([table[n][:6] for n in names])
    fig, ax = plt.subplots(figsize=(8, 0.5 * len(names) + 1.5))
    image = ax.imshow(use, cmap="RdYlGn_r", vmin=0, vmax=100, aspect="auto")
    for i in range(use.shape[0]):
        for j in range(use.shape[1]):
            ax.text(j, i, f"{use[i, j]:.0f}", ha="center", va="center", fontsize=9)
    ax.set_xticks(range(6), POSE_AXES)
    ax.set_yticks(range(len(names)), names)
    fig.colorbar(image, label="peak use of the room [%]")
    ax.set_title("Peak workspace use per input (100 % = at the prescribed box)")
    fig.tight_layout()
    return fig


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("outputs/analyses"))
    args = parser.parse_args(argv)
    params = load_mca_params(args.params) if args.params else ClassicalMcaParams()
    table = use_table(params)
    args.out.mkdir(parents=True, exist_ok=True)
    rows = [[name, *(f"{v:.2f}" for v in values)] for name, values in table.items()]
    with open(args.out / "scenario_workspace_use.csv", "w") as f:
        f.write("input," + ",".join(COLUMNS) + "\n")
        f.writelines(",".join(r) + "\n" for r in rows)
    fig = figure(table)
    fig.savefig(args.out / "scenario_workspace_use.png", dpi=110)
    plt.close(fig)
    print(f"{'input':14s}" + "".join(f"{c:>9s}" for c in POSE_AXES) + "  tilt deg/s, deg/s^2")
    for name, values in table.items():
        print(f"{name:14s}" + "".join(f"{v:9.0f}" for v in values[:6])
              + f"  {values[6]:.2f}, {values[7]:.3f}")
    print(f"wrote {args.out}/scenario_workspace_use.csv, .png")


if __name__ == "__main__":
    main()
