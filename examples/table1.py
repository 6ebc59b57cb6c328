"""The paper's Table 1: the three-stepped cantilever by the rigid multibody method.

Salinic & Nikolic (2013) cut each of the four segments into p = 1, 2, 3 divisions and
compare the first three frequency coefficients lambda_i = (omega_i^2 rho1 A1 L^4 /
(E1 I1))^(1/4) with the exact values of Naguleswaran (2002). This script recomputes
the table, with the errors (eq. 16), beside the values the paper prints.

Run ``python examples/table1.py`` to print the table and write table1.png (the
convergence of the three modes against the degrees of freedom).
"""

from stepbeam import paper_beam
from stepbeam.study.convergence import convergence_study

beam = paper_beam()
study = convergence_study(beam, "rmb", 3, divisions=(1, 2, 3))

lam = study.lam                   # (3 rows p = 1, 2, 3; 3 modes)
exact = study.exact               # the exact lambda_1..3
error_percent = study.error_percent  # (lambda / exact - 1) * 100 [%]

#: Table 1 as printed in the paper: p -> (lambda_1, lambda_2, lambda_3); and the exact row.
PAPER = {
    1: (2.50875, 4.41772, 5.75408),
    2: (2.50994, 4.44279, 5.81369),
    3: (2.51005, 4.44468, 5.81793),
}
PAPER_EXACT = (2.51010, 4.44542, 5.81961)


def table() -> str:
    lines = [f"{'p':>5}  " + "  ".join(f"{'lambda_' + str(k + 1):>20}" for k in range(3))]
    for i, p in enumerate(study.divisions):
        cells = [f"{lam[i, k]:.5f} ({error_percent[i, k]:+.3f} %)" for k in range(3)]
        lines.append(f"{p:>5}  " + "  ".join(f"{c:>20}" for c in cells))
        lines.append(f"{'paper':>5}  " + "  ".join(f"{v:>20.5f}" for v in PAPER[int(p)]))
    lines.append(f"{'exact':>5}  " + "  ".join(f"{v:>20.5f}" for v in exact))
    lines.append(f"{'paper':>5}  " + "  ".join(f"{v:>20.5f}" for v in PAPER_EXACT))
    return "\n".join(lines)


if __name__ == "__main__":
    print(beam.title)
    print(table())
    fig = study.plot()
    fig.savefig("table1.png", dpi=150)
    print("wrote table1.png")
