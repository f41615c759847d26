# The walk_lab tool's command line (tools/walk_lab): its developer flags fail with a clear
# message and exit status 2 before anything is simulated. Included from
# tools/walk_lab/CMakeLists.txt.
if(TARGET walk_lab)
  romrl_add_cli_tests(walk_lab walk
      "unknown_key|--set|nosuchkey=1|unknown key"
      "set_not_number|--set|wsoft=abc|not a finite number"
      "gain_short|--gain|rom=1,2,3|9 comma-separated"
      "step_not_divisor|--sim-step|3e-4|must divide"
      "bad_integrator|--sim-integrator|rk2|sim-integrator"
      "missing_theta|--theta|${PROJECT_SOURCE_DIR}/tests/train/data/no_such_file.csv|cannot open")
endif()
