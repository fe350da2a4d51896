# Maximum bite: all closers (posterior temporalis included) ramp to full
# activation with the teeth in contact and hold it. Force probes report the
# occlusal force on each first molar (the lower first molar's contact patches
# within 5 mm of its bite point) besides the total occlusal force.
include: jaw_default.yaml
name: bite_force
simulation:
  step_s: 0.001
  substeps: 2
  duration_s: 0.5
  gravity_mm_s2: [0, 0, -9810]
contact:
  probes:
    - {name: first_molar_right, pair: occlusion, landmark: first_molar_right, radius_mm: 5}
    - {name: first_molar_left, pair: occlusion, landmark: first_molar_left, radius_mm: 5}
program:
  - {target: closers, keyframes: [[0.0, 0.0], [0.25, 1.0], [0.5, 1.0]]}
