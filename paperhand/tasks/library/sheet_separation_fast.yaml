schema: paperhand/task@1
name: sheet-separation-fast
description: >
  The faster strategy Senoo et al. propose in §6.2, as far as it helped in simulation: the
  trajectory switches with the overlap state. While at most one sheet is past x_thd the feed
  finger makes long strokes (MP amplitude 0.18 rad instead of Table 1's 0.10, with the hand
  pressing the stack 0.5 mm instead of 2.5 mm so that the longer stroke does not press
  harder); on overlap it stops on the next stroke boundary and the return finger makes
  Table 1 strokes until one sheet remains. Card–card contacts act 0.2 mm apart, so that the
  harder strokes cannot push a card through its neighbour; a damped follower plate (0.2 N) keeps
  the thinning stack against the fingers. Written only with the task language.
robot: senoo-hand
params:
  sheets: {type: integer, default: 7}
  mu0: {type: number, default: 0.35}
  mu_spread: {type: number, default: 0.1}
  follower_force_n: {type: number, default: 0.2}
  timeout_s: {type: number, default: 120}
  x_thd_mm: {type: number, default: 12.0}
  feed_mp_amplitude_rad: {type: number, default: 0.18}
  feed_omega_rad_s: {type: number, default: 25.133}
  return_omega_rad_s: {type: number, default: 25.133}
  press_depth_mm: {type: number, default: 0.5}
  card_contact_margin_mm: {type: number, default: 0.2}
  finish_stroke_on_overlap: {type: boolean, default: true}
world:
  name: card-stack
  with:
    friction_mu0: "${mu0}"
    friction_spread: "${mu_spread}"
    friction_distribution: uniform
    follower_force_n: "${follower_force_n}"
    truth_x_thd_mm: "${x_thd_mm}"
    press_depth_mm: "${press_depth_mm}"
    card_contact_margin_mm: "${card_contact_margin_mm}"
    impratio: 1
stack:
  size_mm: [91, 55]
  count: 20
  thickness_mm: 0.2
  mass_g: 1.5
steps:
  - name: separate sheets
    repeat:
      - name: one sheet
        repeat:
          - fallback:
              - name: long strokes while one sheet at most is past x_thd
                guard:
                  all:
                    - {sheets_past: {at_most: 1, x_thd_mm: "${x_thd_mm}"}}
                    - {not: top_sheet_separated}
                steps:
                  - do: feed
                    with:
                      strokes: 1000
                      mp_amplitude_rad: "${feed_mp_amplitude_rad}"
                      omega_rad_s: "${feed_omega_rad_s}"
                      finish_stroke: "${finish_stroke_on_overlap}"
              - check: top_sheet_separated
              - name: return until one remains
                repeat:
                  - do: return
                    with: {omega_rad_s: "${return_omega_rad_s}"}
                until: {sheets_past: {at_most: 1, x_thd_mm: "${x_thd_mm}"}}
                max_iterations: 200
        until: top_sheet_separated
        max_iterations: 200
    until: {sheets_separated: {at_least: "${sheets}"}}
    max_iterations: 100
success:
  - {sheets_separated: {at_least: "${sheets}"}}
timeout_s: "${timeout_s}"
