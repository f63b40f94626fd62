"""The timing harness the Python peers share: one run for the result, then timed runs."""
import math
import sys
import time


def report(run, samples):
    """Runs run() once for its final e1, then times runs until MIN_SECONDS (argv[1], default
    1) have passed; prints final_e1 (17 significant digits), seconds_per_sample (fastest run /
    samples) and runs."""
    min_seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 1.0
    e1 = run()
    best, total, runs = math.inf, 0.0, 0
    while runs < 1 or total < min_seconds:
        t0 = time.perf_counter()
        run()
        dt = time.perf_counter() - t0
        best, total, runs = min(best, dt), total + dt, runs + 1
    print("final_e1 = %.17g" % e1)
    print("seconds_per_sample = %.6g" % (best / samples))
    print("runs = %d" % runs)
