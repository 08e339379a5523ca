# expect: 6:15 world 'origami-table': parameter 'fold' defaults to [C, A], but the sheet has no points 'C' or 'A'
# schema: accepts
schema: paperhand/task@1
name: corpus-pq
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
