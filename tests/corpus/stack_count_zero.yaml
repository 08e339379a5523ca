# expect: 14:10 stack: count: expected a value greater than 0
# schema: rejects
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
  count: 0
steps:
  - repeat:
      - do: feed
        with: {strokes: 10}
      - check: {sheets_past: {at_most: 1}}
    until: {sheets_separated: {at_least: "${sheets}"}}
    max_iterations: 100
