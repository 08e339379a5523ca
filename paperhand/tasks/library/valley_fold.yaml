schema: paperhand/task@1
name: valley-fold
description: >
  The first valley fold of Namiki & Yokosawa 2021: a 15 cm square folded along its diagonal
  B-D so that corner C lands on corner A.
robot: dual-arm
params:
  timeout_s: {type: number, default: 240}
world:
  name: origami-table
  with: {fold: [C, A]}   # the corners whose ground-truth distance is reported
sheet:
  size_mm: [150, 150]
  points: {A: [0, 0], B: [150, 0], C: [150, 150], D: [0, 150]}
  markers: {A: orange, B: green, C: yellow, D: purple}
include: ["paperhand:folds.yaml"]
steps:
  - do: valley_fold
    with: {bring: C, onto: A}
success:
  - {coincide: [C, A], within_mm: 5, in_plane: false}   # C lies on A, not over it
timeout_s: "${timeout_s}"
