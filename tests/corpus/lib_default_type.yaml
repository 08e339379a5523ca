# expect: 11:40 default of parameter 'force_n' of macro 'fold_twice': expected a number, found the text 'abc'
# schema: accepts
schema: paperhand/library@1
description: two folds
macros:
  fold_twice:
    doc: turn a corner up and fold it
    params:
      bring: {type: point}
      onto: {type: point}
      force_n: {type: number, default: abc}
    steps:
      - do: turning_up
        with: {bring: "${bring}", onto: "${onto}"}
      - do: apply_fold
        with: {bring: "${bring}", onto: "${onto}", press_force_n: "${force_n}"}
