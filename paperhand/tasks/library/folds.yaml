schema: paperhand/library@1
description: >
  Origami folds of Namiki & Yokosawa 2021 built from their motion primitives. The crease of a
  valley fold is the perpendicular bisector of the two points it brings together; primitives
  derive it from `bring` and `onto`.
macros:
  valley_fold:
    doc: Fold the sheet so that `bring` lands on `onto` (crease = their perpendicular bisector).
    params:
      bring: {type: point}
      onto: {type: point}
      press_force_n: {type: number, default: 3.0}
    steps:
      - do: initial_positioning
        with: {bring: "${bring}", onto: "${onto}"}
      - do: curve_and_insert
        with: {bring: "${bring}", onto: "${onto}"}
      - do: turning_up
        with: {bring: "${bring}", onto: "${onto}"}
      - do: adjust_corners
        with: {bring: "${bring}", onto: "${onto}"}
      - do: apply_fold
        with: {bring: "${bring}", onto: "${onto}", press_force_n: "${press_force_n}"}

  two_valley_folds:
    doc: Two consecutive valley folds, e.g. C onto A, then B onto D on the folded triangle.
    params:
      first_bring: {type: point}
      first_onto: {type: point}
      second_bring: {type: point}
      second_onto: {type: point}
      press_force_n: {type: number, default: 3.0}
    steps:
      - do: valley_fold
        with: {bring: "${first_bring}", onto: "${first_onto}", press_force_n: "${press_force_n}"}
      - do: valley_fold
        with:
          bring: "${second_bring}"
          onto: "${second_onto}"
          press_force_n: "${press_force_n}"

  squash:
    doc: Open the top flap over `onto`, spread it and squash it flat so `bring` lands on `onto`.
    params:
      bring: {type: point}
      onto: {type: point}
      press_force_n: {type: number, default: 2.0}
    steps:
      - do: unfolding
        with: {bring: "${bring}", onto: "${onto}"}
      - do: rubbing_and_inserting
        with: {bring: "${bring}", onto: "${onto}"}
      - do: squashing
        with: {bring: "${bring}", onto: "${onto}", press_force_n: "${press_force_n}"}
      - do: adjust_corners
        with: {bring: "${bring}", onto: "${onto}"}
      - do: apply_fold
        with: {bring: "${bring}", onto: "${onto}", press_force_n: "${press_force_n}"}
