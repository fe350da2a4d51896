#!/usr/bin/env python3
"""Check that includes in src/ and include/jawsim/ only point down the layers.

The layer order below is the one place it is written down (the README's
Layout section states it). A file may include headers of its own layer and
of layers below it. A file's layer is its folder under src/; a public header
include/jawsim/X.h belongs to the layer of its concept (PUBLIC). Every
#include "..." (and #include <jawsim/...>) of every C/C++ file is resolved to
a layer; one that points up, names no known header or sits in an unknown
folder is printed as file:line and makes the check fail.

usage: check_layers.py [SOURCE_DIR]   (default: the repository of this script)
"""
import os
import re
import sys

# Bottom to top.
LAYERS = [
    "core",  # math, curves, condylar path maths, CSV, filters, errors
    "forces",  # force laws on plain parameters: Hill, activation, ligaments, boluses
    "mesh",  # meshes: load, validate, mass properties, distance grids, phantom
    "model",  # the model description and everything compiled from it alone
    "collide",  # contact detection and the pose query
    "physics",  # the substep pipeline, the Bullet adapter, the contact solver
    "kinematics",  # forward/inverse kinematics, prescribed motion, articulators
    "control",  # feedback controllers above the simulation
    "output",  # result files, plots, runs and sweeps
    "patient",  # a patient's meshes and landmarks to a model: registration, model directories
    "cli",  # the jawsim command
]

# Public headers (include/jawsim/) by the layer of their concept.
PUBLIC = {
    "error.h": "core",
    "export.h": "core",
    "curve.h": "core",
    "condylar_path.h": "core",
    "muscle.h": "forces",
    "bolus.h": "forces",
    "mesh.h": "mesh",
    "model.h": "model",
    "tmj.h": "model",
    "collide.h": "collide",
    "contact.h": "collide",
    "proximity.h": "collide",
    "sim.h": "physics",
    "kinematics.h": "kinematics",
    "articulate.h": "kinematics",
    "envelope.h": "kinematics",
    "output.h": "output",
    "gltf.h": "output",
    "view.h": "output",
    "study.h": "output",
    "patient.h": "patient",
    "jawsim.h": "cli",
}

SOURCE_EXT = (".c", ".h", ".cpp", ".hpp", ".cc", ".hh")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s*(?:"([^"]+)"|<([^>]+)>)')
RANK = {name: i for i, name in enumerate(LAYERS)}


def target_layer(root, src_file, name, quoted):
    """Layer of an included header, None for a system header, or an error string."""
    parts = name.split("/")
    if parts[0] == "jawsim" and len(parts) == 2:
        if parts[1] in PUBLIC:
            return PUBLIC[parts[1]]
        return "unknown public header include/jawsim/%s" % parts[1]
    if len(parts) >= 2 and parts[0] in RANK:
        if os.path.isfile(os.path.join(root, "src", name)):
            return parts[0]
        return "no such header src/%s" % name
    if not quoted:
        return None  # system or library header
    # "X.h" beside the including file
    here = os.path.dirname(src_file)
    if os.path.isfile(os.path.join(here, name)):
        rel = os.path.relpath(os.path.join(here, name), root).split(os.sep)
        if rel[0] == "include" and rel[1] == "jawsim" and len(rel) == 3:
            return PUBLIC.get(rel[2], "unknown public header include/jawsim/%s" % rel[2])
        if rel[0] == "src" and len(rel) >= 3 and rel[1] in RANK:
            return rel[1]
    return 'cannot resolve "%s" (use "<layer>/file.h" or "jawsim/file.h")' % name


def files(root):
    """(path, layer or error) of every C/C++ file under src/ and include/jawsim/."""
    out = []
    src = os.path.join(root, "src")
    for folder in sorted(os.listdir(src)):
        path = os.path.join(src, folder)
        if not os.path.isdir(path):
            continue
        layer = folder if folder in RANK else None
        for dirpath, _, names in os.walk(path):
            for n in sorted(names):
                if n.endswith(SOURCE_EXT):
                    out.append((os.path.join(dirpath, n), layer, folder))
    pub = os.path.join(root, "include", "jawsim")
    for n in sorted(os.listdir(pub)):
        if n.endswith(SOURCE_EXT):
            out.append((os.path.join(pub, n), PUBLIC.get(n), None))
    return out


def main():
    root = os.path.abspath(
        sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    )
    problems = 0
    checked = 0
    for path, layer, folder in files(root):
        rel = os.path.relpath(path, root)
        if layer is None:
            if folder is not None:
                print("%s: folder src/%s is not a layer of scripts/check_layers.py" % (rel, folder))
            else:
                print("%s: public header without a layer in scripts/check_layers.py" % rel)
            problems += 1
            continue
        checked += 1
        with open(path, encoding="utf-8", errors="replace") as f:
            for lineno, line in enumerate(f, 1):
                m = INCLUDE_RE.match(line)
                if not m:
                    continue
                quoted = m.group(1) is not None
                name = m.group(1) if quoted else m.group(2)
                t = target_layer(root, path, name, quoted)
                if t is None:
                    continue
                inc = '"%s"' % name if quoted else "<%s>" % name
                if t not in RANK:
                    print("%s:%d: #include %s: %s" % (rel, lineno, inc, t))
                    problems += 1
                elif RANK[t] > RANK[layer]:
                    print(
                        "%s:%d: #include %s points up: %s (layer %d) includes %s (layer %d)"
                        % (rel, lineno, inc, layer, RANK[layer], t, RANK[t])
                    )
                    problems += 1
    order = " < ".join(LAYERS)
    if problems:
        print("check_layers: %d problem(s); layers, bottom to top: %s" % (problems, order))
        return 1
    print("check_layers: %d files, every include points down: %s" % (checked, order))
    return 0


if __name__ == "__main__":
    sys.exit(main())
