"""Benchmark: `pseudonoise.predict` over 10⁶ rate cadences against a plain numpy evaluation of
the incommensurate closed form (docs/theory.md §2), in the same run.

    python python/bench/predict_bench.py [--n N] [--repeat R] [--mode interpolate|extrapolate]

The numpy side computes only the std formula; `predict` also classifies every cadence
(none/exact/near, p/q, beat period), applies the resonance laws where they hold and returns the
mean. Prints the best of R runs of each, and the largest relative difference of the std over the
cadences that are not resonant.
"""

import argparse
import os
import time

import numpy as np

import pseudonoise as pn


def numpy_std(c, mode):
    d = 2 * np.pi * c
    cos = np.cos(d)
    if mode == "interpolate":
        v = 5 / 6 + cos / 6 - 2 * (1 - cos) / d**2
    else:
        v = 11 / 6 - 5 * cos / 6 - 2 * (1 - cos) * (np.sin(d) / d + cos / d**2)
    return np.sqrt(v)


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return min(times), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--mode", default="extrapolate", choices=["interpolate", "extrapolate"])
    a = ap.parse_args()
    # Cadences from 0.05 to 5 vibration periods, a fixed pseudo-random draw.
    c = np.random.default_rng(1).uniform(0.05, 5.0, a.n)
    t_np, s_np = best(lambda: numpy_std(c, a.mode), a.repeat)
    t_pn, r = best(lambda: pn.predict(c, mode=a.mode), a.repeat)
    plain = r["rate_kind"] == "none"
    rel = np.max(np.abs(r["std"][plain] / s_np[plain] - 1))
    load = " ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"n = {a.n}, mode = {a.mode}, best of {a.repeat}, load average {load}")
    print(f"numpy closed form (std only):          {t_np * 1e3:8.1f} ms  ({t_np / a.n * 1e9:6.1f} ns/cadence)")
    print(f"pseudonoise.predict (std, mean, kind): {t_pn * 1e3:8.1f} ms  ({t_pn / a.n * 1e9:6.1f} ns/cadence)")
    print(f"ratio predict/numpy: {t_pn / t_np:.2f}")
    print(f"resonant cadences (exact or near): {np.count_nonzero(~plain)}")
    print(f"max relative std difference on the others: {rel:.1e}")


if __name__ == "__main__":
    main()
