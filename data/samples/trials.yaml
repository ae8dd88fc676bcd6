# Trial outcomes of the FGC paper's ceiling-walking experiment (EF-I, ambling gait,
# inverted PMMA surface). Source: the paper, Results: "We conducted 10 experiments on each
# of the two methods. The experimental group that did not use FGC only completed 3
# experiments in full, with the rest failing during the operation, while the experimental
# group that used FGC successfully completed all the experiment tests." (abstract: "3 out
# of 10 trials ... 100% success rate").
# The paper gives counts only: the ORDER of the No FGC outcomes below is not known, and
# the per-trial notes are ours. XYZ_no_1.csv (data/samples/imu) is a No FGC log that ends
# with a detachment transient at ~33 s.
# Format (docs/analysis.md): conditions: list of {name, label, trials: [success|failure |
# {outcome: success|failure, note: text}]}.
description: "FGC paper, inverted surface, ambling gait, 10 trials per condition"
conditions:
  - name: no_fgc
    label: No FGC
    trials:
      - success
      - success
      - success
      - {outcome: failure, note: "failed during the run (paper gives no detail)"}
      - failure
      - failure
      - failure
      - failure
      - failure
      - failure
  - name: fgc
    label: FGC
    trials: [success, success, success, success, success, success, success, success, success, success]
