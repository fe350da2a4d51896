#!/bin/sh
# The virtual articulator on the default anatomy: the five movements of a semi-adjustable
# articulator, a chewing incisal path turned into poses by inverse kinematics, and a
# simulated chewing run replayed from its trace.csv. Each writes poses.csv, gaps.csv,
# interferences.csv, articulator.json and summary.json to out/articulate/<name>/.
# Run from the repository root after building; JAWSIM names the binary.
set -eu
cd "$(dirname "$0")/../.."
JAWSIM="${JAWSIM:-./build/jawsim}"
MODEL=examples/jaw_default.yaml
# protrusion, laterotrusion to each side, opening and retrusion, 1 s each at 1 kHz, on an
# articulator set to 35 degrees condylar inclination, Bennett 10, side shift 0.5 mm
"$JAWSIM" articulate "$MODEL" program --inclination 35 --bennett 10 --side-shift 0.5 \
  -o out/articulate/program
# a recorded-style incisal path (two chewing cycles, 16 mm deep, swinging to the right)
"$JAWSIM" articulate "$MODEL" examples/articulate/chewing_incisal_path.csv \
  -o out/articulate/incisal_path
# simulated motion checked kinematically: jawsim run's own trace
"$JAWSIM" run examples/chew.yaml -o out/articulate/chew_run
"$JAWSIM" articulate "$MODEL" out/articulate/chew_run/trace.csv -o out/articulate/chew_replay
echo "look at: out/articulate/program/articulator.json and interferences.csv"
