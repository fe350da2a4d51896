#!/bin/sh
# Collision checking of posed anatomy without simulating: what the default anatomy's mesh
# files hold (jawsim mesh-info), and its contact at rest and opened 10 degrees about the
# condylar axis, per pair and tooth, with FCL's exact distances (jawsim check --exact).
# Writes out/check/*.txt and lower_teeth.json. Run from the repository root after building;
# JAWSIM names the binary.
set -eu
cd "$(dirname "$0")/../.."
JAWSIM="${JAWSIM:-./build/jawsim}"
mkdir -p out/check
for mesh in mandible lower_teeth upper_teeth maxilla fossa_left fossa_right; do
  "$JAWSIM" mesh-info "meshes/$mesh.ply" > "out/check/mesh_$mesh.txt"
done
"$JAWSIM" mesh-info meshes/lower_teeth.ply --json > out/check/lower_teeth.json
"$JAWSIM" check examples/clench.yaml --exact > out/check/rest.txt
"$JAWSIM" check examples/clench.yaml --exact --pose 0,0,0,0,10,0 > out/check/open10.txt
# laterotrusion to the right: turned 3 degrees about z with the right condyle kept near its
# rest (X = 45.4 mm sin 3 deg), Z and alpha solved so that both condyles are on their paths
"$JAWSIM" check examples/clench.yaml --exact --on-paths --pose 2.36,0,0,0,1,-3 \
  > out/check/lateral_right.txt
cat out/check/open10.txt
echo "look at: out/check/ (mesh reports, contact at rest, opened, lateral_right)"
