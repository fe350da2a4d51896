# Clench: all closers ramp to full activation with the teeth in contact and
# hold it (posterior temporalis included, so the jaw stays retruded).
include: jaw_default.yaml
name: clench
simulation:
  step_s: 0.001
  substeps: 2
  duration_s: 0.6
  gravity_mm_s2: [0, 0, -9810]
program:
  - {target: closers, keyframes: [[0.0, 0.0], [0.3, 1.0], [0.6, 1.0]]}
