"""The short modes of the scripts in analyses/ and benchmarks/: the arguments that make a run
take seconds (appended to a command line's own), and a piece of what each prints. Shared by
test_script_smoke.py (scripts README.md does not list) and test_readme_commands.py (those it
lists, run as written plus these arguments)."""

SHORT_ARGUMENTS = {
    "analyses/attack_cli.py": ["--attacks", "1"],
    "analyses/geometry_synthesis.py": ["--samples", "8", "--iterations", "2"],
    "analyses/identify_drives.py": ["--quick"],
    "analyses/mpc_cueing.py": ["--quick"],
    "analyses/stress_controller_twin.py": ["--runs", "1", "--seconds", "1"],
    "analyses/stress_twin.py": ["--inputs", "1", "--seconds", "1"],
    "analyses/twin_acceptance.py": ["--seconds", "1.5"],
    "analyses/vive_benchmark.py": ["--device", "tracker"],
    "analyses/vive_calibration.py": ["--device", "tracker", "--static-only"],
    "analyses/yaw_overshoot.py": ["--quick", "--twin-check", "45", "0"],
    "benchmarks/bench_autotune.py": ["--evaluations", "4", "--workers", "1"],
    "benchmarks/bench_batch.py": ["--sets", "4", "--seconds", "2"],
    "benchmarks/bench_flood.py": ["--bursts", "2000", "--flood-seconds", "1"],
    "benchmarks/bench_live.py": ["--seconds", "3", "--steps", "0.002"],
    "benchmarks/bench_mca.py": ["--seconds", "5", "--repeats", "1"],
    "benchmarks/bench_mpc.py": ["--seconds", "3"],
    "benchmarks/bench_plant.py": ["--seconds", "0.2", "--repeats", "1"],
    "benchmarks/bench_readers.py": ["--rows", "20000"],
    "benchmarks/bench_replay.py": ["--seconds", "2"],
    "benchmarks/bench_sweep.py": ["--cases", "2", "--seconds", "1"],
    "benchmarks/bench_twin.py": ["--repeats", "1", "--seconds", "0.5"],
    "benchmarks/bench_workspace.py": ["--repeat", "1"],
}
"""Scripts not named here run in seconds as they are."""

PRINTS = {
    "analyses/stress_twin.py": "worst true pose",
    "analyses/vive_benchmark.py": "targets met:",
    "analyses/vive_calibration.py": "tracker:",
    "benchmarks/bench_autotune.py": "evaluations",
    "benchmarks/bench_batch.py": "sets",
    "benchmarks/bench_flood.py": "CONNECT answered",
    "benchmarks/bench_kinematics.py": "FK, warm start",
    "benchmarks/bench_live.py": "late steps",
    "benchmarks/bench_mca.py": "real time",
    "benchmarks/bench_plant.py": "x",
    "benchmarks/bench_readers.py": "rows/s",
    "benchmarks/bench_sweep.py": "runs/min",
    "benchmarks/bench_twin.py": "twin/replay",
    "benchmarks/bench_workspace.py": "certificate",
}
"""A piece of what a script prints when it ran (where one is known)."""
