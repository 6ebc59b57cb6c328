"""A uniform cantilever against its closed form, by all three methods.

The frequency equation of a uniform clamped-free Euler-Bernoulli beam is
1 + cos(lambda) cosh(lambda) = 0 with lambda = beta L, beta^4 = omega^2 rho A / (E I)
(e.g. Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-1). Its roots
are solved here with scipy and set beside the exact, RMB and FEM values.

Run ``python examples/uniform_cantilever.py`` to print the comparison and write
uniform_cantilever.png (exact mode shapes with the RMB particles and FEM nodes).
"""

import math

import numpy as np
from scipy.optimize import brentq

from stepbeam import STEEL, Beam, Circle, Segment, modal_analysis

N_MODES = 4
beam = Beam([Segment(1.5, Circle(0.02), STEEL)], title="Uniform steel cantilever, 1.5 m, d = 20 mm")

closed_form = np.array([
    brentq(lambda x: 1.0 + math.cos(x) * math.cosh(x), (k + 0.3) * math.pi, (k + 0.7) * math.pi,
           xtol=1e-14)
    for k in range(N_MODES)
])

exact = modal_analysis(beam, "exact", N_MODES)
rmb = modal_analysis(beam, "rmb", N_MODES, divisions=10)
fem = modal_analysis(beam, "fem", N_MODES, elements=10)

#: First natural frequency [Hz] from the closed form: omega = lambda^2 sqrt(EI / (rho A L^4)).
segment = beam.segments[0]
f1_closed_form = closed_form[0] ** 2 * math.sqrt(
    segment.bending_stiffness / (segment.mass_per_length * beam.length**4)
) / (2 * math.pi)


if __name__ == "__main__":
    print(beam.title)
    print(f"{'mode':>4}  {'closed form':>12}  {'exact':>12}  {'rmb (p=10)':>12}  {'fem (10)':>12}")
    for k in range(N_MODES):
        print(f"{k + 1:>4}  {closed_form[k]:12.8f}  {exact.lam[k]:12.8f}  {rmb.lam[k]:12.8f}  "
              f"{fem.lam[k]:12.8f}")
    print(f"f1 = {f1_closed_form:.4f} Hz (closed form), {exact.frequency[0]:.4f} Hz (exact)")
    from stepbeam.post import mode_shapes_plot

    fig = mode_shapes_plot(exact, others=[rmb, fem])
    fig.savefig("uniform_cantilever.png", dpi=150)
    print("wrote uniform_cantilever.png")
