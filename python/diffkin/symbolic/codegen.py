"""Straight-line code for one robot's pose and Jacobian, in C, C++, Java, MATLAB/Octave
and the Wolfram Language (docs/symbolic.md).

    import diffkin.symbolic as ds
    from diffkin.symbolic.codegen import generate
    text = generate(ds.load("ur5"), "cpp", frame="hybrid", name="ur5")

Every language gets the same two results, computed from the same expressions: the pose
T(q) (4 x 4) and the Jacobian of one frame and row order (6 x n), each matrix row-major
where it is a flat array. Constants (cos 0.3, sqrt 2, the degrees' pi / 180) are folded
into correctly rounded double literals; subexpressions shared between entries are
computed once (SymEngine's cse); the model's decimals are written as the decimals they
are, so Java's `1/20000` integer division cannot happen. Kept parameters become
arguments after q, in the order they were given.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import symengine as se
import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.cxx import CXX17CodePrinter
from sympy.printing.mathematica import MCodePrinter
from sympy.printing.octave import OctaveCodePrinter
from sympy.printing.precedence import PRECEDENCE

import diffkin as dk

from .._errors import DiffkinError
from . import SymbolicRobot, _check

LANGUAGES = ("c", "cpp", "java", "octave", "wolfram")
"""The languages of :func:`generate`."""

EXTENSIONS = {"c": ".c", "cpp": ".hpp", "java": ".java", "octave": ".m", "wolfram": ".wl"}
"""The usual file extension of each language's output."""


def fold_constants(expression: se.Basic) -> se.Basic:
    """The expression with every subexpression free of symbols that is not a rational
    number (cos(3/10), sqrt(2), pi/180) replaced by the double nearest its value (from 30
    digits); exponents stay exact, so x**2 remains a square."""
    if not expression.free_symbols:
        if isinstance(expression, (se.Integer, se.Rational)) or expression.is_Number:
            return expression
        return se.RealDouble(float(sp.sympify(expression).evalf(30)))
    if not expression.args:
        return expression
    if isinstance(expression, se.Pow):
        base, exponent = expression.args
        return se.Pow(fold_constants(base), exponent)
    return expression.func(*(fold_constants(a) for a in expression.args))


@dataclass
class Program:
    """Straight-line code: temporaries (name, expression), then the entries of each output,
    all as SymPy expressions over the symbols q1 .. qn and the parameters."""

    temporaries: list[tuple[sp.Symbol, sp.Expr]]
    outputs: list[list[sp.Expr]]


def straight_line(matrices: Sequence[se.DenseMatrix], avoid: Sequence[str]) -> Program:
    """The matrices' entries (row-major) as one program with shared subexpressions."""
    flat = [fold_constants(e) for m in matrices for e in m]
    replacements, reduced = se.cse(flat)
    prefix = "t"
    while any(name.startswith(prefix) for name in avoid):
        prefix += "t"
    rename = {sym: sp.Symbol(f"{prefix}{k}") for k, (sym, _) in enumerate(replacements)}
    mapping = {sp.Symbol(str(old)): new for old, new in rename.items()}

    def convert(expression: se.Basic) -> sp.Expr:
        return sp.sympify(expression).xreplace(mapping)

    outputs, start = [], 0
    for m in matrices:
        size = m.rows * m.cols
        outputs.append([convert(e) for e in reduced[start : start + size]])
        start += size
    # cse can leave a temporary that the final expressions no longer read: dropped, last first.
    needed = set().union(*(e.free_symbols for entries in outputs for e in entries))
    temporaries = []
    for sym, e in reversed(replacements):
        if rename[sym] in needed:
            expression = convert(e)
            needed |= expression.free_symbols
            temporaries.append((rename[sym], expression))
    return Program(temporaries[::-1], outputs)


def _literal(value: float) -> str:
    """A double as the shortest decimal that reads back as it, with a decimal point."""
    text = repr(float(value))
    return text if any(c in text for c in ".en") else text + ".0"


# The mixins below come before one of SymPy's code printers in each printer's bases: to a
# type checker they are printers themselves, so that super() and the printer's methods resolve.
if TYPE_CHECKING:
    from sympy.printing.codeprinter import CodePrinter as _Printer
else:
    _Printer = object


class _Numbers(_Printer):
    """Prints rationals and floats as double literals (never 1/20000), integers as they are."""

    def _print_Rational(self, expr: sp.Rational) -> str:
        return _literal(int(expr.p) / int(expr.q))

    def _print_Float(self, expr: sp.Float) -> str:
        return _literal(float(expr))

    def _print_Mul(self, expr: sp.Mul) -> str:
        coefficient, rest = expr.as_coeff_Mul()
        if coefficient.is_Integer or rest == 1:
            return super()._print_Mul(expr)
        sign = "-" if coefficient < 0 else ""
        return f"{sign}{self._print(abs(coefficient))}*{self.parenthesize(rest, PRECEDENCE['Mul'])}"

    def _print_Pow(self, expr: sp.Pow) -> str:
        base, exponent = expr.args
        if exponent == 2:
            factor = self.parenthesize(base, PRECEDENCE["Mul"])
            return f"{factor}*{factor}"
        if exponent == -1:
            return "1.0/" + self.parenthesize(base, PRECEDENCE["Pow"])
        return super()._print_Pow(expr)


class _Names(_Printer):
    """Prints the joint variables as the language's q entries and other symbols by name."""

    def __init__(self, q_names: dict[sp.Symbol, str], **settings: object) -> None:
        super().__init__(settings)
        self._q_names = q_names

    def _print_Symbol(self, expr: sp.Symbol) -> str:
        return self._q_names.get(expr, expr.name)


class _C(_Names, _Numbers, C99CodePrinter):
    pass


class _Cpp(_Names, _Numbers, CXX17CodePrinter):
    """C++'s expressions, the sine and cosine of a joint variable from the arrays s and c."""

    def _print_sin(self, expr: sp.sin) -> str:
        return self._trig(expr, "s") or super()._print_sin(expr)

    def _print_cos(self, expr: sp.cos) -> str:
        return self._trig(expr, "c") or super()._print_cos(expr)

    def _trig(self, expr: sp.Function, array: str) -> str | None:
        name = self._q_names.get(expr.args[0])
        return f"{array}{name[1:]}" if name else None


# The sines and cosines of the joint variables, all at once: the reduction by pi/2 in three
# parts (Cody-Waite) and the minimax polynomials of fdlibm's __kernel_sin and __kernel_cos,
# as diffkin's kernel::sincos (cpp/include/diffkin/kernel/sincos.inl) computes them, within 2 ulp.
# Branch-free, so the compiler vectorises the loop; std::sin and std::cos beyond 1e5 rad.
_CPP_SINCOS = """/// s[i] = sin x[i], c[i] = cos x[i] for the N joint variables (within 2 ulp).
template <int N>
inline void sincos(const double* x, double* s, double* c) noexcept {
  bool in_range = true;
  for (int i = 0; i < N; ++i) {
    constexpr double shifter = 6755399441055744.0;  // 1.5 * 2^52: its low bits become k's
    const double shifted = x[i] * 6.36619772367581382433e-01 + shifter;
    const double k = shifted - shifter;
    const double r = ((x[i] - k * 1.57079632673412561417e+00) - k * 6.07710050650619224932e-11) -
                     k * 2.02226624879595063154e-21;
    const double z = r * r;
    const double sin_r = r + r * z * (-1.66666666666666324348e-01 + z * (8.33333333332248946124e-03 +
                         z * (-1.98412698298579493134e-04 + z * (2.75573137070700676789e-06 +
                         z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
    const double cos_r = 1.0 - 0.5 * z + z * z * (4.16666666666666019037e-02 + z * (-1.38888888888741095749e-03 +
                         z * (2.48015872894767294178e-05 + z * (-2.75573143513906633035e-07 +
                         z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
    std::uint64_t quadrant;
    std::memcpy(&quadrant, &shifted, sizeof quadrant);
    const double sin_x = (quadrant & 1) ? cos_r : sin_r, cos_x = (quadrant & 1) ? sin_r : cos_r;
    s[i] = (quadrant & 2) ? -sin_x : sin_x;
    c[i] = ((quadrant + 1) & 2) ? -cos_x : cos_x;
    in_range = in_range && std::abs(x[i]) <= 1e5;
  }
  if (in_range) return;
  for (int i = 0; i < N; ++i) {
    if (!(std::abs(x[i]) <= 1e5)) s[i] = std::sin(x[i]), c[i] = std::cos(x[i]);
  }
}
"""


class _Java(_Names, _Numbers, C99CodePrinter):
    """C's expressions with Java's Math functions."""

    _ns = "Math."


class _Octave(_Names, _Numbers, OctaveCodePrinter):
    pass


class _Wolfram(_Names, MCodePrinter):
    """Exact rationals stay exact (17/40); doubles are machine numbers, 6.1`*^-17."""

    def _print_Float(self, expr: sp.Float) -> str:
        return wolfram_number(float(expr))


def wolfram_number(value: float) -> str:
    """A double as a Wolfram Language machine number: the shortest decimal that reads back
    as it, marked ` (machine precision) and with *^ for a power of ten (6.1e-17 would read
    as 6.1 E - 17)."""
    mantissa, _, exponent = repr(float(value)).partition("e")
    if "." not in mantissa:
        mantissa += "."
    return mantissa + "`" + (f"*^{int(exponent)}" if exponent else "")


def _identifier(name: str) -> str:
    """A name as a C identifier: letters, digits and underscores, not starting with a digit."""
    out = re.sub(r"[^A-Za-z0-9_]", "_", name).strip("_") or "robot"
    return out if not out[0].isdigit() else "robot_" + out


def _camel(name: str) -> str:
    """A name as one word in lowerCamelCase, for the Wolfram Language and Java methods."""
    parts = [p for p in re.split(r"[^A-Za-z0-9]+", name) if p]
    word = parts[0][0].lower() + parts[0][1:] + "".join(p[0].upper() + p[1:] for p in parts[1:])
    return word if not word[0].isdigit() else "robot" + word


@dataclass
class _Spec:
    """What every language's writer needs."""

    name: str
    robot: SymbolicRobot
    frame: str
    order: str
    parameters: list[str]
    header: list[str]

    @property
    def avoid(self) -> list[str]:
        """Names the temporaries must not take."""
        return [*self.parameters, "q", "T", "J"]

    @property
    def fk(self) -> Program:
        return straight_line([self.robot.expressions(None)], self.avoid)

    @property
    def jacobian(self) -> Program:
        return straight_line([self.robot.expressions(self.frame, self.order)], self.avoid)


def generate(robot: SymbolicRobot, lang: str, frame: str = "hybrid", order: str = "wv", name: str | None = None) -> str:
    """The source text of one file, in ``lang`` (one of ``LANGUAGES``: c, cpp, java, octave,
    wolfram), that computes the robot's pose T(q) and its Jacobian in ``frame`` and ``order``.

    ``name`` names the functions (C, C++ namespace, Octave), the Java class and the
    Wolfram Language functions; Java and MATLAB need it to be the file's stem. The
    default is the robot's name. The docs (docs/symbolic.md) show each language's
    functions.

    Raises:
        DiffkinError: unknown_frame, unknown_order; wrong_type for an unknown language or
            a name that is no identifier in it.
    """
    _check(frame, order)
    if lang not in LANGUAGES:
        raise DiffkinError("wrong_type", f"lang: expected one of {', '.join(LANGUAGES)}, got {lang!r}")
    base = name or robot.name
    parameters = list(robot.parameters)
    rows = "(omega, v)" if order == "wv" else "(v, omega)"
    header = [
        f"Generated by diffkin {dk.__version__} (diffkin codegen) from the robot {robot.name!r}: do not edit.",
        f"q: the {robot.dof} joint variables {', '.join(str(s) for s in robot.q)} "
        f"({', '.join(robot.variable_names)}) in rad, m for prismatic ones.",
        f"T: the end-effector pose T_w_e(q), 4 x 4; J_{frame}: the {frame} Jacobian, 6 x {robot.dof}, "
        f"rows {rows} (spec/CONVENTIONS.md of diffkin).",
    ]
    if parameters:
        header.append(f"Parameters kept as symbols, after q: {', '.join(parameters)}.")
    spec = _Spec(base, robot, frame, order, parameters, header)
    return _WRITERS[lang](spec)


def _statements(
    program: Program, output: Callable[[int], str], printer: sp.printing.printer.Printer, declare: str, end: str = ";"
) -> list[str]:
    lines = [f"{declare}{printer.doprint(t)} = {printer.doprint(e)}{end}" for t, e in program.temporaries]
    lines += [f"{output(k)} = {printer.doprint(e)}{end}" for k, e in enumerate(program.outputs[0])]
    return lines


def _comment(lines: Sequence[str], mark: str) -> list[str]:
    return [f"{mark} {line}" for line in lines]


def _write_c(spec: _Spec) -> str:
    n, base = spec.robot.dof, _identifier(spec.name)
    printer = _C({q: f"q[{k}]" for k, q in enumerate(spec.robot.q)})
    extra = "".join(f", double {p}" for p in spec.parameters)
    out = _comment(spec.header, "//") + [
        "// Row-major arrays: T[4 * r + c], J[" + str(n) + " * r + c]. C99.",
        "",
        "#include <math.h>",
        "",
    ]
    out += [f"void {base}_fk(const double q[{n}]{extra}, double T[16]) {{"]
    out += ["  " + s for s in _statements(spec.fk, lambda k: f"T[{k}]", printer, "const double ")] + ["}", ""]
    out += [f"void {base}_jacobian_{spec.frame}(const double q[{n}]{extra}, double J[{6 * n}]) {{"]
    out += ["  " + s for s in _statements(spec.jacobian, lambda k: f"J[{k}]", printer, "const double ")] + ["}", ""]
    return "\n".join(out)


def _write_cpp(spec: _Spec) -> str:
    n, base = spec.robot.dof, _identifier(spec.name)
    printer = _Cpp({q: f"q[{k}]" for k, q in enumerate(spec.robot.q)})
    trig = [f"  double s[{n}], c[{n}];", f"  detail::sincos<{n}>(q.data(), s, c);"]
    extra = "".join(f", double {p}" for p in spec.parameters)
    q_type = f"Eigen::Matrix<double, {n}, 1>"
    out = _comment(spec.header, "//") + [
        "// Fixed-size Eigen matrices: no allocation. C++17, Eigen 3.4.",
        "",
        "#pragma once",
        "",
        "#include <Eigen/Core>",
        "#include <cmath>",
        "#include <cstdint>",
        "#include <cstring>",
        "",
        f"namespace {base} {{",
        "",
        "namespace detail {",
        "",
        *_CPP_SINCOS.splitlines(),
        "",
        "}  // namespace detail",
        "",
        "/// The number of joint variables, the entries of q.",
        f"inline constexpr int kDof = {n};",
        "",
        "/// The end-effector pose T_w_e(q).",
        f"inline void fk(const {q_type}& q{extra}, Eigen::Matrix4d& T) noexcept {{",
    ]
    out += trig + ["  " + s for s in _statements(spec.fk, lambda k: f"T({k // 4}, {k % 4})", printer, "const double ")]
    out += [
        "}",
        "",
        f"/// The {spec.frame} Jacobian J_{spec.frame}(q), rows {'(omega, v)' if spec.order == 'wv' else '(v, omega)'}.",
        f"inline void jacobian_{spec.frame}(const {q_type}& q{extra}, Eigen::Matrix<double, 6, {n}>& J) noexcept {{",
    ]
    out += trig + [
        "  " + s for s in _statements(spec.jacobian, lambda k: f"J({k // n}, {k % n})", printer, "const double ")
    ]
    out += ["}", "", f"}}  // namespace {base}", ""]
    return "\n".join(out)


def _write_java(spec: _Spec) -> str:
    n, name = spec.robot.dof, spec.name
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
        raise DiffkinError("wrong_type", f"name: a Java class name is an identifier (the file's stem), got {name!r}")
    printer = _Java({q: f"q[{k}]" for k, q in enumerate(spec.robot.q)})
    extra = "".join(f", double {p}" for p in spec.parameters)
    args = "".join(f", {p}" for p in spec.parameters)
    method = "jacobian" + spec.frame.capitalize()

    def check(array: str, length: int | str) -> str:
        return (
            f'    if ({array}.length != {length}) throw new IllegalArgumentException("{array}: expected '
            f'" + {length} + " values, got " + {array}.length);'
        )

    out = (
        ["/*"]
        + _comment(spec.header, " *")
        + [
            " * Row-major arrays: T[4 * r + c], J[" + str(n) + " * r + c].",
            " */",
            f"public final class {name} {{",
            "  /** The number of joint variables, the entries of q. */",
            f"  public static final int DOF = {n};",
            "",
            f"  private {name}() {{}}",
            "",
            "  /** Writes the end-effector pose T_w_e(q) into T (16 values, row-major). */",
            f"  public static void fk(double[] q{extra}, double[] T) {{",
            check("q", "DOF"),
            check("T", 16),
        ]
    )
    out += ["    " + s for s in _statements(spec.fk, lambda k: f"T[{k}]", printer, "final double ")]
    out += [
        "  }",
        "",
        f"  /** Writes the {spec.frame} Jacobian into J (6 * DOF values, row-major). */",
        f"  public static void {method}(double[] q{extra}, double[] J) {{",
        check("q", "DOF"),
        check("J", "6 * DOF"),
    ]
    out += ["    " + s for s in _statements(spec.jacobian, lambda k: f"J[{k}]", printer, "final double ")]
    out += [
        "  }",
        "",
        f"  /** The {spec.frame} Jacobian as a new 6 x DOF array. */",
        f"  public static double[][] {method}(double[] q{extra}) {{",
        "    final double[] flat = new double[6 * DOF];",
        f"    {method}(q{args}, flat);",
        "    final double[][] J = new double[6][DOF];",
        "    for (int r = 0; r < 6; ++r) System.arraycopy(flat, r * DOF, J[r], 0, DOF);",
        "    return J;",
        "  }",
        "}",
        "",
    ]
    return "\n".join(out)


def _write_octave(spec: _Spec) -> str:
    n, base = spec.robot.dof, _identifier(spec.name)
    printer = _Octave({q: f"q({k + 1})" for k, q in enumerate(spec.robot.q)})
    extra = "".join(f", {p}" for p in spec.parameters)
    program = straight_line([spec.robot.expressions(spec.frame, spec.order), spec.robot.expressions(None)], spec.avoid)
    jac = f"J_{spec.frame}"
    out = [f"function [{jac}, T] = {base}(q{extra})", "%#codegen"]
    out += _comment(spec.header, "%") + [
        "% Fixed sizes and scalar arithmetic only, for a Simulink MATLAB Function block or MATLAB Coder."
    ]
    out += [
        f"if numel(q) ~= {n}",
        f"  error('{base}: q must have {n} values');",
        "end",
        f"{jac} = zeros(6, {n});",
        "T = zeros(4, 4);",
    ]
    out += [f"{printer.doprint(t)} = {printer.doprint(e)};" for t, e in program.temporaries]
    out += [f"{jac}({k // n + 1}, {k % n + 1}) = {printer.doprint(e)};" for k, e in enumerate(program.outputs[0])]
    out += [f"T({k // 4 + 1}, {k % 4 + 1}) = {printer.doprint(e)};" for k, e in enumerate(program.outputs[1])]
    out += ["end", ""]
    return "\n".join(out)


def _write_wolfram(spec: _Spec) -> str:
    n, base = spec.robot.dof, _camel(spec.name)
    printer = _Wolfram({q: f"q[[{k + 1}]]" for k, q in enumerate(spec.robot.q)})
    params = "".join(f", {p}_?NumericQ" for p in spec.parameters)

    def body(program: Program, rows: int, cols: int) -> list[str]:
        names = ", ".join(printer.doprint(t) for t, _ in program.temporaries)
        # Block, not Module: Mathics3 evaluates it in 0.6 of the time, renaming no symbols per call.
        lines = [f"  Block[{{{names}}},"]
        lines += [f"    {printer.doprint(t)} = {printer.doprint(e)};" for t, e in program.temporaries]
        entries = [printer.doprint(e) for e in program.outputs[0]]
        matrix = ",\n     ".join("{" + ", ".join(entries[r * cols : (r + 1) * cols]) + "}" for r in range(rows))
        return lines + [f"    {{{matrix}}}", "  ]"]

    pattern = f"q_List /; Length[q] == {n} && VectorQ[q, NumericQ]"
    out = ["(* " + line + " *)" for line in spec.header]
    out += (
        [
            f'{base}FK::usage = "{base}FK[q] is the end-effector pose T_w_e(q), 4 x 4.";',
            f'{base}Jacobian{spec.frame.capitalize()}::usage = "{base}Jacobian{spec.frame.capitalize()}[q] is the '
            f'{spec.frame} Jacobian, 6 x {n}.";',
            "",
            f"{base}FK[{pattern}{params}] :=",
        ]
        + body(spec.fk, 4, 4)
        + [""]
    )
    out += [f"{base}Jacobian{spec.frame.capitalize()}[{pattern}{params}] :="] + body(spec.jacobian, 6, n) + [""]
    return "\n".join(out)


_WRITERS: dict[str, Callable[[_Spec], str]] = {
    "c": _write_c,
    "cpp": _write_cpp,
    "java": _write_java,
    "octave": _write_octave,
    "wolfram": _write_wolfram,
}
