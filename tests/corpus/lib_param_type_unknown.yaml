# expect: 9:21 macro 'fold_twice': params.bring.type: expected 'point', 'number', 'integer', 'boolean', 'string' or 'colour'
# schema: rejects
schema: paperhand/library@1
description: two folds
macros:
  fold_twice:
    doc: turn a corner up and fold it
    params:
      bring: {type: pointt}
      onto: {type: point}
      force_n: {type: number, default: 3.0}
    steps:
      - do: turning_up
        with: {bring: "${bring}", onto: "${onto}"}
      - do: apply_fold
        with: {bring: "${bring}", onto: "${onto}", press_force_n: "${force_n}"}
