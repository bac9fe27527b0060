#!/usr/bin/env python3
"""Checks the source tree's layering (docs/conventions.md, "The source tree").

    python3 scripts/check_layering.py [SOURCE_DIR]

Every folder of the table below is one library; a file of it may include
the public headers (include/geoloc/...) of the libraries before it in
ORDER, and of no library after it, so the libraries form no cycle. A
private header (a .h in a library's src/) is included only by that
library's own files. Prints each violation as FILE:LINE and exits 1 when
there is one; exits 0 and prints the number of files read otherwise.
"""
import os
import re
import sys

# The one order of the libraries, lowest first: (folder, include prefix).
ORDER = [
    ("util", "geoloc/util/"),
    ("random", "geoloc/random/"),
    ("geometry", "geoloc/geometry/"),
    ("estimator", "geoloc/estimator/"),
    ("scenes", "geoloc/scenes/"),
    ("renderer", "geoloc/renderer/"),
    ("harness/io", "geoloc/harness/io/"),
    ("harness/sources", "geoloc/harness/sources/"),
    ("harness/evaluation", "geoloc/harness/evaluation/"),
    ("harness/montecarlo", "geoloc/harness/montecarlo/"),
    ("harness/outputs", "geoloc/harness/outputs/"),
    ("harness/study", "geoloc/harness/study/"),
    ("harness/dataset", "geoloc/harness/dataset/"),
    ("harness/imaging", "geoloc/harness/imaging/"),
    ("harness/pipeline", "geoloc/harness/pipeline/"),
    ("distributed", "geoloc/distributed/"),
]
# The synthetic core (io to study) must not reach the image tier nor the
# renderer: the executable links it without the image libraries.
SYNTHETIC_CORE = {"harness/io", "harness/sources", "harness/evaluation", "harness/montecarlo",
                  "harness/outputs", "harness/study"}
IMAGE_TIER = {"renderer", "harness/dataset", "harness/imaging", "harness/pipeline"}

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')


def library_of(path):
    """The ORDER index of the library a source path belongs to, or None."""
    best = None
    for i, (folder, _) in enumerate(ORDER):
        if path == folder or path.startswith(folder + "/"):
            if best is None or len(folder) > len(ORDER[best][0]):
                best = i
    return best


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), ".."))
    private = {}  # header basename -> set of libraries that hold it in src/
    sources = []
    for i, (folder, _) in enumerate(ORDER):
        base = os.path.join(root, folder)
        for dirpath, dirnames, filenames in os.walk(base):
            rel_dir = os.path.relpath(dirpath, root)
            if library_of(rel_dir) != i:
                dirnames[:] = []  # a nested library (harness/io under harness) walks itself
                continue
            for name in filenames:
                if not name.endswith((".h", ".cpp")):
                    continue
                rel = os.path.join(rel_dir, name)
                sources.append((i, rel))
                if name.endswith(".h") and "/src" in "/" + rel_dir + "/":
                    private.setdefault(name, set()).add(i)
    violations = []
    for i, rel in sources:
        folder = ORDER[i][0]
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                header = m.group(1)
                for j, (other, prefix) in enumerate(ORDER):
                    if not header.startswith(prefix) or (
                            other == "harness" and header.count("/") > 3):
                        continue
                    if j > i:
                        violations.append(f"{rel}:{n}: {folder} includes {header} of {other}, "
                                          f"which comes after it (docs/conventions.md)")
                    elif folder in SYNTHETIC_CORE and other in IMAGE_TIER:
                        violations.append(f"{rel}:{n}: {folder} (synthetic core) includes "
                                          f"{header} of the image tier")
                base = os.path.basename(header)
                if "/" not in header and base in private and i not in private[base]:
                    violations.append(f"{rel}:{n}: {header} is private to "
                                      f"{', '.join(ORDER[k][0] for k in sorted(private[base]))}")
    for v in violations:
        print(v)
    if violations:
        print(f"check_layering: {len(violations)} violation(s)")
        return 1
    print(f"check_layering: {len(sources)} files, {len(ORDER)} libraries, one way")
    return 0


if __name__ == "__main__":
    sys.exit(main())
