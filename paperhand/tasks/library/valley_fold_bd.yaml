schema: paperhand/task@1
name: valley-fold-bd
description: A valley fold along the other diagonal, A-C, bringing corner B onto corner D.
robot: dual-arm
params:
  timeout_s: {type: number, default: 240}
world:
  name: origami-table
  with: {fold: [B, D]}   # the corners whose ground-truth distance is reported
sheet:
  size_mm: [150, 150]
  points: {A: [0, 0], B: [150, 0], C: [150, 150], D: [0, 150]}
  markers: {A: orange, B: green, C: yellow, D: purple}
include: ["paperhand:folds.yaml"]
steps:
  - do: valley_fold
    with: {bring: B, onto: D}
success:
  - {coincide: [B, D], within_mm: 5, in_plane: false}   # B lies on D, not over it
timeout_s: "${timeout_s}"
