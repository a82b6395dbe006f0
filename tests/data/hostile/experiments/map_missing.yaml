figure: "x"
title: "tiny hostile experiment"
kind: unicycle
map: ../maps/nowhere.yaml
defaults: {planner: none, seed: 0, duration: 0.3}
runs:
  - {label: saturation, law: saturation}
claims:
  - {run: all, metric: switches, op: ">=", value: 0, why: "always holds"}
