"""Env steps per second from Python on the cheetah, as a fraction of the C++ rate measured in the
same process on the same actions: the single env (ocean_bench.make, one Python call per step,
floor 0.5) and the vector env of 16 on 2 threads (ocean_bench.make_vec, floor 0.9). C++ and
Python runs alternate `--repeats` times; the median ratio is checked against the floors.

    PYTHONPATH=build/python /usr/bin/python3 python/benchmarks/speed.py [--steps 20000] [--repeats 3]

Run it with the interpreter CMake reports (`-- ocean_bench (Python) for ...`, Debian's
/usr/bin/python3 here, whose NumPy the package was built against): a `python3` earlier on PATH
may lack NumPy.
"""

import argparse
import statistics
import sys
import time

import numpy as np

import ocean_bench
from ocean_bench import _core

FLOORS = {"single": 0.5, "vector": 0.9}


def python_single(family, steps, acts):
    env = ocean_bench.make(family)
    episode = 0
    env.reset(seed=episode)
    K = len(acts)
    t0 = time.perf_counter()
    for t in range(steps):
        _, _, terminated, truncated, _ = env.step(acts[t % K])
        if terminated or truncated:
            episode += 1
            env.reset(seed=episode)
    return steps / (time.perf_counter() - t0)


def python_vector(family, n, threads, steps, acts):
    vec = ocean_bench.make_vec(family, n, threads=threads)
    K = len(acts)
    batches = np.stack([acts[(np.arange(n) + t) % K] for t in range(K)])  # env i: acts[(t+i)%K]
    vec.reset(seed=0)
    t0 = time.perf_counter()
    for t in range(steps):
        vec.step(batches[t % K])  # auto-resets ended envs
    return steps * n / (time.perf_counter() - t0)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--family", default="cheetah-multi-vel", help="task family")
    p.add_argument("--steps", type=int, default=20000, help="single-env steps per measurement")
    p.add_argument("--envs", type=int, default=16, help="envs in the vector env")
    p.add_argument("--threads", type=int, default=2, help="threads of the vector env")
    p.add_argument("--repeats", type=int, default=3, help="alternating C++ / Python measurements")
    p.add_argument("--check", action="store_true", help="exit 1 when a median is under its floor")
    args = p.parse_args()

    act_dim = ocean_bench.make(args.family).action_space.shape[0]
    acts = np.random.default_rng(0).uniform(-1, 1, (1000, act_dim)).astype(np.float32)
    vec_steps = max(1, args.steps // args.envs)
    runs = {
        "single": (lambda: _core.cpp_steps_per_second(args.family, 1, 1, args.steps, acts),
                   lambda: python_single(args.family, args.steps, acts)),
        "vector": (lambda: _core.cpp_steps_per_second(args.family, args.envs, args.threads,
                                                       vec_steps, acts),
                   lambda: python_vector(args.family, args.envs, args.threads, vec_steps, acts)),
    }
    failed = False
    for name, (cpp, py) in runs.items():
        label = ("single env" if name == "single" else
                 f"vector env of {args.envs}, {args.threads} threads")
        ratios = []
        for r in range(args.repeats):
            c, q = cpp(), py()
            ratios.append(q / c)
            print(f"{args.family} {label}: C++ {c:,.0f} steps/s, Python {q:,.0f} steps/s "
                  f"({q / c:.3f})")
        median = statistics.median(ratios)
        ok = median >= FLOORS[name]
        failed |= not ok
        print(f"{label}: median Python/C++ {median:.3f} (floor {FLOORS[name]}): "
              f"{'ok' if ok else 'BELOW FLOOR'}")
    sys.exit(1 if args.check and failed else 0)


if __name__ == "__main__":
    main()
