#!/usr/bin/env python3
"""EQUATIONS.md check (run by tools/test-all).

Fails when
* a required tag (every `limbkit.*` row is checked too, none is required) (seed 000 Eqs 1-20, Tables 4-5; seed 001 Eqs 1-27, Appendix A, Tables 1-7)
  has no row;
* a Rust path in the "implemented by" column names an item that does not exist: its first
  segment must be a top-level module of crates/limbkit/src and its last segment a `fn`,
  `struct`, `enum`, `trait`, `const`, `static`, `type`, `mod` or enum variant defined in that
  module's files;
* a test in the "checked by" column (`file::name`) is not a `fn name` in that file;
* the tag of an implemented row is not found anywhere in the crates' source (doc comments or row ids), so
  `grep -rnw TAG crates/` would land nowhere.

Usage: python3 tools/check_equations.py
"""

import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SRC = os.path.join(ROOT, "crates/limbkit/src")

REQUIRED = (
    [f"seed000.eq{i}" for i in range(1, 21)]
    + ["seed000.table4", "seed000.table5"]
    + [f"seed001.eq{i}" for i in range(1, 28)]
    + ["seed001.appA"]
    + [f"seed001.table{i}" for i in range(1, 8)]
)


def rust_files(top):
    out = []
    for dp, _dn, fn in os.walk(top):
        out += [os.path.join(dp, f) for f in fn if f.endswith(".rs")]
    return out


def module_dir_files(first):
    d = os.path.join(SRC, first)
    files = []
    if os.path.isdir(d):
        files = rust_files(d)
    f = os.path.join(SRC, first + ".rs")
    if os.path.isfile(f):
        files.append(f)
    return files


DEF_RE = r"\b(?:fn|struct|enum|trait|const|static|type|mod)\s+{name}\b|^\s*{name}\s*[({{,]|\bas\s+{name}\b"


def defined(name, files):
    pat = re.compile(DEF_RE.format(name=re.escape(name)), re.M)
    return any(pat.search(open(f, encoding="utf-8").read()) for f in files)


def main():
    path = os.path.join(ROOT, "EQUATIONS.md")
    text = open(path, encoding="utf-8").read()
    problems = []
    rows = {}
    for line in text.splitlines():
        if not (line.startswith("| `seed") or line.startswith("| `limbkit.")):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        tag = cells[0].strip("`")
        rows[tag] = cells
    for tag in REQUIRED:
        if tag not in rows:
            problems.append(f"no row for {tag}")
    all_src = "\n".join(
        open(f, encoding="utf-8").read() for f in rust_files(os.path.join(ROOT, "crates"))
    )
    top = {os.path.splitext(n)[0] for n in os.listdir(SRC)}
    for tag, cells in rows.items():
        if len(cells) < 6:
            problems.append(f"{tag}: expected 7 columns")
            continue
        implemented = not cells[4].startswith("not implemented")
        if implemented and not re.search(re.escape(tag) + r"(?![0-9A-Za-z])", all_src):
            problems.append(f"{tag}: the tag appears nowhere in crates/ (add it to the doc comment)")
        impl, checked = cells[4], cells[5]
        if not impl.startswith("not implemented"):
            for p in re.findall(r"`([A-Za-z_][\w:]*::[\w:]+)`", impl):
                segs = p.split("::")
                if segs[0][:1].isupper():
                    # `Type::item`, the type named in full earlier in the row
                    crate_files = rust_files(SRC)
                    if not (defined(segs[0], crate_files) and defined(segs[-1], crate_files)):
                        problems.append(f"{tag}: `{p}`: no such type and item in the crate")
                    continue
                if segs[0] not in top:
                    problems.append(f"{tag}: `{p}`: no top-level module `{segs[0]}`")
                    continue
                if not defined(segs[-1], module_dir_files(segs[0])):
                    problems.append(f"{tag}: `{p}`: no item `{segs[-1]}` in module `{segs[0]}`")
        for f, name in re.findall(r"`((?:crates/[\w-]+/)?(?:tests|src)/[\w/]+\.rs)::(\w+)`", checked):
            fp = os.path.join(ROOT, f if f.startswith("crates/") else "crates/limbkit/" + f)
            if not os.path.isfile(fp):
                problems.append(f"{tag}: test file {f} does not exist")
            elif not re.search(r"\bfn\s+" + re.escape(name) + r"\b", open(fp, encoding="utf-8").read()):
                problems.append(f"{tag}: no test `{name}` in {f}")
    if problems:
        print("EQUATIONS.md check failed:")
        for p in problems:
            print("  " + p)
        return 1
    print(f"EQUATIONS.md check: {len(rows)} rows, every required tag, function and test found")
    return 0


if __name__ == "__main__":
    sys.exit(main())
