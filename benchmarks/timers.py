"""``python -m benchmarks.timers [record_time=False]``: a minimal reproduction of CasADi's per-evaluation
timers (issue 13). A two-state stiff linear ODE, integrated by CVODES for 20 s at tight tolerances
(about 100,000 steps), prints its time, steps and right-hand-side evaluations. Run it under
``strace -f -c -e trace=clock_gettime python -m benchmarks.timers`` to count the timer calls: CasADi
reads ``CLOCK_PROCESS_CPUTIME_ID`` (a system call, not the vDSO) about twice per evaluation, with or
without the integrator option ``record_time = False``."""

from __future__ import annotations

import sys
import time

import casadi as ca


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    x = ca.SX.sym("x", 2)
    ode = ca.vertcat(x[1], -1e4 * x[0] - 0.1 * x[1])
    opts = {"max_num_steps": 10**6, "reltol": 1e-10, "abstol": 1e-12}
    if args == ["record_time=False"]:
        opts["record_time"] = False
    F = ca.integrator("F", "cvodes", {"x": x, "ode": ode}, 0.0, 20.0, opts)
    start = time.perf_counter()
    F(x0=[1, 0])
    stats = F.stats()
    print(
        f"{' '.join(args) or 'default'}: {time.perf_counter() - start:.3f} s, {stats['nsteps']} steps, "
        f"{stats['nfevals']} right-hand-side evaluations"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
