# expect: 16:46 argument 'press_force_n' of macro 'valley_fold': expected a number, found the boolean true
# schema: rejects
schema: paperhand/task@1
name: corpus
robot: dual-arm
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
    with: {bring: C, onto: A, press_force_n: true}
    retry: 1
  - do: turning_up
    with: {bring: C, onto: A, holders_leave: true}
success:
  - {coincide: [C, A], within_mm: 5, in_plane: false}
timeout_s: "${timeout_s}"
