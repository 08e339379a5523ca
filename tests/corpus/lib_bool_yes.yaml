# expect: 16:95 parameters of 'apply_fold': anchor_first: expected a boolean (true or false), found the text 'yes'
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
        with: {bring: "${bring}", onto: "${onto}"}
      - do: apply_fold
        with: {bring: "${bring}", onto: "${onto}", press_force_n: "${force_n}", anchor_first: yes}
