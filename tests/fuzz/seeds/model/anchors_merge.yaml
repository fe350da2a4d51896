include: jaw_default.yaml
defaults: &d {max_force_N: 100, model: linear}
simulation: {duration_s: 0.01, step_s: 0.001, substeps: 2}
strength:
  - {target: closers, factor: 0.5}
program:
  - {target: closers, kind: keyframes, points: [[0, 0], [0.005, 0.3]]}
  - {kind: csv, file: program.csv}
  - {kind: emg, file: emg.csv, cutoff_hz: 10}
boluses:
  - <<: *d
    name: b
