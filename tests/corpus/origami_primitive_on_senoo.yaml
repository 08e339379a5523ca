# expect: 19:13 primitive 'turning_up' runs on dual-arm, not on this task's robot 'senoo-hand'
# schema: accepts
schema: paperhand/task@1
name: corpus-stack
robot: senoo-hand
params:
  sheets: {type: integer, default: 3}
  mu0: {type: number, default: 0.35}
world:
  name: card-stack
  with: {friction_mu0: "${mu0}", impratio: 1}
stack:
  size_mm: [91, 55]
  count: 20
steps:
  - repeat:
      - do: feed
        with: {strokes: 10}
      - do: turning_up
        with: {bring: C, onto: A}
      - check: {sheets_past: {at_most: 1}}
    until: {sheets_separated: {at_least: "${sheets}"}}
    max_iterations: 100
