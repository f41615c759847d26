# One table per program: every flag of its --help, split into the numeric ones and the
# others. tests/cli/check_flags.cmake runs the program with each numeric flag set to every
# value of CLI_BAD_VALUES (and the entry's own extras) and requires exit status 2 and one
# line on stderr that names the flag and its range, with nothing written. A flag in --help
# that neither list names fails the test: a new flag goes into one of them.
#
# <program>_NUMERIC entries: "--flag[|word...]", words:
#   signed   -1 is in the flag's range (not tried)
#   int      an integer flag: 1.5 is tried too
#   norange  the message names the flag but not a range (KEY=VALUE flags)
#   anything else: one more value to try (a list with a bad entry, "KEY=nan", ...)
# <program>_OTHER: the flags that take no number (text, files, choices, switches).
# <program>_ARGS: given before the flag (required options); "@THETA@" is the shipped θ0.

set(CLI_BAD_VALUES nan inf -inf -1 1e308 "" abc)

set(train_ARGS --out out)
set(train_NUMERIC
  "--generations|int" "--max-rollouts|int" "--guard-every|int" "--guard-shrink" "--workers|int" "--seed|int" "--episode-steps|int" "--warmup" "--sigma0"
  "--population|int" "--bound" "--com-height" "--density" "--min-tasks|int" "--grow-every|int"
  "--validate-every|int" "--replay-generation|int"
  "--validation-tasks|0.1,0,nan|0.1,inf,0|1e308,0,0|0.1,0,0.9"
  "--replay-task|0.1,nan,0|-inf,0,0|0,1e308,0|0.1,0")
set(train_OTHER --help --out --resume --config --paper --rom --sigma-normalized --theta0 --quiet --no-compare --check
  --replay --fitness --optimizer)

set(warmup_study_NUMERIC "--workers|int" "--warmups|1,nan|1,inf|1,700|1,,2")
set(warmup_study_OTHER --help --config --theta0)

set(landscape_study_NUMERIC "--directions|int" "--seed|int" "--workers|int" "--scales|1e-3,nan|1e-3,inf|0|1e-3,,2|20")
set(landscape_study_OTHER --help --config --theta --out --terms)

set(selection_signal_ARGS data/training/paper_experiment)
set(selection_signal_NUMERIC "--from|int" "--to|int")
set(selection_signal_OTHER --help --out)

set(evaluate_ARGS --theta @THETA@ --out out)
set(evaluate_NUMERIC
  "--workers|int" "--duration" "--settle" "--max-cells|int" "--progress-every|int"
  "--stride-tol" "--turning-tol" "--turning-floor"
  "--stride-values|signed|0.1,nan|0.1,1e308|0.1,,0.2" "--turning-values|signed|0,inf|-inf"
  "--incline-values|0,nan|0,0.9" "--replay-cell|0.1,nan,0|0.1,0,inf|1e308,0,0|0.1,0")
set(evaluate_OTHER --help --theta --against --grid --plane --out --name-a --name-b --replay --simulator)

set(walk_NUMERIC "--stride|signed" "--turn|signed" "--incline" "--yaw-offset|signed" "--height" "--duration" "--delay")
set(walk_OTHER --help --theta --log --steps --quiet --simulator --replay)

set(walk_lab_NUMERIC ${walk_NUMERIC}
  "--set|norange|wsoft=nan|depth=inf|plan_pos=-inf|wforce=1e308|plan_maxeval=1.5|plan_maxeval=1e308|unload=2|apex="
  "--gain|norange|rom=1,2,3,4,5,6,7,8,nan|rom=1,2,3,4,5,6,7,8,inf|rom=1,2,3,4,5,6,7,8,-1|rom=1,2,3,4,5,6,7,8,1e308"
  "--trace" "--sim-step" "--spring-implicitness" "--native-accuracy" "--contact-stiffness" "--contact-damping"
  "--friction-transition"
  "--mujoco|norange|step=nan|rod_tc=inf|contact_d0=-1|iterations=1e308|cone=1.5|radius=|bogus=1")
set(walk_lab_OTHER ${walk_OTHER} --planner-state-from-sim --trace-plan --trace-feet --trace-qp --sim-integrator
  --sim-urdf --kinematics)

set(stand_NUMERIC "--time" "--incline" "--dt" "--rate" "--vt")
set(stand_OTHER --help --csv --law --fixed-spring)

set(replay_NUMERIC "--stride|signed" "--turn|signed" "--incline" "--height" "--duration" "--fps")
set(replay_OTHER --help --theta --out)

set(turned_pelvis_NUMERIC "--offset|signed" "--stride" "--duration" "--settle")
set(turned_pelvis_OTHER --help --theta --csv)

set(plan_once_NUMERIC
  "--state|signed|0,0,nan,0,0,0|0,0,0.8,inf,0,0|0,0,0.8,0,0,1e308" "--phase" "--stride|signed" "--turn|signed"
  "--incline" "--duration" "--height" "--n-step|int" "--knots|int" "--repeat|int")
set(plan_once_OTHER --help --theta --stance --fixed-spring)

set(cmaes_example_NUMERIC
  "--dim|int" "--seed|int" "--threads|int" "--sigma0" "--lambda|int" "--ftarget|signed" "--maxfevals|int"
  "--box|signed|0,nan|-inf,1|0,1e308" "--every|int")
set(cmaes_example_OTHER --help --function --normalize --ipop --checkpoint --resume)
