"""Hypothesis strategies: beam files (valid and malformed), option sets, random beams."""

from __future__ import annotations

import math
from typing import Any

from hypothesis import strategies as st

from stepbeam import Beam, Circle, Material, PointMass, Segment, Spring, Support

# ---------------------------------------------------------------------------------------
# TOML text of arbitrary (possibly wrong) values


def toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return '"' + "".join(_escape(c) for c in value) + '"'
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_key(k)} = {toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(type(value))


def _escape(c: str) -> str:
    if c in '"\\':
        return "\\" + c
    if ord(c) < 32 or ord(c) == 0x7F:
        return f"\\u{ord(c):04x}"
    return c


def _key(k: str) -> str:
    return k if k.replace("_", "").isalnum() and k.isascii() else toml_value(k)


def toml_document(doc: dict[str, Any]) -> str:
    """Top-level scalars and inline tables first, then [tables], then [[arrays of tables]]."""
    head, tables, arrays = [], [], []
    for key, value in doc.items():
        if isinstance(value, dict) and key in ("material", "supports"):
            body = "".join(f"{_key(k)} = {toml_value(v)}\n" for k, v in value.items())
            tables.append(f"[{key}]\n{body}")
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for item in value:
                body = "".join(f"{_key(k)} = {toml_value(v)}\n" for k, v in item.items())
                arrays.append(f"[[{_key(key)}]]\n{body}")
        else:
            head.append(f"{_key(key)} = {toml_value(value)}\n")
    return "".join(head) + "".join(tables) + "".join(arrays)


# -- values: mostly valid, sometimes absurd or of the wrong type --------------------------

SPECIAL_NUMBERS = [
    0.0, -0.0, -1.0, -0.5, math.nan, math.inf, -math.inf, 1e300, 1e-300, 1e200, 1e-200,
    5e-324, 1.7976931348623157e308, 1e18, 1e-18, 0, 1, -3,
]
WRONG_TYPES = ["0.5", "inf", "nan", "", "\u0663", True, [0.5], {}, {"a": 1}, [], "\x00"]


CHARS = list("aZ09 _-.,:;()/\\'\"#=[]{}") + list("äéßøΩπλ中文字٣𝔘🙂") + [
    "\x00", "\x07", "\x1b", "\x7f", "\t", "\r", "\u202e", "\ufeff", "\u00a0",
]
texts = st.text(alphabet=CHARS, max_size=30)


def nested(depth: int) -> Any:
    value: Any = 1.0
    for _ in range(depth):
        value = {"a": value}
    return value


def _strategies(bad: bool) -> st.SearchStrategy[dict[str, Any]]:
    """Beam documents; with ``bad``, any value may be absurd or of the wrong type."""

    def numbers(lo: float, hi: float) -> st.SearchStrategy[Any]:
        good = st.floats(min_value=lo, max_value=hi, allow_nan=False, allow_infinity=False)
        if not bad:
            return good
        return st.one_of(
            good, good, good, st.sampled_from(SPECIAL_NUMBERS), st.sampled_from(WRONG_TYPES)
        )

    def wrong(*good: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
        extra = [st.sampled_from(WRONG_TYPES), st.sampled_from([1, 10, 100]).map(nested)]
        return st.one_of(*good, *(extra if bad else []))

    sections = wrong(
        st.fixed_dictionaries({"shape": st.just("circle"), "diameter": numbers(0.005, 0.05)}),
        st.fixed_dictionaries(
            {"shape": st.just("tube"), "outer_diameter": numbers(0.04, 0.06),
             "inner_diameter": numbers(0.0, 0.035)}
        ),
        st.fixed_dictionaries(
            {"shape": st.just("rectangle"), "width": numbers(0.01, 0.05), "height": numbers(0.005, 0.05)}
        ),
        st.fixed_dictionaries({"area": numbers(1e-5, 1e-3), "second_moment": numbers(1e-10, 1e-7)}),
        *(
            [st.fixed_dictionaries(
                {"shape": st.one_of(texts, st.sampled_from(WRONG_TYPES)), "diameter": numbers(0.005, 0.05)}
            )]
            if bad else []
        ),
    )
    supports_values = wrong(
        st.sampled_from(["clamped", "pinned", "free", "sliding"]),
        *([st.sampled_from(["Clamped", "fixed", "", "clamped "])] if bad else []),
        st.fixed_dictionaries(
            {"translational": numbers(0, 1e9), "rotational": numbers(0, 1e7)}
        ) if not bad else st.fixed_dictionaries(
            {}, optional={"translational": numbers(0, 1e9), "rotational": numbers(0, 1e7)}
        ),
    )
    optional_bad = {"colour": st.just("red")} if bad else {}
    segment_tables = st.fixed_dictionaries(
        {"length": numbers(0.05, 2.0), "section": sections},
        optional={"youngs_modulus": numbers(1e9, 3e11), "density": numbers(1e2, 2e4), **optional_bad},
    )
    mass_tables = st.fixed_dictionaries(
        {"position": numbers(0.0, 0.05), "mass": numbers(0.0, 10.0)},
        optional={"rotary_inertia": numbers(0.0, 1.0)},
    )
    spring_tables = st.fixed_dictionaries(
        {"position": numbers(0.0, 0.05), "translational": numbers(0.0, 1e9)},
        optional={"rotational": numbers(0.0, 1e7)},
    )

    @st.composite
    def documents(draw: Any) -> dict[str, Any]:
        doc: dict[str, Any] = {}
        if draw(st.booleans()):
            doc["title"] = draw(wrong(texts)) if bad else draw(st.text(alphabet=CHARS[:40], max_size=30))
        if not bad or draw(st.integers(0, 4)):
            doc["material"] = draw(
                st.fixed_dictionaries(
                    {"youngs_modulus": numbers(1e9, 3e11), "density": numbers(1e2, 2e4)}
                )
                if not bad
                else st.fixed_dictionaries(
                    {}, optional={"youngs_modulus": numbers(1e9, 3e11), "density": numbers(1e2, 2e4)}
                )
            )
        if not bad or draw(st.integers(0, 9)):
            doc["supports"] = draw(
                st.fixed_dictionaries({"left": supports_values, "right": supports_values})
                if not bad or draw(st.integers(0, 4))
                else st.fixed_dictionaries({}, optional={"left": supports_values, "right": supports_values})
            )
        if not bad or draw(st.integers(0, 9)):
            doc["segments"] = draw(st.lists(segment_tables, min_size=0 if bad else 1, max_size=4))
        if draw(st.booleans()):
            doc["masses"] = draw(st.lists(mass_tables, min_size=1, max_size=2))
        if draw(st.booleans()):
            doc["springs"] = draw(st.lists(spring_tables, min_size=1, max_size=2))
        if bad and not draw(st.integers(0, 19)):
            doc[draw(st.sampled_from(["unknown", "Segments", "ü"]))] = draw(numbers(0, 1))
        return doc

    return documents()


valid_documents = _strategies(bad=False)
any_documents = _strategies(bad=True)


@st.composite
def beam_files(draw: Any, *, valid: bool = False) -> bytes:
    """Bytes of a beam file: a TOML rendering of a document, sometimes damaged.

    ``valid``: values in range and of the right type, positions on the first 5 cm (the
    shortest possible beam); no damage. Some files are still refused for a reason
    (e.g. a tube whose inner diameter exceeds its outer one is impossible here).
    """
    if valid:
        return toml_document(draw(valid_documents)).encode()
    text = toml_document(draw(any_documents))
    damage = draw(st.sampled_from(["none"] * 6 + ["bom", "control", "truncate", "garbage", "crlf"]))
    if damage == "control":
        at = draw(st.integers(0, len(text)))
        text = text[:at] + draw(st.sampled_from(["\x00", "\x07", "\x1b[31m", "\x7f", "\u202e"])) + text[at:]
    elif damage == "truncate":
        text = text[: draw(st.integers(0, len(text)))]
    elif damage == "garbage":
        text += draw(st.sampled_from(["[[segments]\n", "= 1\n", "x = \n", "[material]\n", "\ufeff"]))
    elif damage == "crlf":
        text = text.replace("\n", "\r\n")
    data = text.encode("utf-8", "surrogatepass")
    return b"\xef\xbb\xbf" + data if damage == "bom" else data


# -- command-line options -------------------------------------------------------------------

BAD_INTS = ["0", "-1", "1.5", "", " 3", "\u0663", "1e3", "three", "99999999999999999999"]


_OPTIONS: list[tuple[str, st.SearchStrategy[str], list[str]]] = [
    ("--method", st.sampled_from(["rmb", "exact", "fem"]), ["RMB", "", "dqm"]),
    ("--modes", st.integers(1, 6).map(str), BAD_INTS),
    ("--divisions", st.integers(1, 6).map(str), BAD_INTS),
    ("--elements", st.integers(1, 12).map(str), BAD_INTS),
    ("--formulation", st.sampled_from(["paper", "fast", "auto"]), ["Paper", "dense"]),
    ("--disposition", st.sampled_from(["paper", "simpson"]), ["gauss"]),
    ("--mass", st.sampled_from(["consistent", "lumped"]), ["diagonal"]),
    (
        "--tolerance",
        st.sampled_from(["1e-12", "1e-8", "1e-5", "1e-3", "1e-15"]),
        ["0", "-1e-6", "nan", "inf", "1e-20", "0.5", "x", "1e-3000"],
    ),
    ("--format", st.sampled_from(["table", "json", "csv"]), ["xml"]),
]


_OWN = {
    "rmb": ("--divisions", "--formulation", "--disposition"),
    "fem": ("--elements", "--mass"),
    "exact": ("--tolerance",),
}


@st.composite
def solve_options(draw: Any, *, bad: bool = True) -> list[str]:
    """Options of ``solve``, each given or not; sizes capped so that every case is quick.

    With ``bad``, one option in four sets has one invalid value.
    """
    method = draw(st.sampled_from(["rmb", "exact", "fem", None]))
    args: list[str] = [] if method is None else ["--method", method]
    own = _OWN[method or "exact"]  # solve's default method
    for flag, good, _ in _OPTIONS[1:]:
        applies = flag in own or flag in ("--modes", "--format")
        if (applies or (bad and not draw(st.integers(0, 9)))) and draw(st.booleans()):
            args += [flag, draw(good)]
    if bad and not draw(st.integers(0, 3)):
        flag, _, wrong = draw(st.sampled_from(_OPTIONS))
        args += [flag, draw(st.sampled_from(wrong))]
    return args


# ---------------------------------------------------------------------------------------
# random valid stepped beams for the agreement of the three methods

STEEL = Material(2.1e11, 7850.0)


def _log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: 10.0**e)


@st.composite
def random_beams(draw: Any, *, max_segments: int = 8) -> Beam:
    """2-8 segments, lengths ratio down to 1e-6, diameter ratio down to 1e-3, any supports."""
    n = draw(st.integers(2, max_segments))
    lengths = [draw(_log_uniform(1e-6, 1.0)) for _ in range(n)]
    diameters = [0.03 * draw(_log_uniform(1e-3, 1.0)) for _ in range(n)]
    segments = [Segment(length, Circle(d), STEEL) for length, d in zip(lengths, diameters, strict=True)]
    length = sum(lengths)
    ei = min(s.bending_stiffness for s in segments)  # softest segment
    mass = sum(s.mass for s in segments)

    def support() -> Support:
        kind = draw(st.sampled_from(["clamped", "pinned", "free", "sliding", "elastic"]))
        if kind != "elastic":
            return Support.from_name(kind)
        kt = draw(st.one_of(st.just(0.0), st.just(math.inf), _log_uniform(1e-3, 1e6))) * ei / length**3
        kr = draw(st.one_of(st.just(0.0), st.just(math.inf), _log_uniform(1e-3, 1e6))) * ei / length
        return Support(translational=kt, rotational=kr)

    left, right = support(), support()
    masses = [
        PointMass(
            position=draw(st.floats(0.0, 1.0)) * length,
            mass=draw(_log_uniform(1e-3, 1e2)) * mass,
            rotary_inertia=draw(st.one_of(st.just(0.0), _log_uniform(1e-4, 1e-1))) * mass * length**2,
        )
        for _ in range(draw(st.integers(0, 2)))
    ]
    springs = [
        Spring(
            position=draw(st.floats(0.0, 1.0)) * length,
            translational=draw(st.one_of(st.just(math.inf), _log_uniform(1e-3, 1e8))) * ei / length**3,
            rotational=draw(st.one_of(st.just(0.0), _log_uniform(1e-3, 1e4))) * ei / length,
        )
        for _ in range(draw(st.integers(0, 2)))
    ]
    return Beam(segments, left=left, right=right, masses=masses, springs=springs)
