#!/usr/bin/python3
"""Fails when a core file opens a namespace other than its module's.

The rule (ARCHITECTURE.md, "Namespaces"): the code of core/<module>/ is in tof::<module> (its
private helpers in tof::<module>::detail or an unnamed namespace). Only the vocabulary every layer
speaks stays in plain tof: the modules in VOCABULARY below. So a file of core/<module>/ may open at
file level
  - namespace tof::<module> or one inside it (tof::<module>::detail, ...);
  - namespace tof, if <module> is one of VOCABULARY;
  - an unnamed namespace (file-local helpers, in .cpp files);
  - any other namespace (another module's, a library's) only to forward-declare types in it:
    a block that holds nothing but `class X;` / `struct X;` (and such blocks nested).
A header holds no `using namespace` at file or namespace level, and no namespace alias to a tof
namespace (no papering over where a name lives).

Usage: check_namespaces.py SOURCE_DIR
"""
import os
import re
import sys

VOCABULARY = {
    "error": "the exception family (tof::Error and its subclasses) and tof::Text",
    "camera": "CameraModel, Intrinsics, Distortion, Rig, ColourCamera: the cameras every layer names",
    "task": "JobControl, CancelToken, ProgressSink: how every long job is cancelled and reports",
}

SUFFIXES = (".h", ".hpp", ".cpp", ".cc", ".inl")

TOKEN = re.compile(r"""
  (?P<ws>\s+)
 |(?P<comment>//[^\n]*|/\*.*?\*/)
 |(?P<raw>R"(?P<delim>[^(\s]*)\(.*?\)(?P=delim)")
 |(?P<str>"(?:\\.|[^"\\\n])*")
 |(?P<num>\.?[0-9](?:[0-9a-zA-Z_.]|'[0-9a-zA-Z]|[eEpP][+-])*)
 |(?P<chr>'(?:\\.|[^'\\\n])+')
 |(?P<pp>^[ \t]*\#(?:\\\n|[^\n])*)
 |(?P<id>[A-Za-z_][A-Za-z0-9_]*)
 |(?P<sep>::|.)
""", re.S | re.X | re.M)


def tokens(text):
    """(value, line) of the code tokens: no whitespace, comments, literals or preprocessor lines."""
    out = []
    for m in TOKEN.finditer(text):
        kind = m.lastgroup
        if kind in ("ws", "comment", "pp"):
            continue
        if kind in ("raw", "delim", "str", "chr", "num"):
            out.append(("0", text.count("\n", 0, m.start()) + 1))
            continue
        out.append((m.group(0), text.count("\n", 0, m.start()) + 1))
    return out


def matching(toks, k):
    depth = 0
    for i in range(k, len(toks)):
        if toks[i][0] == "{":
            depth += 1
        elif toks[i][0] == "}":
            depth -= 1
            if depth == 0:
                return i
    return len(toks) - 1


def namespace_at(toks, i):
    """At toks[i] == 'namespace': (name, index of '{' or None, index after the name)."""
    k = i + 1
    names = []
    while k < len(toks) and (re.match(r"[A-Za-z_]", toks[k][0]) or toks[k][0] == "::"):
        if toks[k][0] not in ("::", "inline"):
            names.append(toks[k][0])
        k += 1
    return "::".join(names), (k if k < len(toks) and toks[k][0] == "{" else None), k


def forward_only(toks, a, b):
    """Does toks[a:b] hold only forward declarations (and namespaces holding only those)?"""
    k = a
    while k < b:
        v = toks[k][0]
        if v in ("class", "struct") and k + 2 < len(toks) and toks[k + 2][0] == ";":
            k += 3
        elif v == "namespace":
            _, brace, _ = namespace_at(toks, k)
            if brace is None:
                return False
            end = matching(toks, brace)
            if not forward_only(toks, brace + 1, end):
                return False
            k = end + 1
        else:
            return False
    return True


def check(rel, text, module):
    problems = []
    toks = tokens(text)
    header = rel.endswith((".h", ".hpp", ".inl"))
    own = f"tof::{module}"
    depth = 0
    i = 0
    while i < len(toks):
        v, line = toks[i]
        if v == "{":
            depth += 1
        elif v == "}":
            depth -= 1
        elif v == "namespace":
            name, brace, after = namespace_at(toks, i)
            if brace is None:
                # an alias: namespace x = y;
                target = []
                k = after + 1 if after < len(toks) and toks[after][0] == "=" else after
                while k < len(toks) and toks[k][0] != ";":
                    target.append(toks[k][0])
                    k += 1
                target = "".join(target).lstrip(":")
                if header and (target == "tof" or target.startswith("tof::")):
                    problems.append(f"{rel}:{line}: a header aliases the namespace {target}; "
                                    f"name it where it is used")
                i = k
                continue
            if depth == 0:
                end = matching(toks, brace)
                allowed = (name == "" or name == own or name.startswith(own + "::")
                           or (name == "tof" and module in VOCABULARY))
                if not allowed and not forward_only(toks, brace + 1, end):
                    why = f"core/{module}/ is in {own}"
                    if name == "tof":
                        why += f" (plain tof is only for the vocabulary modules {', '.join(sorted(VOCABULARY))})"
                    elif name == "tof::detail":
                        why += f" (its helpers in {own}::detail)"
                    problems.append(f"{rel}:{line}: opens namespace {name} for more than forward declarations; {why}")
            depth += 1
            i = brace + 1
            continue
        elif v == "using" and header and i + 1 < len(toks) and toks[i + 1][0] == "namespace":
            # only a using-directive inside a function body (depth counts namespace braces too,
            # so look at what encloses it: a header's function bodies rarely need one at all)
            problems.append(f"{rel}:{line}: a header has `using namespace`; qualify the names instead")
        i += 1
    return problems


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    root = argv[1]
    problems = []
    checked = 0
    for dirpath, _, files in os.walk(os.path.join(root, "core")):
        for name in sorted(files):
            if not name.endswith(SUFFIXES):
                continue
            path = os.path.join(dirpath, name)
            rel = os.path.relpath(path, root)
            parts = rel.split(os.sep)
            if len(parts) < 3:
                continue  # core/CMakeLists.txt and the like: no module
            with open(path, encoding="utf-8", errors="replace") as f:
                problems += check(rel, f.read(), parts[1])
            checked += 1
    for p in problems:
        print("FAIL:", p)
    if not problems:
        print(f"ok: {checked} files of core each open only their module's namespace tof::<module> "
              f"(plain tof only in {', '.join(sorted(VOCABULARY))}), other namespaces only to forward-declare; "
              f"no header has `using namespace` or aliases a tof namespace")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
