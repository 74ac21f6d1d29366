"""What a Python user would write instead of libscm, timed the same way as
the C benchmarks: the reference scripts/bench compares against.

    reference.py drive MAX_EXP   k P numpy_ns, for the cases of bench_drive

Driving: the zone's corner weights (the outer product of each factor's
simplex weights) dotted with the corners' configurations,
np.dot(weights, corner_block), checked against a plain sum to 1e-9.
"""
import sys
import time

import numpy as np


def best_of(repeats, reps, call):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(reps):
            call()
        best = min(best, (time.perf_counter() - t0) / reps)
    return best


def drive(max_exp):
    for k in range(1, 5):
        for e in range(2, max_exp + 1):
            P = 10 ** e
            corners = 2 ** k
            # The same values as bench_drive: vertex v, parameter p holds
            # ((v * P + p) % 101) * 0.5; the zone is the whole space.
            block = (np.arange(corners * P, dtype=np.int64) % 101 * 0.5).reshape(corners, P)
            weights = np.ones(1)
            for i in range(k):
                weights = np.outer(weights, [0.3 + 0.1 * i, 0.7 - 0.1 * i]).ravel()
            out = np.dot(weights, block)
            assert abs(out[-1] - sum(weights[c] * block[c, -1] for c in range(corners))) < 1e-9
            reps = int(2e8 / ((corners + 1) * P * 8)) + 1

            def call():
                # the weights too: a user recomputes them at every state
                w = np.ones(1)
                for i in range(k):
                    w = np.outer(w, [0.3 + 0.1 * i, 0.7 - 0.1 * i]).ravel()
                np.dot(w, block, out=out)
            print(k, P, f"{best_of(5, reps, call) * 1e9:.1f}", flush=True)


if __name__ == "__main__":
    if sys.argv[1] == "drive":
        drive(int(sys.argv[2]))
    else:
        sys.exit(f"reference.py: unknown benchmark {sys.argv[1]!r}")
