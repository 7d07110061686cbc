#!/usr/bin/env python3
"""Runs every `$ command` of the README's ```console blocks and compares what it prints with the
README's lines after it, so that the quoted outputs cannot drift from the build (a test, run by
ctest; docs/architecture.md, Tests).

usage: check_readme.py REPO LOFTSMAN SHARED

The commands run in order in a scratch directory (later ones read what earlier ones wrote), with
./build/bin/loftsman replaced by LOFTSMAN, ../shared by SHARED and tests/ by REPO/tests; those
paths are put back in what they print. stdout and stderr go to one pipe, as on a terminal. A
README line "..." stands for any number of lines. `make` lines are not run; `echo $?` prints the
previous command's exit status. Exits 1 listing each mismatch."""

import os
import re
import subprocess
import sys
import tempfile


def main():
    repo, loftsman, shared = (os.path.abspath(a) for a in sys.argv[1:4])
    text = open(os.path.join(repo, "README.md"), encoding="utf-8").read()
    blocks = re.findall(r"```console\n(.*?)```", text, re.S)
    subs = [("./build/bin/loftsman", loftsman), ("../shared", shared),
            ("tests/", os.path.join(repo, "tests") + "/")]
    bad, count, last = 0, 0, 0
    with tempfile.TemporaryDirectory(prefix="loftsman-readme-") as scratch:
        for block in blocks:
            lines = block.split("\n")
            i = 0
            while i < len(lines):
                if not lines[i].startswith("$ "):
                    i += 1
                    continue
                cmd = lines[i][2:]
                j = i + 1
                want = []
                while j < len(lines) and not lines[j].startswith("$ "):
                    want.append(lines[j])
                    j += 1
                i = j
                while want and want[-1] == "":
                    want.pop()
                if cmd.startswith("make"):
                    continue
                count += 1
                if cmd.strip() == "echo $?":
                    got = [str(last)]
                else:
                    run = cmd
                    for a, b in subs:
                        run = run.replace(a, b)
                    r = subprocess.run(["bash", "-c", run], cwd=scratch, stdout=subprocess.PIPE,
                                       stderr=subprocess.STDOUT, text=True)
                    last = r.returncode
                    out = r.stdout
                    for a, b in reversed(subs):
                        out = out.replace(b, a)
                    got = out.rstrip("\n").split("\n") if out.strip() else []
                if not matches([g.rstrip() for g in got], [w.rstrip() for w in want]):
                    bad += 1
                    print("MISMATCH: $ " + cmd)
                    print("  README:")
                    print("\n".join("    " + w for w in want))
                    print("  printed:")
                    print("\n".join("    " + g for g in got))
    print(f"{count} README commands, {bad} mismatch(es)")
    return 1 if bad else 0


def matches(got, want):
    """got equals want, where a want line '...' stands for any run of lines."""
    if "..." not in want:
        return got == want
    k = want.index("...")
    head, tail = want[:k], want[k + 1:]
    if len(got) < len(head) + len(tail) or got[:len(head)] != head:
        return False
    rest = got[len(head):]
    return any(matches(rest[s:], tail) for s in range(len(rest) - len(tail) + 1)) if tail \
        else True


if __name__ == "__main__":
    sys.exit(main())
