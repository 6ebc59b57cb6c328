"""Benchmark of the exact method: time per mode, and the digits kept with many short members.

Run from the repository root::

    python bench/bench_exact.py            # all tables (about a minute)
    python bench/bench_exact.py --quick    # fewer repeats, no 1000-mode runs

Table 1: median wall-clock time of ``modal_analysis(beam, "exact", n)`` over ``--repeat``
runs (shapes included, ``normalization="max"``) for the paper's beam (10 modes) and a
100-segment stepped beam (100 and 1000 modes), with the time per mode, the count
evaluations (``info.iterations``) and the determinant evaluations of the refinement.
Target: 100 modes of the 100-segment beam in under 1 s.

Table 2: the first-mode accuracy of a uniform cantilever cut into N identical segments,
against 1 + cos(lambda) cosh(lambda) = 0 (lambda_1 = 1.8751040687119611664...):

- "stiffness count": bisection to the last bit on the Wittrick-Williams count with every
  member condensed by its dynamic stiffness (the classical formulation: block LDL^T of
  the assembled K), i.e. with the transfer form switched off;
- "transfer count": the same bisection with the count this method uses (members with
  nu <= 1 condensed by their transfer matrix);
- "method": ``modal_analysis(..., "exact")``, refined on the multiple-shooting
  determinant.

Table 4: time of 3 modes of a cantilever of N segments of alternating diameters (20 / 25
mm, steel, L = 1 m) for N = 10^3, 10^4, 10^5, and the growth exponent of the time in N
(least squares on log t = p log N + c): the count sweep and the determinant are O(N) per
trial frequency, so p is about 1. ``--scaling`` prints this table alone.

Table 5: 100 modes of the 100-segment beam in each beam theory (steel, nu = 0.3), the
times measured in turn in one run, and their ratio to Euler-Bernoulli's. Target:
Timoshenko within 2x. ``--theories`` prints this table alone.

Table 3: relative error of the closed-form (cosh-scaled) member coefficients k1..k6 and of
their power series in nu^4 against mpmath (50 digits), which sets NU_SERIES.
"""

from __future__ import annotations

import argparse
import time

import mpmath as mp
import numpy as np

from stepbeam import (
    STEEL,
    Beam,
    Circle,
    GenericSection,
    Material,
    Segment,
    modal_analysis,
    paper_beam,
)
from stepbeam.methods.exact import member as _exact_member
from stepbeam.methods.exact import sweep as _exact_sweep
from stepbeam.methods.exact.sweep import build_chain, sweep

LAMBDA_1 = 1.8751040687119611664453082410782141625701117335310699882454


def hundred_segments() -> Beam:
    """100 steel segments of 1 cm +- 30 % with diameters 20 mm +- 20 % (clamped-free)."""
    return Beam(
        [
            Segment(0.01 * (1 + 0.3 * np.sin(i)), Circle(0.02 * (1 + 0.2 * np.cos(i))), STEEL)
            for i in range(100)
        ]
    )


def timing_table(repeat: int, quick: bool) -> list[str]:
    cases = [("paper's beam", paper_beam(), 10, repeat),
             ("100 segments", hundred_segments(), 100, repeat)]
    if not quick:
        cases.append(("100 segments", hundred_segments(), 1000, max(1, repeat // 2)))
    lines = [
        "Table 1: time of modal_analysis(beam, 'exact', n), shapes included (median)",
        f"{'beam':>14} {'modes':>6} {'runs':>5} {'time [s]':>9} {'per mode [ms]':>14} "
        f"{'counts':>7} {'dets':>6}",
    ]
    for name, beam, n, runs in cases:
        times = []
        for _ in range(runs):
            start = time.perf_counter()
            result = modal_analysis(beam, "exact", n)
            times.append(time.perf_counter() - start)
        t = float(np.median(times))
        lines.append(
            f"{name:>14} {n:>6} {runs:>5} {t:>9.3f} {1e3 * t / n:>14.2f} "
            f"{result.info.iterations:>7} {result.info.details['determinant_evaluations']:>6}"
        )
    return lines


def count_root(beam: Beam, k: int) -> float:
    """omega_k by bisection on the count down to adjacent floating-point numbers."""
    chain = build_chain(beam)
    lo, hi = 0.0, 1.0
    while sweep(chain, np.array([hi])).count[0] < k:
        hi *= 2.0
    while True:
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            return hi
        if sweep(chain, np.array([mid])).count[0] >= k:
            hi = mid
        else:
            lo = mid


def short_members_table() -> list[str]:
    lines = [
        "",
        "Table 2: relative error of lambda_1 of a uniform cantilever in N identical segments",
        f"{'N':>6} {'stiffness count':>16} {'transfer count':>15} {'method':>9}",
    ]
    one = GenericSection(1.0, 1.0)
    material = Material(1.0, 1.0)
    saved = _exact_sweep.NU_TRANSFER
    for n in (1, 10, 100, 1000):
        beam = Beam([Segment(1.0 / n, one, material)] * n)
        errors = []
        for threshold in (-1.0, saved):
            _exact_sweep.NU_TRANSFER = threshold
            try:
                errors.append(abs(np.sqrt(count_root(beam, 1)) / LAMBDA_1 - 1))
            finally:
                _exact_sweep.NU_TRANSFER = saved
        method = abs(modal_analysis(beam, "exact", 1).lam[0] / LAMBDA_1 - 1)
        lines.append(f"{n:>6} {errors[0]:>16.1e} {errors[1]:>15.1e} {method:>9.1e}")
    return lines


def series_table() -> list[str]:
    mp.mp.dps = 50

    def exact(nu: float) -> np.ndarray:
        x = mp.mpf(nu)
        c, s, ch, sh = mp.cos(x), mp.sin(x), mp.cosh(x), mp.sinh(x)
        d = 1 - c * ch
        return np.array([float(v) for v in (
            x**3 * (c * sh + s * ch) / d, x**2 * s * sh / d, x * (s * ch - c * sh) / d,
            x**3 * (sh + s) / d, x**2 * (ch - c) / d, x * (sh - s) / d)])

    lines = [
        "",
        "Table 3: max relative error of k1..k6 (closed form / series in nu^4) against mpmath",
        f"{'nu':>7} {'closed form':>12} {'series':>9}",
    ]
    saved = _exact_member.NU_SERIES
    for nu in (1e-3, 1e-2, 0.1, 0.3, 0.5, 1.0, 1.5, 2.0, 3.0):
        ref = exact(nu)
        row = []
        for threshold in (-1.0, 10.0):  # closed form everywhere / series everywhere
            _exact_member.NU_SERIES = threshold
            try:
                with np.errstate(all="ignore"):
                    k = np.array(_exact_member.stiffness_coefficients(np.array([nu]))[:6])[:, 0]
            finally:
                _exact_member.NU_SERIES = saved
            row.append(float(np.max(np.abs(k / ref - 1))))
        lines.append(f"{nu:>7.3g} {row[0]:>12.1e} {row[1]:>9.1e}")
    lines.append(f"(the method uses the series for nu <= NU_SERIES = {saved})")
    return lines


def alternating(n: int) -> Beam:
    """A 1 m steel cantilever of n segments, diameters 20 and 25 mm in turn."""
    return Beam([Segment(1.0 / n, Circle(0.02 if i % 2 == 0 else 0.025), STEEL)
                 for i in range(n)])


def scaling_table(repeat: int) -> list[str]:
    lines = [
        "",
        "Table 4: 3 modes of a cantilever of N alternating segments (median wall-clock)",
        f"{'N':>7} {'runs':>5} {'time [s]':>9} {'counts':>7} {'dets':>5} {'f1 [Hz]':>12}",
    ]
    sizes, medians = [], []
    for n in (1_000, 10_000, 100_000):
        beam = alternating(n)
        runs = repeat if n < 100_000 else 1
        times = []
        for _ in range(runs):
            start = time.perf_counter()
            result = modal_analysis(beam, "exact", 3)
            times.append(time.perf_counter() - start)
        t = float(np.median(times))
        sizes.append(n)
        medians.append(t)
        lines.append(
            f"{n:>7} {runs:>5} {t:>9.3f} {result.info.iterations:>7} "
            f"{result.info.details['determinant_evaluations']:>5} {result.frequency[0]:>12.8f}"
        )
    slope = np.polyfit(np.log(sizes), np.log(medians), 1)[0]
    lines.append(f"growth exponent p (t ~ N^p): {slope:.2f}")
    return lines


def theories_table(repeat: int) -> list[str]:
    steel = Material(STEEL.youngs_modulus, STEEL.density, poisson_ratio=0.3)
    base = hundred_segments()
    base = Beam([Segment(s.length, s.section, steel) for s in base.segments])
    lines = [
        "",
        "Table 5: 100 modes of the 100-segment beam per theory (median wall-clock)",
        f"{'theory':>16} {'runs':>5} {'time [s]':>9} {'ratio':>6} {'dets':>6} {'f100 [Hz]':>12}",
    ]
    times: dict[str, list[float]] = {t: [] for t in ("euler-bernoulli", "rayleigh", "timoshenko")}
    results = {}
    for _ in range(repeat):  # the theories in turn, so that drift of the machine is shared
        for theory in times:
            beam = base.with_theory(theory)  # type: ignore[arg-type]
            start = time.perf_counter()
            results[theory] = modal_analysis(beam, "exact", 100)
            times[theory].append(time.perf_counter() - start)
    reference = float(np.median(times["euler-bernoulli"]))
    for theory, ts in times.items():
        t = float(np.median(ts))
        r = results[theory]
        lines.append(
            f"{theory:>16} {repeat:>5} {t:>9.3f} {t / reference:>6.2f} "
            f"{r.info.details['determinant_evaluations']:>6} {r.frequency[-1]:>12.2f}"
        )
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats, no 1000 modes")
    parser.add_argument("--repeat", type=int, default=None, help="runs per timing (median)")
    parser.add_argument("--scaling", action="store_true", help="Table 4 only")
    parser.add_argument("--theories", action="store_true", help="Table 5 only")
    args = parser.parse_args()
    repeat = args.repeat or (3 if args.quick else 7)
    if args.scaling:
        print("\n".join(scaling_table(repeat)))
        return
    if args.theories:
        print("\n".join(theories_table(repeat)))
        return
    lines = (timing_table(repeat, args.quick) + short_members_table() + series_table()
             + scaling_table(repeat) + theories_table(repeat))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
