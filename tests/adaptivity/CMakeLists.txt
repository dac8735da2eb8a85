# Refinement and coarsening never corrupt the state: one test per rule (a defect each would
# reintroduce), and the randomised invariant test (AdaptivityInvariants.*, `ctest -R Invariant`).
adaptsph_test(adaptivity_rule_tests SOURCES test_adaptivity_rules.cpp)
add_dependencies(adaptivity_rule_tests adaptsph_kernels adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output adaptsph_solid adaptsph_adaptivity)
adaptsph_test(adaptivity_invariant_tests SOURCES test_adaptivity_invariants.cpp)
add_dependencies(adaptivity_invariant_tests adaptsph_kernels adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output adaptsph_solid adaptsph_adaptivity adaptsph_contact)
