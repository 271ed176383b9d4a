"""Docstrings document what they take and what they give (after python-control's ``docstrings_test.py``).

Every public callable reachable from ``ccbook.__all__`` (functions, compiled functions through their
``py_func``, classes through their constructor, and the public methods a class defines) has a numpydoc
``Parameters`` section naming every parameter of its signature (``*args`` and ``**kwargs`` as
``*args``/``**kwargs``; a class may list its constructor's arguments under ``Attributes``, as the
records do), no parameter the signature lacks, and a ``Returns`` (or ``Yields``) section when its
body returns a value. A docstring
without a Parameters section that says its arguments "are those of :func:`other`" is checked against
``other``'s docstring (python-control's "See `other` for" rule, made checkable).
"""

import ast
import importlib
import inspect
import re
import textwrap
import warnings

import ccbook

SECTION = re.compile(r"^(\w[\w ]*)\n-{3,}[ \t]*$", re.MULTILINE)
DELEGATE = re.compile(r"are those of\s+:(?:func|meth|class):`~?([\w.]+)`")


def sections(doc):
    """``{title: body}`` of the numpydoc sections of a docstring."""
    doc = inspect.cleandoc(doc or "")
    heads = list(SECTION.finditer(doc))
    ends = [h.start() for h in heads[1:]] + [len(doc)]
    return {h.group(1): doc[h.end() : end] for h, end in zip(heads, ends)}


def entry_names(body):
    """The names of a Parameters-like section: the unindented ``name : type`` (or ``a, b : type``) lines."""
    names = set()
    for line in body.splitlines():
        if line and not line[0].isspace():
            names.update(n.strip() for n in line.split(" : ")[0].split(","))
    return names


def returns_value(fn):
    """Whether the body of ``fn`` (not of functions nested in it) returns something or yields."""
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(fn))).body[0]
    except (OSError, TypeError, SyntaxError):
        return False
    nodes, found = list(ast.iter_child_nodes(tree)), False
    while nodes:
        node = nodes.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
            continue
        if isinstance(node, (ast.Yield, ast.YieldFrom)):
            found = True
        elif isinstance(node, ast.Return) and node.value is not None:
            found = found or not (isinstance(node.value, ast.Constant) and node.value.value is None)
        nodes.extend(ast.iter_child_nodes(node))
    return found


def _resolve(dotted):
    module, _, attr = dotted.rpartition(".")
    return getattr(importlib.import_module(module), attr)


def gaps(qual, fn, doc, *, constructor=False):
    """What the docstring ``doc`` of ``fn`` leaves out, as ``"qual: ..."`` lines."""
    found = []
    parts = sections(doc)
    if "Parameters" not in parts and (match := DELEGATE.search(doc or "")):
        target = _resolve(match.group(1))
        parts = sections(getattr(target, "py_func", target).__doc__)
    titles = ("Parameters", "Other Parameters") + (("Attributes",) if constructor else ())
    documented = set().union(*(entry_names(parts.get(t, "")) for t in titles))
    for p in inspect.signature(fn).parameters.values():
        if p.name in ("self", "cls") or p.name.startswith("_"):
            continue
        star = {p.VAR_POSITIONAL: "*", p.VAR_KEYWORD: "**"}.get(p.kind, "")
        if not {star + p.name, p.name} & documented:
            found.append(f"{qual}: parameter {star}{p.name} not documented")
    signature = inspect.signature(fn).parameters
    if not any(p.kind == p.VAR_KEYWORD for p in signature.values()):
        stale = {n.lstrip("*") for n in entry_names(parts.get("Parameters", ""))} - set(signature)
        found += [f"{qual}: documents {name}, which is not a parameter" for name in sorted(stale)]
    if not constructor and returns_value(fn) and not {"Returns", "Yields"} & parts.keys():
        found.append(f"{qual}: returns a value but has no Returns section")
    return found


def DOCUMENTED(a, *args, b=1, **kwargs):  # noqa: N802 (the self-test's documented function)
    """Something.

    Parameters
    ----------
    a, b : float
        Two numbers.
    *args, **kwargs
        Passed on.

    Returns
    -------
    float
    """
    return a


def _methods(cls):
    """The public methods ``cls`` defines, and those of the parts it was split into.

    A part is a direct base that ccbook defines in another module under no public name (``Case`` is its
    entry points over ``CaseDeclarations``, ``ProblemStore`` and ``CaseHooks``), so splitting a class
    across modules hides none of its methods from the check; a method ``cls`` overrides is its own.
    """
    parts = [
        b
        for b in cls.__bases__
        if b.__module__.startswith("ccbook.")
        and b.__module__ != cls.__module__
        and b.__name__ not in ccbook.__all__
    ]
    seen = set()
    for owner in (cls, *parts):
        for name, member in vars(owner).items():
            member = member.__func__ if isinstance(member, (staticmethod, classmethod)) else member
            if name not in seen and not name.startswith("_") and inspect.isfunction(member):
                seen.add(name)
                yield name, member


def public_callables():
    """``(qualified name, function, docstring, is a constructor)`` of every public callable."""
    for name in ccbook.__all__:
        with warnings.catch_warnings():
            obj = getattr(ccbook, name)
        obj = getattr(obj, "py_func", obj)  # a numba dispatcher: the Python function it compiles
        if getattr(obj, "__name__", name) != name:
            continue  # a deprecated alias (IsmDesign): checked under its own name
        if inspect.isclass(obj) and not issubclass(obj, Exception):
            init = vars(obj).get("__init__")
            yield name, obj, "\n".join(filter(None, [obj.__doc__, getattr(init, "__doc__", None)])), True
            for method_name, method in _methods(obj):
                yield f"{name}.{method_name}", method, method.__doc__, False
        elif inspect.isfunction(obj):
            yield name, obj, obj.__doc__, False


def all_gaps():
    found = []
    for qual, fn, doc, constructor in public_callables():
        found += gaps(qual, fn, doc, constructor=constructor)
    return found


def test_the_check_sees_a_missing_parameter_and_a_missing_returns():
    def undocumented(a, *args, b=1, **kwargs):
        """Something."""
        return a

    assert gaps("f", undocumented, undocumented.__doc__) == [
        "f: parameter a not documented",
        "f: parameter *args not documented",
        "f: parameter b not documented",
        "f: parameter **kwargs not documented",
        "f: returns a value but has no Returns section",
    ]
    assert gaps("f", DOCUMENTED, DOCUMENTED.__doc__) == []
    assert gaps("f", undocumented, DOCUMENTED.__doc__.replace("a, b :", "a, b, c :")) == []  # c: in **kwargs

    def narrow(a, b=1):
        return a

    assert gaps("f", narrow, DOCUMENTED.__doc__) == [
        "f: documents args, which is not a parameter",
        "f: documents kwargs, which is not a parameter",
    ]

    def delegating(a, *args, b=1, **kwargs):
        """Something; the arguments are those of :func:`tests.test_docstrings.DOCUMENTED`."""
        return a

    assert gaps("f", delegating, delegating.__doc__) == []
    assert (
        len(gaps("g", undocumented, "The arguments are those of :func:`ccbook.sim._engine.simulate`.")) == 4
    )


def test_the_check_covers_the_public_face():
    names = {qual for qual, *_ in public_callables()}
    assert {"simulate", "Ellipsoid", "Ellipsoid.contains", "Theorem3Problem.solve", "get_case"} <= names
    # the case protocol's parts, split across modules: the entry points, checks, store and hooks
    assert {"Case.design", "Case.parse", "Case.compiled", "Case.plant", "Case.figure_data"} <= names
    assert len(names) > 150


def test_every_public_callable_documents_its_parameters_and_returns():
    missing = all_gaps()
    assert not missing, "document them (numpydoc):\n" + "\n".join(missing)
