# Open and close on the default anatomy: the openers (anterior digastric and
# inferior lateral pterygoid) ramp to a plateau and relax; then the closers
# (with the posterior temporalis as retractor) bring the teeth back into
# occlusion and hold them there.
include: jaw_default.yaml
name: open_close
simulation:
  step_s: 0.001             # output sample interval, s
  substeps: 2               # physics substeps per sample
  duration_s: 1.6
  gravity_mm_s2: [0, 0, -9810]
program:
  - {target: digastrics, keyframes: [[0.1, 0.0], [0.3, 1.0], [0.7, 1.0], [0.8, 0.0]]}
  - {target: lateral_pterygoids, keyframes: [[0.1, 0.0], [0.3, 0.4], [0.7, 0.4], [0.8, 0.0]]}
  - {target: closers, keyframes: [[0.8, 0.0], [1.0, 0.08], [1.6, 0.08]]}
  - {target: posterior_temporalis, keyframes: [[0.8, 0.0], [1.0, 0.15], [1.6, 0.15]]}
