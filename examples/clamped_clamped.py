"""A clamped-clamped stepped beam: a shaft thicker in its middle third.

The paper's method is written for a cantilever; its conclusion says it adapts to other
end conditions. Here both ends are clamped: 0.5 m of d = 30 mm, 0.5 m of d = 45 mm,
0.5 m of d = 30 mm, steel. The beam is symmetric, so its modes are alternately
symmetric and antisymmetric.

Run ``python examples/clamped_clamped.py`` to print the frequencies and write
clamped_clamped.png (the mode shapes, exact curves with the RMB particles).
"""

from stepbeam import CLAMPED, STEEL, Beam, Circle, Segment, modal_analysis

beam = Beam(
    [Segment(0.5, Circle(0.030), STEEL), Segment(0.5, Circle(0.045), STEEL),
     Segment(0.5, Circle(0.030), STEEL)],
    left=CLAMPED, right=CLAMPED,
    title="Clamped-clamped shaft, thick middle third",
)

exact = modal_analysis(beam, "exact", 4)
rmb = modal_analysis(beam, "rmb", 4, divisions=4)
fem = modal_analysis(beam, "fem", 4, elements=8)

lam = exact.lam  # frequency coefficients, lambda = (omega^2 rho1 A1 L^4 / (E1 I1))^(1/4)


if __name__ == "__main__":
    print(beam.title)
    print(f"{'mode':>4}  {'exact':>10}  {'rmb (p=4)':>10}  {'fem (8/seg)':>11}  {'f [Hz]':>9}")
    for k in range(4):
        print(f"{k + 1:>4}  {exact.lam[k]:10.6f}  {rmb.lam[k]:10.6f}  {fem.lam[k]:11.6f}  "
              f"{exact.frequency[k]:9.3f}")
    from stepbeam.post import mode_shapes_plot

    fig = mode_shapes_plot(exact, others=[rmb, fem])
    fig.savefig("clamped_clamped.png", dpi=150)
    print("wrote clamped_clamped.png")
