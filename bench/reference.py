"""What a Python user would write instead of libscm, timed the same way as
the C benchmarks: the reference scripts/bench compares against.

    reference.py drive MAX_EXP   k P numpy_ns, for the cases of bench_drive
    reference.py tug             case numpy_ns residual, for bench_tug_cases

Driving: the zone's corner weights (the outer product of each factor's
simplex weights) dotted with the corners' configurations,
np.dot(weights, corner_block), checked against a plain sum to 1e-9.

Tugging: appendix A.1 as written, in the zone the tug starts in (the goals
of bench_tug_cases stay inside it): per factor the redundant coordinates
rho (lambda_i = rho_i + (1 - R)/k), the Jacobian [J_1 | ... | J_k] by
contracting the corner block with every other factor's weights, the step
pinv(J) dx, halted at the simplex boundary, whose zero coordinates are then
omitted (the subface), until the residual is 1e-12. Checked: every call
reaches its goal to 1e-9 (libscm's residuals are printed beside).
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


# The cases of bench_tug_cases.c, built the same way: (name, P, factors as
# (symbol count, simplices)).
RING = [[i, (i + 1) % 8] for i in range(8)]
TUG_CASES = [
    ("triangle", 2, [(3, [[0, 1, 2]])]),
    ("s1xs2", 2, [(4, [[0, 1, 2], [2, 3]]), (3, [[0, 1], [1, 2]])]),
    ("ring8xch5", 16, [(8, RING), (5, [[0, 1], [1, 2], [2, 3], [3, 4]])]),
    ("12factors", 16, [(2, [[0, 1]])] * 12),
]


def corner_block(factors):
    """Parameters 0 and 1 at the zone's corners (simplex 0 of every
    factor): shape (k_1, ..., k_K, 2), as bench_tug_cases sets vertices."""
    simplices = [s[0] for _, s in factors]
    block = np.zeros([len(s) for s in simplices] + [2])
    for corner in np.ndindex(*block.shape[:-1]):
        for i, (n, _) in enumerate(factors):
            a = 2 * np.pi * simplices[i][corner[i]] / n + 0.3 * i
            block[corner] += np.array([np.cos(a), np.sin(a)]) / (i + 1)
    return block


def contract(block, lams, skip=None):
    """The block contracted with every factor's weights but skip's."""
    t = block
    for i in reversed(range(len(lams))):
        if i != skip:
            t = np.tensordot(t, lams[i], axes=([i], [0]))
    return t  # (2,), or (k_skip, 2)


def tug_a1(block, start, goal, tol=1e-12, max_iter=500):
    lams = [w.copy() for w in start]
    free = [np.ones(len(w), bool) for w in lams]
    for _ in range(max_iter):
        r = goal - contract(block, lams)
        if np.linalg.norm(r) <= tol:
            break
        columns = []
        for i, w in enumerate(lams):
            m = free[i].sum()
            j_lam = contract(block, lams, skip=i).T[:, free[i]]  # 2 x m
            columns.append(j_lam @ (np.eye(m) - 1.0 / m))  # d lambda / d rho
        d_rho = np.linalg.pinv(np.hstack(columns), rcond=1e-10) @ r
        steps, at, t = [], 0, 1.0
        for i, w in enumerate(lams):
            m = free[i].sum()
            d = d_rho[at:at + m] - d_rho[at:at + m].mean()  # R's share
            at += m
            step = np.zeros(len(w))
            step[free[i]] = d
            steps.append(step)
            shrinking = step < 0
            if shrinking.any():
                t = min(t, (-w[shrinking] / step[shrinking]).min())
        for i, w in enumerate(lams):
            w += t * steps[i]
            hit = free[i] & (w <= 1e-15)
            w[hit] = 0.0
            free[i] &= ~hit
    return lams, np.linalg.norm(goal - contract(block, lams))


def tug():
    for name, _, factors in TUG_CASES:
        block = corner_block(factors)
        start = [np.array([0.4, 0.3, 0.3]) if len(s[0]) == 3 else np.array([0.5, 0.5])
                 for _, s in factors]
        at = contract(block, start)
        goals = [at + [0.02, 0.01], at - [0.01, 0.02]]
        worst = 0.0
        for g in goals:
            worst = max(worst, tug_a1(block, start, g)[1])
        assert worst <= 1e-9, (name, worst)
        reps = 20 if len(factors) > 4 else 200
        calls = iter(range(10 ** 9))

        def call():
            tug_a1(block, start, goals[next(calls) % 2])
        print(name, f"{best_of(5, reps, call) * 1e9:.1f}", f"{worst:.1e}", flush=True)


if __name__ == "__main__":
    if sys.argv[1] == "drive":
        drive(int(sys.argv[2]))
    elif sys.argv[1] == "tug":
        tug()
    else:
        sys.exit(f"reference.py: unknown benchmark {sys.argv[1]!r}")
