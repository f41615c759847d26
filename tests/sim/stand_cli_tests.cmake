# The stand binary's command line: bad input is one clear message and exit status 2,
# before anything is simulated. Included from examples/stand/CMakeLists.txt.
if(TARGET stand)
  romrl_add_cli_tests(stand sim
      "dt_not_divisor|--dt|3e-4|must divide"
      "dt_too_large|--dt|0.005|dt"
      "steep|--incline|0.75|incline")
endif()
