name: tiny_mc
description: two very short trials on a tiny map
kind: unicycle_mission
master_seed: 1
trials: 2
batch_size: 2
scenarios: [../maps/tiny.yaml]
laws: [saturation]
planners: [none]
params:
  duration: 0.3
  extend_duration: false
