"""A two-step cantilever carrying a tip mass.

A steel shaft, 0.6 m of d = 40 mm then 0.4 m of d = 25 mm, clamped at x = 0 with a
2 kg mass (rotary inertia 1e-3 kg m^2) at the free end. The mass lowers every
frequency; the RMB method handles it as one more particle at the chain's end.

Run ``python examples/tip_mass.py`` to print the frequencies and write tip_mass.png
(the beam, and its mode shapes with the RMB particles).
"""

from stepbeam import STEEL, Beam, Circle, PointMass, Segment, modal_analysis

beam = Beam(
    [Segment(0.6, Circle(0.040), STEEL), Segment(0.4, Circle(0.025), STEEL)],
    masses=[PointMass(1.0, 2.0, 1e-3)],
    title="Two-step cantilever with a 2 kg tip mass",
)
bare = Beam(beam.segments, title="the same beam without the mass")

exact = modal_analysis(beam, "exact", 3)
rmb = modal_analysis(beam, "rmb", 3, divisions=6)
without_mass = modal_analysis(bare, "exact", 3)

f1 = float(exact.frequency[0])  # first natural frequency [Hz]


if __name__ == "__main__":
    print(beam.title)
    print(f"{'mode':>4}  {'exact [Hz]':>11}  {'rmb p=6 [Hz]':>12}  {'error [%]':>9}  "
          f"{'no mass [Hz]':>12}")
    for k in range(3):
        err = (rmb.lam[k] / exact.lam[k] - 1) * 100
        print(f"{k + 1:>4}  {exact.frequency[k]:11.4f}  {rmb.frequency[k]:12.4f}  {err:+9.4f}  "
              f"{without_mass.frequency[k]:12.4f}")
    from matplotlib.figure import Figure

    from stepbeam.post import beam_plot, mode_shapes_plot

    fig = Figure(figsize=(8, 7), layout="constrained")
    top, bottom = fig.subfigures(2, 1, height_ratios=(1, 2))
    beam_plot(beam, ax=top.add_subplot())
    mode_shapes_plot(exact, others=[rmb], ax=bottom.add_subplot())
    fig.savefig("tip_mass.png", dpi=150)
    print("wrote tip_mass.png")
