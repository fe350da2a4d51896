#!/bin/sh
# The Posselt envelope of border movements (Jehn 2021 Sec. 5.1.2, Fig. 5.2): the default
# anatomy with tooth contact bounding the upper border, the same without teeth (the
# kinematic bounds of Table 5.1 alone), and the kinematic model of the thesis itself (its
# ArtiSynth incisal point, slope group CG), which draws Fig. 5.2.
# Writes out/envelope/{teeth,kinematic,jehn2021}/ (sagittal.csv, frontal.csv, envelope.svg,
# envelope.json). Run from the repository root after building; JAWSIM names the binary.
set -eu
cd "$(dirname "$0")/../.."
JAWSIM="${JAWSIM:-./build/jawsim}"
"$JAWSIM" envelope examples/jaw_default.yaml -o out/envelope/teeth
"$JAWSIM" envelope examples/jaw_default.yaml -o out/envelope/kinematic --no-teeth
"$JAWSIM" envelope --jehn -o out/envelope/jehn2021
echo "look at: out/envelope/teeth/envelope.svg (and kinematic/, jehn2021/)"
