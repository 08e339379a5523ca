schema: paperhand/task@1
name: sheet-separation
description: >
  Single-sheet separation of Senoo et al. 2024 (§3.3): the feed finger strokes the top cards
  of a standing stack forward; when the camera sees two or more past x_thd it stops on a stroke
  boundary, pressing the top card, and the return finger strokes the others back until one
  remains; feeding goes on until the top card drops off the stack. Repeated sheet by sheet.
  Physics at 0.5 ms, with card-card contacts acting 0.2 mm apart so that no card passes
  through its neighbour at that step, and impratio 1 (a third cheaper than 10; strokes drag
  the same cards in 18 of 20 friction draws). A damped follower plate (0.2 N) keeps the
  thinning stack against the fingers (docs/sheet-separation.md). The sheets past x_thd are
  counted by the camera from the edge markers, or with `--set sensor=laser` by the laser
  thickness gauge of §6.2 (its beams at x_thd; cards touching read 0.2 mm apart, the contact
  margin).
robot: senoo-hand
params:
  sheets: {type: integer, default: 7}
  cards: {type: integer, default: 20}
  stagger_mm: {type: number, default: 1.0, doc: "card i+1 behind card i; the camera's strip width"}
  sensor: {type: string, default: camera, doc: "camera or laser"}
  x_thd_mm: {type: number, default: 15.0}
  mu0: {type: number, default: 0.35}
  mu_spread: {type: number, default: 0.1}
  mu_distribution: {type: string, default: uniform, doc: "uniform or normal"}
  follower_force_n: {type: number, default: 0.2}
  timeout_s: {type: number, default: 120}
world:
  name: card-stack
  with:
    friction_mu0: "${mu0}"
    friction_spread: "${mu_spread}"
    friction_distribution: "${mu_distribution}"
    stagger_mm: "${stagger_mm}"
    follower_force_n: "${follower_force_n}"
    truth_x_thd_mm: "${x_thd_mm}"
    laser_x_thd_mm: "${x_thd_mm}"
    laser_sep_mm: 58
    timestep_s: 0.0005
    card_contact_margin_mm: 0.2
    impratio: 1
stack:
  size_mm: [91, 55]
  count: "${cards}"
  thickness_mm: 0.2
  mass_g: 1.5
steps:
  - name: separate sheets
    repeat:
      - name: one sheet
        repeat:
          - fallback:
              - name: feed while one sheet at most is past x_thd
                guard:
                  all:
                    - sheets_past: &one_at_most
                        {at_most: 1, sensor: "${sensor}", x_thd_mm: "${x_thd_mm}", sheet_spacing_mm: 0.2, strip_width_mm: "${stagger_mm}"}
                    - not: {top_sheet_separated: &seen {sensor: "${sensor}", sheet_spacing_mm: 0.2, strip_width_mm: "${stagger_mm}", sep_gone_s: 0.25}}
                steps:
                  - do: feed
                    with: {strokes: 1000}
              - check: {top_sheet_separated: *seen}
              - name: return until one remains
                repeat:
                  - do: return
                until: {sheets_past: *one_at_most}
                max_iterations: 200
        until: {top_sheet_separated: *seen}
        max_iterations: 200
    until: {sheets_separated: {at_least: "${sheets}"}}
    max_iterations: 100
success:
  - {sheets_separated: {at_least: "${sheets}"}}
timeout_s: "${timeout_s}"
