"""The .pyi stubs name every public function and class of the package, with the same parameters
(names, order, keyword-only marks) as the code, so that editors complete what exists."""

import ast
import inspect
import os

import tausynth as ts
import tausynth.road


def stub_of(module):
    path = os.path.splitext(module.__file__)[0] + ".pyi"
    assert os.path.exists(path), path
    return ast.parse(open(path).read())


def stub_params(fn):
    a = fn.args
    return ([x.arg for x in a.posonlyargs + a.args], [x.arg for x in a.kwonlyargs], a.vararg.arg if a.vararg else None,
            a.kwarg.arg if a.kwarg else None)


def code_params(fn):
    pos, kw, var, varkw = [], [], None, None
    for p in inspect.signature(fn).parameters.values():
        if p.kind == p.KEYWORD_ONLY:
            kw.append(p.name)
        elif p.kind == p.VAR_POSITIONAL:
            var = p.name
        elif p.kind == p.VAR_KEYWORD:
            varkw = p.name
        else:
            pos.append(p.name)
    return pos, kw, var, varkw


def check_module(module, names):
    tree = stub_of(module)
    funcs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    for name in names:
        obj = getattr(module, name)
        if inspect.isclass(obj):
            assert name in classes, "class %s missing in the stub" % name
            methods = {n.name: n for n in classes[name].body if isinstance(n, ast.FunctionDef)}
            for mname, m in methods.items():
                code = inspect.getattr_static(obj, mname)
                code = code.__func__ if isinstance(code, (classmethod, staticmethod)) else code
                pos, kw, var, varkw = code_params(code)
                spos, skw, svar, svarkw = stub_params(m)
                if mname == "__getattr__":
                    continue
                spos, pos = spos[1:], pos[1:]  # self or cls
                assert (spos, skw, svar, svarkw) == (pos, kw, var, varkw), "%s.%s" % (name, mname)
        elif callable(obj):
            assert name in funcs, "function %s missing in the stub" % name
            assert stub_params(funcs[name]) == code_params(obj), name


def test_package_stub_matches_the_code():
    public = [n for n in ts.__all__ if n not in ("road", "__version__")]
    check_module(ts, public)
    # Every documented attribute of Design is in its stub class.
    tree = stub_of(ts)
    design = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Design")
    stub_attrs = {n.target.id for n in design.body if isinstance(n, ast.AnnAssign)}
    code_attrs = {k for k, v in vars(ts.Design).items() if isinstance(v, property)} | {"plant"}
    assert stub_attrs == code_attrs


def test_road_stub_matches_the_code():
    check_module(tausynth.road, ["Profile", "generate", "fit"])


def test_version_is_the_clis():
    from conftest import run_cli
    out = run_cli("--version").stdout
    assert out.split()[1] == ts.__version__ and ts.versions()["tausynth"] == ts.__version__
