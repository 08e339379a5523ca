# expect: 8:8 parameters of world 'card-stack': friction_mu0: expected a number, found the boolean true
# schema: accepts
schema: paperhand/task@1
name: corpus-stack
robot: senoo-hand
params:
  sheets: {type: integer, default: 3}
  mu0: {type: boolean, default: true}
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
      - check: {sheets_past: {at_most: 1}}
    until: {sheets_separated: {at_least: "${sheets}"}}
    max_iterations: 100
