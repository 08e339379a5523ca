schema: paperhand/task@1
name: sheet-separation-fast
description: >
  The faster routine Senoo et al. propose in §6.2: the overlap is judged continuously during
  the stroke (the guard checks the count every 5 ms tick), a long stroke is kept while one
  sheet at most is past x_thd (Table 1's feed with the IP amplitude raised from 0.30 to
  `feed_ip_amplitude_rad`: the tip slides about a third of a card along the face), and when a
  second sheet passes x_thd the stroke is left at once for the early return to its boundary
  (`finish_stroke: false`), the return finger making Table 1 strokes until one sheet remains.
  A sheet past x_sep is leaving (it drops off) and is not an overlap with the one behind it:
  returning then pressed the next sheet, by then the top one with nothing in front of its
  edge, and the return tip could hook that edge and lever cards off the face. (With `sensor:
  laser` the leaving sheet is the one the x_sep laser sees, by its distance step.)
  Physics as in sheet-separation. Sheets past x_thd are counted by the camera (edge markers)
  or with `--set sensor=laser` by the laser thickness gauge. Written only with the task
  language.
robot: senoo-hand
params:
  sheets: {type: integer, default: 7}
  cards: {type: integer, default: 20}
  stagger_mm: {type: number, default: 1.0, doc: "card i+1 behind card i; the camera's strip width"}
  sensor: {type: string, default: camera, doc: "camera or laser"}
  markers: {type: boolean, default: true}
  mu0: {type: number, default: 0.35}
  mu_spread: {type: number, default: 0.1}
  mu_distribution: {type: string, default: uniform, doc: "uniform or normal"}
  follower_force_n: {type: number, default: 0.2}
  timeout_s: {type: number, default: 120}
  x_thd_mm: {type: number, default: 15.0}
  x_sep_mm: {type: number, default: 55.0, doc: "a sheet past this is leaving: it drops off"}
  feed_ip_amplitude_rad: {type: number, default: 0.45}
  finish_stroke_on_overlap: {type: boolean, default: false}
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
    markers: "${markers}"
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
              - name: long strokes while one sheet at most is past x_thd, besides one leaving
                guard:
                  all:
                    - any: &no_overlap
                        - sheets_past: {at_most: 1, sensor: "${sensor}", x_thd_mm: "${x_thd_mm}", sheet_spacing_mm: 0.2, strip_width_mm: "${stagger_mm}"}
                        - all:
                            - sheets_past: {at_least: 1, at_most: 1, sensor: "${sensor}", x_thd_mm: "${x_sep_mm}", laser_step: laser_sep, sheet_spacing_mm: 0.2, strip_width_mm: "${stagger_mm}"}
                            - sheets_past: {at_most: 2, sensor: "${sensor}", x_thd_mm: "${x_thd_mm}", sheet_spacing_mm: 0.2, strip_width_mm: "${stagger_mm}"}
                    - not: {top_sheet_separated: &seen {sensor: "${sensor}", x_sep_mm: "${x_sep_mm}", sheet_spacing_mm: 0.2, gone_margin_mm: 10, strip_width_mm: "${stagger_mm}"}}
                steps:
                  - do: feed
                    with:
                      strokes: 1000
                      ip_amplitude_rad: "${feed_ip_amplitude_rad}"
                      finish_stroke: "${finish_stroke_on_overlap}"
              - check: {top_sheet_separated: *seen}
              - name: return until one remains
                repeat:
                  - do: return
                until: {any: *no_overlap}
                max_iterations: 200
        until: {top_sheet_separated: *seen}
        max_iterations: 200
    until: {sheets_separated: {at_least: "${sheets}"}}
    max_iterations: 100
success:
  - {sheets_separated: {at_least: "${sheets}"}}
timeout_s: "${timeout_s}"
