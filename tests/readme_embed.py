#!/usr/bin/env python3
"""The embedding guide as written: README.md and docs/embedding.md show the
files of examples/ verbatim, and the README's shell block builds and runs them
against an installed sdfmarch.

A fenced code block whose first line is a comment naming a file of examples/
(`// examples/embed.cpp: ...`, `# examples/CMakeLists.txt: ...`) must be that
file, whole and to the byte. The shell block after the line
`<!-- tested: builds the examples against the install -->` is the how-to.

  readme_embed.py check <source dir>
      every shown file is examples/ verbatim, and all of them are shown
  readme_embed.py run <source dir> <build dir> <work dir> <cmake> <c++ compiler>
      writes the shown files (the text of the docs, not examples/) into
      <work>/examples, links <work>/build to the build tree, and runs the shell
      block there, word for word, with HOME=<work>/home and CXX=<compiler>;
      it must build without a warning, render on a packet ISA and write embed.png.
"""
import os
import re
import shutil
import subprocess
import sys

DOCS = ["README.md", "docs/embedding.md"]
NEEDED = ["examples/CMakeLists.txt", "examples/embed.cpp", "examples/snowman.hpp"]
RUN_MARK = "<!-- tested: builds the examples against the install -->"
FILE_TAG = re.compile(r"^(?://|#) (examples/[A-Za-z0-9_./-]+):")


def blocks(text):
    """(line before the block, language, body) of every fenced block."""
    out, lines, i = [], text.split("\n"), 0
    while i < len(lines):
        m = re.match(r"^```(\w*)\s*$", lines[i])
        if m:
            j = i + 1
            while j < len(lines) and lines[j] != "```":
                j += 1
            prev = next((lines[k] for k in range(i - 1, -1, -1) if lines[k].strip()), "")
            out.append((prev, m.group(1), "\n".join(lines[i + 1:j]) + "\n"))
            i = j
        i += 1
    return out


def shown(src):
    files, runs, errors = {}, [], []
    for doc in DOCS:
        path = os.path.join(src, doc)
        if not os.path.exists(path):
            errors.append(f"{doc} is missing")
            continue
        for prev, lang, body in blocks(open(path).read()):
            m = FILE_TAG.match(body)
            if m:
                name = m.group(1)
                if name in files and files[name] != body:
                    errors.append(f"{doc} shows {name} unlike another page does")
                files[name] = body
            if prev.strip() == RUN_MARK:
                runs.append((doc, body))
    for name, body in files.items():
        real = os.path.join(src, name)
        if not os.path.exists(real):
            errors.append(f"the docs show {name}, which does not exist")
        elif open(real).read() != body:
            errors.append(f"the docs' {name} is not {name} verbatim")
    for name in NEEDED:
        if name not in files:
            errors.append(f"no page of {', '.join(DOCS)} shows {name} whole")
    if len(runs) != 1 or runs[0][0] != "README.md":
        errors.append(f"README.md needs exactly one shell block after '{RUN_MARK}' (found {len(runs)})")
    return files, runs, errors


def main():
    mode, src = sys.argv[1], sys.argv[2]
    files, runs, errors = shown(src)
    if errors:
        sys.exit("readme_embed: " + "; ".join(errors))
    if mode == "check":
        print("readme_embed: " + ", ".join(sorted(files)) + " shown verbatim")
        return
    build, work, cmake, cxx = sys.argv[3:7]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "home"))
    for name, body in files.items():
        os.makedirs(os.path.join(work, os.path.dirname(name)), exist_ok=True)
        open(os.path.join(work, name), "w").write(body)
    os.symlink(os.path.abspath(build), os.path.join(work, "build"))
    env = dict(os.environ, HOME=os.path.join(work, "home"), CXX=cxx,
               PATH=os.path.dirname(cmake) + os.pathsep + os.environ.get("PATH", ""))
    env.pop("LD_LIBRARY_PATH", None)
    script = runs[0][1]
    print(script, end="", flush=True)
    p = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", script], cwd=work, env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log = p.stdout
    open(os.path.join(work, "run.log"), "w").write(log)
    if p.returncode != 0:
        sys.exit(log[-6000:] + f"\nreadme_embed: the README's shell block failed (exit {p.returncode}) with CXX={cxx}")
    warnings = [l for l in log.splitlines() if "warning:" in l]
    if warnings:
        sys.exit("\n".join(warnings[:10]) + f"\nreadme_embed: the example builds with warnings with CXX={cxx}")
    line = next((l for l in log.splitlines() if "primary steps per pixel" in l), None)
    if line is None:
        sys.exit(log[-3000:] + "\nreadme_embed: the example printed no statistics line")
    print(line)
    if ", scalar," in line:
        sys.exit("readme_embed: the example rendered on the scalar path, not with its packet kernels")
    if not os.path.getsize(os.path.join(work, "embed.png")):
        sys.exit("readme_embed: the example wrote no embed.png")
    print(f"readme_embed: passed with CXX={cxx}")


if __name__ == "__main__":
    main()
