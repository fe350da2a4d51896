# Opener strength against the lateral pterygoids' share of the opening, on the default jaw's
# opening task (examples/opening.yaml, 0.8 s): a 2-parameter grid of 3 x 3 runs.
# jawsim sweep examples/sweeps/opener_grid.yaml -o out/opener_grid -j 2
model: ../opening.yaml
sampling: grid
parameters:
  - {path: strength.openers, values: [0.25, 0.5, 1.0]}
  - {path: strength.lateral_pterygoids, range: [0.5, 1.0], steps: 3}
metrics: [max_opening_mm, max_condyle_forward_mm, peak_tmj_force_left_N, peak_tmj_force_right_N]
