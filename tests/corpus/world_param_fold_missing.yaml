# expect: 6:8 missing required key 'fold' in parameters of world 'origami-table'
# schema: accepts
schema: paperhand/task@1
name: corpus-fold
robot: dual-arm
world: {name: origami-table}
sheet:
  size_mm: [150, 150]
  points: {P: [0, 0], Q: [150, 150]}
  markers: {P: orange, Q: green}
include: ["paperhand:folds.yaml"]
steps:
  - do: valley_fold
    with: {bring: Q, onto: P}
