description: "PRM* roadmap, stop at the first path, simplified (its roadmap grows in a thread of its own, so it is not repeatable from a seed and shows no progress line)"
algorithm: prmstar
time_budget: 300.0
effort: 300000
stop_at_first: true
margin: 0.25
goal_tolerance: 0.05
simplify: true
