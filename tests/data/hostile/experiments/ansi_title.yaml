figure: "x"
title: "\e[2J\e[31mcleared"
kind: unicycle
map: ../maps/tiny.yaml
defaults: {planner: none, seed: 0, duration: 0.3}
runs:
  - {label: saturation, law: saturation}
claims:
  - {run: all, metric: switches, op: ">=", value: 0, why: "always holds"}
