#!/usr/bin/env python3
"""Checks the minimum supported Rust version (the workspace's `rust-version`) without the old
toolchain, which cannot be installed here.

What checks the MSRV, and what does not:
- the crates' own code: clippy's `incompatible_msrv` lint (on by default; `.ci/run` denies
  warnings) reads `rust-version` and flags every use of a standard-library item stabilised
  after it. It does not see language features (syntax, const-eval rules), Cargo features or
  lints that an older compiler would reject.
- the dependencies: this script. Every package that the library crates (posekit with all its
  features, posekit-pgo) pull in as a normal or build dependency, as locked in Cargo.lock,
  must declare a `rust-version` no newer than the workspace's. A dependency that declares
  none is listed (it promises nothing) but does not fail the check.

Run from anywhere: `python3 scripts/check-msrv.py`.
"""
import json
import os
import subprocess
import sys

LIBRARIES = ["posekit", "posekit-pgo"]


def version(v):
    """'1.89' or '1.89.0' as a comparable tuple."""
    return tuple(int(p) for p in (v.split(".") + ["0", "0"])[:3])


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    meta = json.loads(
        subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--locked", "--all-features",
             "--filter-platform", "x86_64-unknown-linux-gnu"],
            cwd=root, check=True, capture_output=True, text=True,
        ).stdout
    )
    packages = {p["id"]: p for p in meta["packages"]}
    members = {packages[i]["name"]: i for i in meta["workspace_members"]}
    msrv = {packages[members[name]]["rust_version"] for name in LIBRARIES}
    if len(msrv) != 1 or None in msrv:
        sys.exit(f"the library crates must share one rust-version, found {msrv}")
    msrv = msrv.pop()

    nodes = {n["id"]: n for n in meta["resolve"]["nodes"]}
    seen, stack = set(), [members[name] for name in LIBRARIES]
    while stack:
        node = nodes[stack.pop()]
        for dep in node["deps"]:
            kinds = {k["kind"] for k in dep["dep_kinds"]}
            if kinds & {None, "build"} and dep["pkg"] not in seen:
                seen.add(dep["pkg"])
                stack.append(dep["pkg"])

    too_new, unknown = [], []
    for pid in sorted(seen, key=lambda i: packages[i]["name"]):
        p = packages[pid]
        rv = p.get("rust_version")
        if rv is None:
            unknown.append(f"{p['name']} {p['version']}")
        elif version(rv) > version(msrv):
            too_new.append(f"{p['name']} {p['version']} needs Rust {rv}")
    print(f"MSRV {msrv}: {len(seen)} dependencies of {', '.join(LIBRARIES)} checked; "
          f"{len(unknown)} declare no rust-version ({', '.join(unknown) or 'none'})")
    if too_new:
        sys.exit("dependencies newer than the MSRV:\n  " + "\n  ".join(too_new))


if __name__ == "__main__":
    main()
