# Hostile and careless inputs, run by tests/test_hostile_corpus.py (one parametrised test).
#
# Each case: id, category, args (the navstack command line, run as a subprocess with the
# working directory in a fresh copy of this folder; {tmp} is an empty scratch folder),
# expect (the exit code), fragment (a piece of the output that must appear; the one-line
# error for exit code 2), and optionally: forbid (text that must not appear, e.g. a raw ESC),
# lock (a database another process holds locked while the case runs), generate (a file the
# test writes first: big_map, a 6 MiB map).
- id: map-dup_top_key
  category: map
  args:
  - check
  - maps/dup_top_key.yaml
  expect: 2
  fragment: duplicate key 'robot_radius' on lines 4 and 9
- id: map-dup_nested_key
  category: map
  args:
  - check
  - maps/dup_nested_key.yaml
  expect: 2
  fragment: duplicate key 'low' on lines 4 and 6
- id: map-dup_obstacle_key
  category: map
  args:
  - check
  - maps/dup_obstacle_key.yaml
  expect: 2
  fragment: duplicate key 'radius'
- id: map-dup_in_unplanned
  category: map
  args:
  - check
  - maps/dup_in_unplanned.yaml
  expect: 2
  fragment: duplicate key 'center' on lines 12 and 13
- id: map-nan_center
  category: map
  args:
  - check
  - maps/nan_center.yaml
  expect: 2
  fragment: obstacles[0].center
- id: map-huge_center
  category: map
  args:
  - check
  - maps/huge_center.yaml
  expect: 2
  fragment: between -1e6 and 1e6
- id: map-bowtie
  category: map
  args:
  - check
  - maps/bowtie.yaml
  expect: 2
  fragment: not simple
- id: map-start_inside
  category: map
  args:
  - check
  - maps/start_inside.yaml
  expect: 2
  fragment: start.position
- id: map-goal_1e308
  category: map
  args:
  - check
  - maps/goal_1e308.yaml
  expect: 2
  fragment: goal
- id: map-empty
  category: map
  args:
  - check
  - maps/empty.yaml
  expect: 2
  fragment: empty
- id: map-binary
  category: map
  args:
  - check
  - maps/binary.yaml
  expect: 2
  fragment: ''
- id: map-python_tag
  category: map
  args:
  - check
  - maps/python_tag.yaml
  expect: 2
  fragment: ''
- id: map-typo_key
  category: map
  args:
  - check
  - maps/typo_key.yaml
  expect: 2
  fragment: did you mean 'robot_radius'
- id: map-ansi_name
  category: map
  args:
  - check
  - maps/ansi_name.yaml
  expect: 2
  fragment: printable characters only
- id: map-control_id
  category: map
  args:
  - check
  - maps/control_id.yaml
  expect: 2
  fragment: printable characters only
- id: map-long_name
  category: map
  args:
  - check
  - maps/long_name.yaml
  expect: 2
  fragment: at most 200 characters
- id: map-robot_too_big
  category: map
  args:
  - check
  - maps/robot_too_big.yaml
  expect: 2
  fragment: does not fit in the bounds
- id: map-nan_velocity
  category: map
  args:
  - check
  - maps/nan_velocity.yaml
  expect: 2
  fragment: velocity
- id: map-unplanned_on_start
  category: map
  args:
  - check
  - maps/unplanned_on_start.yaml
  expect: 2
  fragment: start.position
- id: map-huge_integer
  category: map
  args:
  - check
  - maps/huge_integer.yaml
  expect: 2
  fragment: Exceeds the limit
- id: map-bom-valid
  category: map
  args:
  - check
  - maps/bom.yaml
  expect: 0
  fragment: ok
- id: map-missing-file
  category: map
  args:
  - check
  - maps/nowhere.yaml
  expect: 2
  fragment: file not found
- id: map-run-nan-center
  category: map
  args:
  - run
  - maps/nan_center.yaml
  - --no-plan
  - --duration
  - '0.2'
  expect: 2
  fragment: obstacles[0].center
- id: map-run-huge-box
  category: map
  args:
  - run
  - maps/huge_box.yaml
  - --duration
  - '0.2'
  expect: 2
  fragment: between -1e6 and 1e6
- id: map-run-3d-as-unicycle
  category: map
  args:
  - run
  - maps/three_d.yaml
  - --robot
  - unicycle
  - --no-plan
  expect: 2
  fragment: the unicycle needs a 2-D map
- id: map-big-generated
  category: map
  args:
  - check
  - '{tmp}/big.yaml'
  expect: 2
  fragment: at most 4 MiB per map
  generate: big_map
- id: preset-dup_key
  category: preset
  args:
  - plan
  - maps/tiny.yaml
  - --planner
  - presets/dup_key.yaml
  expect: 2
  fragment: duplicate key 'time_budget' on lines 5 and 10
- id: preset-nan_budget
  category: preset
  args:
  - plan
  - maps/tiny.yaml
  - --planner
  - presets/nan_budget.yaml
  expect: 2
  fragment: time_budget
- id: preset-negative_budget
  category: preset
  args:
  - plan
  - maps/tiny.yaml
  - --planner
  - presets/negative_budget.yaml
  expect: 2
  fragment: time_budget
- id: preset-huge_budget
  category: preset
  args:
  - plan
  - maps/tiny.yaml
  - --planner
  - presets/huge_budget.yaml
  expect: 2
  fragment: time_budget
- id: preset-unknown_algorithm
  category: preset
  args:
  - plan
  - maps/tiny.yaml
  - --planner
  - presets/unknown_algorithm.yaml
  expect: 2
  fragment: algorithm
- id: preset-typo_key
  category: preset
  args:
  - plan
  - maps/tiny.yaml
  - --planner
  - presets/typo_key.yaml
  expect: 2
  fragment: did you mean 'goal_bias'
- id: preset-goal_bias_2
  category: preset
  args:
  - plan
  - maps/tiny.yaml
  - --planner
  - presets/goal_bias_2.yaml
  expect: 2
  fragment: goal_bias
- id: preset-unknown-name
  category: preset
  args:
  - plan
  - maps/tiny.yaml
  - --planner
  - rrrt
  expect: 2
  fragment: did you mean
- id: preset-valid
  category: preset
  args:
  - plan
  - maps/tiny.yaml
  - --planner
  - presets/fast.yaml
  expect: 0
  fragment: exact
- id: spec-dup_key
  category: spec
  args:
  - montecarlo
  - specs/dup_key.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: duplicate key 'master_seed' on lines 4 and 13
- id: spec-dup_param
  category: spec
  args:
  - montecarlo
  - specs/dup_param.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: duplicate key 'duration' on lines 11 and 13
- id: spec-seed_2_70
  category: spec
  args:
  - montecarlo
  - specs/seed_2_70.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: 'master_seed: expected a whole number <= 9223372036854775807'
- id: spec-seed_negative
  category: spec
  args:
  - montecarlo
  - specs/seed_negative.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: master_seed
- id: spec-trials_1e9
  category: spec
  args:
  - montecarlo
  - specs/trials_1e9.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: 'trials: expected a whole number'
- id: spec-trials_billion
  category: spec
  args:
  - montecarlo
  - specs/trials_billion.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: 'trials: expected a whole number <= 1000000'
- id: spec-trials_times_cells
  category: spec
  args:
  - montecarlo
  - specs/trials_times_cells.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: at most 1000000 trials per spec
- id: spec-unknown_kind
  category: spec
  args:
  - montecarlo
  - specs/unknown_kind.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: did you mean 'unicycle_mission'
- id: spec-unknown_law
  category: spec
  args:
  - montecarlo
  - specs/unknown_law.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: did you mean 'saturation'
- id: spec-scenario_missing
  category: spec
  args:
  - montecarlo
  - specs/scenario_missing.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: nowhere.yaml
- id: spec-scenario_bad_map
  category: spec
  args:
  - montecarlo
  - specs/scenario_bad_map.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: obstacles[0].center
- id: spec-name_long
  category: spec
  args:
  - montecarlo
  - specs/name_long.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: at most 100
- id: spec-param_typo
  category: spec
  args:
  - montecarlo
  - specs/param_typo.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: did you mean 'duration'
- id: spec-override_negative
  category: spec
  args:
  - montecarlo
  - specs/override_negative.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: overrides
- id: spec-python_tag
  category: spec
  args:
  - montecarlo
  - specs/python_tag.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: ''
- id: spec-valid
  category: spec
  args:
  - montecarlo
  - specs/tiny.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --no-progress
  expect: 0
  fragment: ran 2 trial(s)
- id: experiment-dup_key
  category: experiment
  args:
  - experiment
  - experiments/dup_key.yaml
  - --out
  - '{tmp}/e'
  - --no-figures
  expect: 2
  fragment: duplicate key 'title' on lines 2 and 10
- id: experiment-dup_run_key
  category: experiment
  args:
  - experiment
  - experiments/dup_run_key.yaml
  - --out
  - '{tmp}/e'
  - --no-figures
  expect: 2
  fragment: duplicate key 'law'
- id: experiment-unknown_kind
  category: experiment
  args:
  - experiment
  - experiments/unknown_kind.yaml
  - --out
  - '{tmp}/e'
  - --no-figures
  expect: 2
  fragment: kind
- id: experiment-map_missing
  category: experiment
  args:
  - experiment
  - experiments/map_missing.yaml
  - --out
  - '{tmp}/e'
  - --no-figures
  expect: 2
  fragment: nowhere.yaml
- id: experiment-bad_op
  category: experiment
  args:
  - experiment
  - experiments/bad_op.yaml
  - --out
  - '{tmp}/e'
  - --no-figures
  expect: 2
  fragment: op
- id: experiment-junk
  category: experiment
  args:
  - experiment
  - experiments/junk.yaml
  - --out
  - '{tmp}/e'
  - --no-figures
  expect: 2
  fragment: not valid YAML
- id: experiment-valid
  category: experiment
  args:
  - experiment
  - experiments/tiny.yaml
  - --out
  - '{tmp}/e'
  - --no-figures
  expect: 0
  fragment: ok
- id: experiment-ansi-title
  category: experiment
  args:
  - experiment
  - experiments/ansi_title.yaml
  - --out
  - '{tmp}/e'
  - --no-figures
  expect: 0
  fragment: \x1b[2J
  forbid: "\e"
- id: db-report-corrupted
  category: database
  args:
  - report
  - db/corrupted.sqlite
  - --out
  - '{tmp}/rep'
  - --no-figures
  expect: 2
  fragment: the results database is corrupted
- id: db-report-truncated
  category: database
  args:
  - report
  - db/truncated.sqlite
  - --out
  - '{tmp}/rep'
  - --no-figures
  expect: 2
  fragment: results database
- id: db-report-not_a_db
  category: database
  args:
  - report
  - db/not_a_db.sqlite
  - --out
  - '{tmp}/rep'
  - --no-figures
  expect: 2
  fragment: not a usable results database
- id: db-report-foreign
  category: database
  args:
  - report
  - db/foreign.sqlite
  - --out
  - '{tmp}/rep'
  - --no-figures
  expect: 2
  fragment: not a results database (no table specs, trials)
- id: db-report-folder
  category: database
  args:
  - report
  - db/folder.sqlite
  - --out
  - '{tmp}/rep'
  - --no-figures
  expect: 2
  fragment: is a folder
- id: db-montecarlo-corrupted
  category: database
  args:
  - montecarlo
  - specs/tiny.yaml
  - --db
  - db/corrupted.sqlite
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: the results database is corrupted
- id: db-montecarlo-foreign
  category: database
  args:
  - montecarlo
  - specs/tiny.yaml
  - --db
  - db/foreign.sqlite
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: not a results database
- id: db-montecarlo-folder
  category: database
  args:
  - montecarlo
  - specs/tiny.yaml
  - --db
  - db/folder.sqlite
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: is a folder
- id: db-report-missing
  category: database
  args:
  - report
  - db/nowhere.sqlite
  - --out
  - '{tmp}/rep'
  expect: 2
  fragment: no such results database
- id: db-report-valid
  category: database
  args:
  - report
  - db/valid.sqlite
  - --out
  - '{tmp}/rep'
  - --no-figures
  expect: 0
  fragment: wrote
- id: db-montecarlo-locked
  category: database
  args:
  - montecarlo
  - specs/tiny.yaml
  - --db
  - db/valid.sqlite
  - --workers
  - '0'
  - --no-progress
  expect: 2
  fragment: in use by another navstack montecarlo run
  lock: db/valid.sqlite
- id: db-montecarlo-resume-valid
  category: database
  args:
  - montecarlo
  - specs/tiny.yaml
  - --db
  - db/valid.sqlite
  - --workers
  - '0'
  - --no-progress
  expect: 0
  fragment: 2 already stored
- id: cli-run-out-file
  category: cli
  args:
  - run
  - maps/tiny.yaml
  - --no-plan
  - --duration
  - '0.2'
  - --out
  - maps/tiny.yaml
  expect: 2
  fragment: exists and is not a folder
- id: cli-run-out-empty
  category: cli
  args:
  - run
  - maps/tiny.yaml
  - --no-plan
  - --out
  - ''
  expect: 2
  fragment: expected a path, got an empty string
- id: cli-run-out-under-file
  category: cli
  args:
  - run
  - maps/tiny.yaml
  - --no-plan
  - --out
  - maps/tiny.yaml/sub
  expect: 2
  fragment: is a file, so no folder can be created under it
- id: cli-run-out-unwritable
  category: cli
  args:
  - run
  - maps/tiny.yaml
  - --no-plan
  - --out
  - /proc/navstack-out
  expect: 2
  fragment: cannot write in /proc
- id: cli-plan-out-file
  category: cli
  args:
  - plan
  - maps/tiny.yaml
  - --out
  - maps/tiny.yaml
  expect: 2
  fragment: exists and is not a folder
- id: cli-teleop-out-file
  category: cli
  args:
  - teleop
  - maps/tiny.yaml
  - --script
  - keys/short.keys
  - --out
  - maps/tiny.yaml
  expect: 2
  fragment: exists and is not a folder
- id: cli-experiment-out-file
  category: cli
  args:
  - experiment
  - experiments/tiny.yaml
  - --out
  - maps/tiny.yaml
  expect: 2
  fragment: exists and is not a folder
- id: cli-report-csv-folder
  category: cli
  args:
  - report
  - db/valid.sqlite
  - --out
  - '{tmp}/rep'
  - --csv
  - maps
  expect: 2
  fragment: '--csv maps: is a folder'
- id: cli-montecarlo-report-file
  category: cli
  args:
  - montecarlo
  - specs/tiny.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '0'
  - --report
  - maps/tiny.yaml
  expect: 2
  fragment: '--report maps/tiny.yaml: exists and is not a folder'
- id: cli-montecarlo-db-folder
  category: cli
  args:
  - montecarlo
  - specs/tiny.yaml
  - --db
  - maps
  - --workers
  - '0'
  expect: 2
  fragment: '--db maps: is a folder'
- id: cli-montecarlo-db-unwritable
  category: cli
  args:
  - montecarlo
  - specs/tiny.yaml
  - --db
  - /proc/navstack.sqlite
  - --workers
  - '0'
  expect: 2
  fragment: cannot write in /proc
- id: cli-montecarlo-workers-negative
  category: cli
  args:
  - montecarlo
  - specs/tiny.yaml
  - --workers
  - '-1'
  expect: 2
  fragment: expected a number >= 0
- id: cli-montecarlo-workers-oversubscribe-huge
  category: cli
  args:
  - montecarlo
  - specs/tiny.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --workers
  - '100000'
  - --oversubscribe
  expect: 2
  fragment: at most 256 worker processes
- id: cli-montecarlo-dask-bogus
  category: cli
  args:
  - montecarlo
  - specs/tiny.yaml
  - --db
  - '{tmp}/r.sqlite'
  - --dask
  - udp://x
  expect: 2
  fragment: --dask expects 'local' or tcp://HOST:PORT
- id: cli-run-fault-unknown
  category: cli
  args:
  - run
  - maps/tiny.yaml
  - --no-plan
  - --fault
  - gremlins=1
  expect: 2
  fragment: gremlins
- id: cli-run-valid-timeout
  category: cli
  args:
  - run
  - maps/tiny.yaml
  - --no-plan
  - --duration
  - '0.3'
  - --out
  - '{tmp}/run'
  - --no-figures
  expect: 3
  fragment: timeout
- id: cli-check-ansi-filename
  category: cli
  args:
  - check
  - "maps/\e[31mevil.yaml"
  expect: 2
  fragment: \x1b[31mevil.yaml
  forbid: "\e"
