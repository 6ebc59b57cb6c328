"""How fast the rigid multibody method and finite elements converge on the paper's beam.

Both discrete methods refine every segment of the three-stepped cantilever of Salinic &
Nikolic (2013); the error of the first three frequency coefficients against the exact
solution falls as a power of the refinement. Cubic Hermite finite elements converge
with order 4 in the element size (eigenvalue error O(h^(2(k+1-m))) with k = 3, m = 2;
Strang & Fix, An Analysis of the Finite Element Method, 1973, sec. 6.3).

Run ``python examples/convergence.py`` to print the observed orders and write
convergence.png (log-log error against degrees of freedom).
"""

from stepbeam import paper_beam
from stepbeam.study.convergence import convergence_study

beam = paper_beam()
rmb = convergence_study(beam, "rmb", 3, divisions=(1, 2, 4, 8, 16))
fem = convergence_study(beam, "fem", 3, elements=(1, 2, 4, 8, 16))

rmb_order = rmb.observed_order  # per mode, from the two finest rows
fem_order = fem.observed_order


if __name__ == "__main__":
    for study in (rmb, fem):
        orders = ", ".join(f"{v:.2f}" for v in study.observed_order)
        print(f"{study.method}: observed order {orders}")
        for p, dof, err in zip(study.divisions, study.degrees_of_freedom, study.error_percent,
                               strict=True):
            print(f"  {p:>3} per segment, {dof:>4} dof: " + "  ".join(f"{e:+.2e} %" for e in err))
    from stepbeam.post import convergence_plot

    fig = convergence_plot([rmb, fem])
    fig.savefig("convergence.png", dpi=150)
    print("wrote convergence.png")
