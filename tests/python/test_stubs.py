"""The type stubs the build writes (curv/__init__.pyi) name exactly the keyword options of each job's
table, with a type matching the table's kind, and every public function of the package."""
import ast
import os

import pytest

import curv

STUB = os.path.join(os.path.dirname(curv.__file__), "__init__.pyi")

# The keywords each function takes besides its job's option table.
OWN = {
    "estimate": {"surface", "F", "method", "derivatives", "progress"},
    "principal_curvature": {"V", "F", "method", "derivatives", "progress"},
    "segment": {"surface", "F", "method", "curvature", "progress"},
    "render": {"surface", "F", "method", "progress"},
    "generate": set(),
}
JOB = {"estimate": "estimate", "principal_curvature": "estimate", "segment": "segment",
       "render": "render", "generate": "generate"}


@pytest.fixture(scope="module")
def stub_functions():
    tree = ast.parse(open(STUB).read(), STUB)
    return {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}


@pytest.mark.parametrize("function", sorted(JOB))
def test_stub_keywords_are_the_table(stub_functions, function):
    node = stub_functions[function]
    args = node.args.args + node.args.kwonlyargs
    names = [a.arg for a in args]
    assert len(names) == len(set(names)), f"{function}: a keyword twice in the stub"
    rows = curv._curv._option_rows[JOB[function]]
    assert set(names) - OWN[function] == {r[0] for r in rows}
    for a in node.args.kwonlyargs:
        row = next((r for r in rows if r[0] == a.arg), None)
        if row is not None:
            assert ast.unparse(a.annotation) == f"Optional[{row[1]}]", a.arg


def test_stub_covers_the_public_names(stub_functions):
    tree = ast.parse(open(STUB).read(), STUB)
    declared = set(stub_functions) | {n.name for n in tree.body if isinstance(n, ast.ClassDef)}
    declared |= {t.target.id for t in tree.body if isinstance(t, ast.AnnAssign)}
    missing = [n for n in curv.__all__ if n not in declared]
    assert not missing, f"public names without a stub: {missing}"


def test_docstrings_list_every_option():
    for function, job in JOB.items():
        doc = getattr(curv, function).__doc__ if function != "principal_curvature" else \
            curv.estimate.__doc__
        for row in curv._curv._option_rows[job]:
            assert f"    {row[0]} (" in doc, f"{function}: {row[0]} not in its docstring"
