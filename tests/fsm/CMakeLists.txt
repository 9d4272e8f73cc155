# State machines: sequencing, couplings across regions, row identities.
concerto_add_test(concerto_fsm_state_machine_test state_machine_test.cpp)
