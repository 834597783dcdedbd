"""Benchmarks: prints medians and ratios measured in one run (not a test).

Run with ``make bench``. Figures:
- tracer: us per step of ``trace_circle`` (1000 steps, output arrays, SVD and checks
  included) against a plain loop of ``computeFrameJacobian`` + ``numpy.linalg.solve``;
- ms per 1000-step trace and per 1000-sample torque profile;
- CLI wall time: ``pandapen --help`` against ``python -c "import numpy"``, and a whole
  ``pandapen trace`` with its plots against importing pinocchio and matplotlib.pyplot.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pinocchio as pin

import pandapen as pp

REPEATS = 15


def median_s(function: Callable[[], object], repeats: int = REPEATS) -> float:
    function()  # warm up
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def baseline_loop(model: pp.PenModel, steps: int) -> Callable[[], None]:
    reduced, frame = model.reduced, model.pen_frame_id
    data = reduced.createData()
    q0 = model.free(model.seed_start())
    rhs = np.full(6, 1e-4)

    def run() -> None:
        q = q0.copy()
        for _ in range(steps):
            jacobian = pin.computeFrameJacobian(reduced, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
            q = q + np.linalg.solve(jacobian, rhs)

    return run


def wall_s(command: list[str], repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    model = pp.load_model()
    spec = pp.CircleSpec(radius_m=0.1, period_s=5.0, steps=1000)
    trace = pp.trace_circle(model, spec)

    tracer = median_s(lambda: pp.trace_circle(model, spec))
    baseline = median_s(baseline_loop(model, spec.steps))
    torques = median_s(lambda: pp.torque_profile(model, trace))
    print(f"tracer step      {tracer / spec.steps * 1e6:7.2f} us  (trace_circle, 1000 steps)")
    print(f"baseline step    {baseline / spec.steps * 1e6:7.2f} us  (computeFrameJacobian + solve)")
    print(f"  ratio tracer / baseline      {tracer / baseline:5.2f}")
    print(f"trace, 1000 steps              {tracer * 1e3:7.2f} ms")
    print(f"torque profile, 1000 samples   {torques * 1e3:7.2f} ms")

    bindir = Path(sys.executable).parent
    cli = str(bindir / "pandapen")
    with tempfile.TemporaryDirectory() as out:
        help_s = wall_s([cli, "--help"])
        numpy_s = wall_s([sys.executable, "-c", "import numpy"])
        trace_s = wall_s([cli, "trace", "--out", out])
        imports_s = wall_s([sys.executable, "-c", "import pinocchio, matplotlib.pyplot"])
    print(f"pandapen --help                {help_s * 1e3:7.1f} ms")
    print(f"python -c 'import numpy'       {numpy_s * 1e3:7.1f} ms")
    print(f"  ratio                        {help_s / numpy_s:5.2f}")
    print(f"pandapen trace (with plots)    {trace_s * 1e3:7.1f} ms")
    print(f"import pinocchio, pyplot       {imports_s * 1e3:7.1f} ms")
    print(f"  ratio                        {trace_s / imports_s:5.2f}")
    with tempfile.TemporaryDirectory() as out:
        plain = str(Path(__file__).parent / "plain_seed.py")
        script_s = wall_s([sys.executable, plain, out])
    print(f"plain script of both seed jobs {script_s * 1e3:7.1f} ms  (benchmarks/plain_seed.py)")
    print(f"  ratio pandapen trace / script {trace_s / script_s:5.2f}")
    plan_drawing_benchmark()


def plan_drawing_benchmark(repeats: int = 3) -> None:
    """Planning the text "pandapen" (futural, 40 mm high): samples, seconds, samples/s."""
    times, plan = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        drawing = pp.text_drawing("pandapen", height_m=0.04)
        plan = pp.plan_drawing(drawing)
        plan.feasibility  # noqa: B018 (the checks are part of planning)
        times.append(time.perf_counter() - start)
    assert plan is not None
    seconds = statistics.median(times)
    samples = plan.path.samples
    print(
        f"plan 'pandapen' 40 mm          {seconds:7.2f} s  ({samples} samples, "
        f"{samples / seconds:.0f} samples/s, median of {repeats})"
    )
    print(
        f"  drawing takes                {plan.path.duration_s:7.2f} s  "
        f"(planning / drawing {seconds / plan.path.duration_s:.3f})"
    )
    optimal_benchmark()


def optimal_benchmark(repeats: int = 3) -> None:
    """The text "pandapen" at 1 kHz: constant pen speed against the time-optimal law."""
    drawing = pp.text_drawing("pandapen", height_m=0.04)
    constant = pp.drawing_path(pp.Board(), drawing, pp.StrokeTiming(rate_hz=1000.0))
    times, plan = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        plan = pp.plan_drawing(drawing, timing=pp.StrokeTiming(law="optimal", rate_hz=1000.0))
        plan.feasibility  # noqa: B018
        times.append(time.perf_counter() - start)
    assert plan is not None
    assert plan.optimal is not None
    assert plan.timing is not None
    optimal, total = plan.optimal, plan.path.duration_s
    print(f"'pandapen' at constant 0.05 m/s {constant.duration_s:7.2f} s")
    print(
        f"'pandapen' time-optimal, k={plan.timing.speed_factor:g} {total:7.2f} s  "
        f"(ratio {total / constant.duration_s:.2f}; feasible {plan.feasibility.feasible})"
    )
    excess = optimal.stroke_duration_s / optimal.toppra_duration_s - 1.0
    print(
        f"  strokes {optimal.stroke_duration_s:.2f} s against TOPP-RA's own "
        f"{optimal.toppra_duration_s:.2f} s ({excess:+.1%}); pen-up moves "
        f"{optimal.travel_duration_s:.2f} s"
    )
    print(
        f"  planning at 1 kHz            {statistics.median(times):7.2f} s  (median of {repeats})"
    )


if __name__ == "__main__":
    main()
