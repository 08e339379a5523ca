schema: paperhand/task@1
name: two-valley-folds
description: >
  Two consecutive valley folds (Namiki & Yokosawa 2021, 6.3): C onto A along the diagonal,
  then B onto D on the folded triangle.
robot: dual-arm
params:
  timeout_s: {type: number, default: 480}   # one valley fold takes about 145 s simulated
world:
  name: origami-table
  with: {fold: [B, D]}   # the corners whose ground-truth distance is reported
sheet:
  size_mm: [150, 150]
  points: {A: [0, 0], B: [150, 0], C: [150, 150], D: [0, 150]}
  markers: {A: orange, B: green, C: yellow, D: purple}
include: ["paperhand:folds.yaml"]
steps:
  - do: two_valley_folds
    with: {first_bring: C, first_onto: A, second_bring: B, second_onto: D}
success:
  - {coincide: [B, D], within_mm: 15}
timeout_s: "${timeout_s}"
