schema: paperhand/task@1
name: squash-fold
description: >
  The squash fold of Namiki & Yokosawa 2021 (6.4): two valley folds, then the top flap is
  opened and squashed flat so that B lands on C's side of the square base.
robot: dual-arm
params:
  timeout_s: {type: number, default: 600}   # one valley fold takes about 145 s simulated
world:
  name: origami-table
  with: {fold: [B, A]}   # the corners whose ground-truth distance is reported
sheet:
  size_mm: [150, 150]
  points: {A: [0, 0], B: [150, 0], C: [150, 150], D: [0, 150]}
  markers: {A: orange, B: green, C: yellow, D: purple}
include: ["paperhand:folds.yaml"]
steps:
  - do: two_valley_folds
    with: {first_bring: C, first_onto: A, second_bring: B, second_onto: D}
  - do: squash
    with: {bring: B, onto: A}
success:
  - {coincide: [B, A], within_mm: 20}
timeout_s: "${timeout_s}"
