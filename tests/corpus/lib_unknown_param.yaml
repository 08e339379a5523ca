# expect: 14:52 unknown key 'speed_deg' in parameters of 'turning_up'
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
      - do: turning_up
        with: {bring: "${bring}", onto: "${onto}", speed_deg: 30}
      - do: apply_fold
        with: {bring: "${bring}", onto: "${onto}", press_force_n: "${force_n}"}
