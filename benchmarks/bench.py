"""Benchmarks: prints medians and ratios measured in one run (not a test).

Run with ``make bench``. Figures:
- tracer: us per step of ``trace_circle`` (21000 steps minus 1000, the cost of a step
  with its output arrays, corrections and checks) against a plain loop of
  ``computeFrameJacobian`` + ``numpy.linalg.solve``, measured the same way, interleaved;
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


def baseline_loop(model: pp.PenModel, steps: int) -> None:
    """The plain resolved-rate loop: a Jacobian and a numpy solve per step."""
    reduced, frame = model.reduced, model.pen_frame_id
    data = reduced.createData()
    q = model.free(model.seed_start())
    rhs = np.full(6, 1e-4)
    for _ in range(steps):
        jacobian = pin.computeFrameJacobian(reduced, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
        q = q + np.linalg.solve(jacobian, rhs)


def step_costs_s(model: pp.PenModel, repeats: int = 21) -> tuple[float, float]:
    """Seconds per step of ``trace_circle`` and of the plain loop: (T(21000) - T(1000)) / 20000.

    The two are run alternately so that both see the same machine load; medians.
    """
    runs: dict[tuple[str, int], list[float]] = {}
    specs = {n: pp.CircleSpec(radius_m=0.1, period_s=5.0, steps=n) for n in (1000, 21000)}
    jobs: dict[str, Callable[[int], object]] = {
        "tracer": lambda n: pp.trace_circle(model, specs[n]),
        "baseline": lambda n: baseline_loop(model, n),
    }
    for _ in range(repeats):
        for n in specs:
            for name, job in jobs.items():
                start = time.perf_counter()
                job(n)
                runs.setdefault((name, n), []).append(time.perf_counter() - start)
    med = {key: statistics.median(times) for key, times in runs.items()}
    return (
        (med[("tracer", 21000)] - med[("tracer", 1000)]) / 20000,
        (med[("baseline", 21000)] - med[("baseline", 1000)]) / 20000,
    )


def wall_s(command: list[str], repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def wall_pair_s(first: list[str], second: list[str], repeats: int = 9) -> tuple[float, float]:
    """Median wall times of two commands run alternately (the same machine load) [s]."""
    times: tuple[list[float], list[float]] = ([], [])
    for _ in range(repeats):
        for command, record in zip((first, second), times, strict=True):
            start = time.perf_counter()
            subprocess.run(command, check=True, capture_output=True)
            record.append(time.perf_counter() - start)
    return statistics.median(times[0]), statistics.median(times[1])


def main() -> None:
    model = pp.load_model()
    spec = pp.CircleSpec(radius_m=0.1, period_s=5.0, steps=1000)
    trace = pp.trace_circle(model, spec)

    tracer, baseline = step_costs_s(model)
    trace_1000_s = median_s(lambda: pp.trace_circle(model, spec))
    torques = median_s(lambda: pp.torque_profile(model, trace))
    print(f"tracer step      {tracer * 1e6:7.2f} us  (trace_circle, 21000 minus 1000 steps)")
    print(f"baseline step    {baseline * 1e6:7.2f} us  (computeFrameJacobian + numpy solve)")
    print(f"  ratio tracer / baseline      {tracer / baseline:5.2f}  (target 1.5)")
    print(f"trace, 1000 steps              {trace_1000_s * 1e3:7.2f} ms")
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
        trace_s, script_s = wall_pair_s([cli, "trace", "--out", out], [sys.executable, plain, out])
    print(f"pandapen trace, alternating    {trace_s * 1e3:7.1f} ms")
    print(f"plain script of both seed jobs {script_s * 1e3:7.1f} ms  (benchmarks/plain_seed.py)")
    print(f"  ratio pandapen trace / script {trace_s / script_s:5.2f}  (target 1.2)")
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
