# expect: 3:1 missing required key 'robot' in the task
# schema: rejects
schema: paperhand/task@1
name: corpus
world: {name: origami-table, with: {fold: [C, A]}}
sheet:
  size_mm: [150, 150]
  points: {A: [0, 0], B: [150, 0], C: [150, 150], D: [0, 150], M: {midpoint: [A, B]}}
  markers: {A: orange, B: green, C: yellow, D: purple}
include: ["paperhand:folds.yaml"]
params:
  timeout_s: {type: number, default: 300}
steps:
  - do: valley_fold
    with: {bring: C, onto: A}
    retry: 1
  - do: turning_up
    with: {bring: C, onto: A, holders_leave: true}
success:
  - {coincide: [C, A], within_mm: 5, in_plane: false}
timeout_s: "${timeout_s}"
