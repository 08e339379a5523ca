# expect: 14:41 unknown parameter '${undeclared}'
# schema: accepts
schema: paperhand/library@1
description: two folds
macros:
  fold_twice:
    doc: turn a corner up and fold it
    params:
      bring: {type: point}
      onto: {type: point}
      force_n: {type: number, default: 3.0}
    steps:
      - do: turning_up
        with: {bring: "${bring}", onto: "${undeclared}"}
      - do: apply_fold
        with: {bring: "${bring}", onto: "${onto}", press_force_n: "${force_n}"}
