# expect: 11:47 unknown key 'frction' in parameters of world 'card-stack'
# schema: rejects
schema: paperhand/task@1
name: corpus-stack
robot: senoo-hand
params:
  sheets: {type: integer, default: 3}
  mu0: {type: number, default: 0.35}
world:
  name: card-stack
  with: {friction_mu0: "${mu0}", impratio: 1, frction: 2}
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
