# The opener strength that gives a 28 mm inter-incisal opening on the default jaw's opening
# task (examples/opening.yaml, all openers at full activation for 0.8 s), as in a patient
# whose weak openers limit the mouth to 28 mm (Jehn 2021 Sec. 4.3.1 sweeps the same factor).
# From 0.5 (37.3 mm) by NLopt's BOBYQA within [0.05, 1.5].
# jawsim optimize examples/sweeps/fit_opening.yaml -o out/fit_opening
model: ../opening.yaml
algorithm: bobyqa
parameters:
  - {path: strength.openers, start: 0.5, bounds: [0.05, 1.5]}
targets:
  - {metric: max_opening_mm, value: 28.0}
max_evaluations: 40
x_tolerance: 1e-4
