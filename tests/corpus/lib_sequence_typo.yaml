# expect: 13:9 cannot tell what kind of node this is (keys: sequnce)
# schema: rejects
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
      - sequnce:
          - do: turning_up
            with: {bring: "${bring}", onto: "${onto}"}
      - do: apply_fold
        with: {bring: "${bring}", onto: "${onto}", press_force_n: "${force_n}"}
