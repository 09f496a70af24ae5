"""``kinedyn equations``: the equations of motion in closed form, printed, as LaTeX, numpy or C."""

from __future__ import annotations

from ._common import add_robot_option


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "equations", help="the equations of motion in closed form: K_i, U_i, M, V = C q', G, tau",
        description="Derives the equations of motion by the Lagrangian route (per link: centre-of-mass "
        "velocity, angular velocity, K_i, U_i; then M(q), the Christoffel C(q, q'), V = C q', G(q), tau) "
        "and prints them with the shorthand s2 = sin(q2), c23 = cos(q2 + q3), in the syntax that "
        "`kinedyn check-derivation` reads, or as LaTeX (--latex). --python (numpy, vectorized) and --c (a C99 "
        "header) write the same M, C, V, G, F and tau as code, from the recursive Newton-Euler algorithm "
        "run on symbols (one intermediate value per link quantity: seconds for a 6-axis arm). See "
        "docs/equations.md.")
    add_robot_option(p)
    p.add_argument("--symbols", nargs="+", metavar="NAME",
                   help="parameters kept as symbols, e.g. L1 L2 L3 m1 m2 m3 g (masses m_i, lengths L_i, "
                   "gravity g, payload mass mp, rotor inertia Ir_i, friction fv_i, fc_i), or 'default' for "
                   "every mass, length and g; the others take the robot's values")
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--latex", action="store_true", help="LaTeX (amsmath) for a report or thesis")
    fmt.add_argument("--python", action="store_true",
                     help="a numpy module with M(q), C(q, qd), V, G, F, tau(q, qd, qdd); needs numpy only")
    fmt.add_argument("--c", action="store_true", help="a C99 header of static inline functions (math.h only)")
    p.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of the terminal")
    p.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    p.add_argument("--expanded", action="store_true",
                   help="the expanded normal form (c^2 = 1 - s^2) instead of the readable forms: the same "
                   "values, longer and no faster (the PUMA 560's text is 53 kB against 28 kB); --python and --c "
                   "do not depend on it")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(run=run)


def symbols_arg(values):
    """The --symbols list as lagrange's ``symbols`` (None, "default" or a list of names)."""
    if not values:
        return None
    if values == ["default"]:
        return "default"
    names = []
    for v in values:
        names += [x for x in v.replace(",", " ").split() if x]
    return names


def run(args) -> int:
    import sys
    import time

    from ..symbolic import lagrange
    from ._common import check_outputs, emit, load_robot_warn

    robot = load_robot_warn(args)
    if args.output:
        check_outputs(args, names=("output",))
    start = time.perf_counter()
    loud = not args.quiet and (robot.dof > 3 or args.python or args.c)

    def progress(msg):
        if loud:
            print(f"kinedyn: {time.perf_counter() - start:5.1f} s  {msg}", file=sys.stderr, flush=True)

    stem = "eom"
    if args.output and args.output != "-":
        import re
        from pathlib import Path

        stem = re.sub(r"\W", "_", Path(args.output).stem) or "eom"
        if stem[0].isdigit():
            stem = "eom_" + stem
    if args.python or args.c:  # no closed forms needed: the Newton-Euler program (symbolic/newton_euler.py)
        from ..symbolic import codegen

        progress("the Newton-Euler recursion on symbols")
        code = codegen.generated(robot, symbols_arg(args.symbols))
        progress("numpy code" if args.python else "C code")
        text = codegen.python_source(code) if args.python else codegen.c_source(code, stem)
    else:
        sd = lagrange(robot, symbols_arg(args.symbols), simplify=not args.expanded, progress=progress)
        text = sd.latex() if args.latex else sd.text()
    progress("done")
    if args.output:
        emit(args.output, text, args.force)
        if args.output != "-":
            print(f"wrote {args.output}")
    else:
        print(text, end="")
    return 0
