"""The package's modules import each other without a cycle (once report
imported evaluate, which imported report back)."""

import ast
import os

SRC = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "src"))


def _module_imports():
    graph = {}
    for folder, _, files in os.walk(os.path.join(SRC, "minor")):
        for name in files:
            if not name.endswith(".py"):
                continue
            path = os.path.join(folder, name)
            mod = os.path.relpath(path, SRC)[:-3].replace(os.sep, ".")
            mod = mod[:-len(".__init__")] if mod.endswith(".__init__") else mod
            pkg = mod if name == "__init__.py" else mod.rpartition(".")[0]
            deps = set()
            for node in ast.walk(ast.parse(open(path).read())):
                if isinstance(node, ast.Import):
                    deps |= {a.name for a in node.names}
                elif isinstance(node, ast.ImportFrom):
                    base = node.module or ""
                    if node.level:   # relative: from .robot import ...
                        parts = pkg.split(".")[:len(pkg.split(".")) - node.level + 1]
                        base = ".".join(parts + ([base] if base else []))
                    # "from minor import report" imports the module minor.report
                    deps |= {base + "." + a.name for a in node.names} | {base}
            graph[mod] = {d for d in deps if d != mod}
    return {m: {d for d in deps if d in graph} for m, deps in graph.items()}


def test_no_import_cycle():
    graph = _module_imports()
    assert {"minor.report", "minor.evaluate", "minor.scores"} <= set(graph)
    done, path = set(), []

    def visit(mod):
        assert mod not in path, "import cycle: " + " -> ".join(path + [mod])
        if mod in done:
            return
        path.append(mod)
        for dep in sorted(graph[mod]):
            visit(dep)
        path.pop()
        done.add(mod)

    for mod in sorted(graph):
        visit(mod)
    assert "minor.evaluate" not in graph["minor.report"]
