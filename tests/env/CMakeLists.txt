romrl_add_test(test_walk SOURCES walk_test.cpp LIBS romrl::sim romrl_alloc_counter LABELS walk TIMEOUT 600)
romrl_add_test(test_two_simulators SOURCES two_simulators_test.cpp LIBS romrl::sim LABELS walk sim TIMEOUT 600)
romrl_add_test(test_episode SOURCES episode_test.cpp LIBS romrl_alloc_counter LABELS walk core)
# The driver's detection refuses an observer whose event member has the wrong signature,
# with a sentence (a static_assert) rather than a silent skip.
add_test(NAME episode_rejects_a_malformed_observer
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
                 "-I$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,;-I>"
                 ${CMAKE_CURRENT_SOURCE_DIR}/episode_bad_observer.cpp
         COMMAND_EXPAND_LISTS)
set_tests_properties(episode_rejects_a_malformed_observer PROPERTIES
                     PASS_REGULAR_EXPRESSION "onStep must be callable as onStep\\(const Env&, const StepResult&\\)"
                     LABELS "walk;core")
