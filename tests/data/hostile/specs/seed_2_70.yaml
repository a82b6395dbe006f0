name: tiny_mc
description: two very short trials on a tiny map
kind: unicycle_mission
master_seed: 1180591620717411303424  # 2**70
trials: 2
batch_size: 2
scenarios: [../maps/tiny.yaml]
laws: [saturation]
planners: [none]
params:
  duration: 0.3
  extend_duration: false
