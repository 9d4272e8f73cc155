# Compile-fail tests: each source must fail to compile with the named static_assert text
# (so a typo or an unrelated error cannot pass), and its twin must compile.
get_target_property(concerto_eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(concerto_check_flags -std=c++20 -I${PROJECT_SOURCE_DIR}/include -I${PROJECT_SOURCE_DIR}/board
    -I${PROJECT_SOURCE_DIR}/board/robots/include)
foreach(dir IN LISTS concerto_eigen_dirs)
  list(APPEND concerto_check_flags -isystem ${dir})
endforeach()

# concerto_compile_check(NAME SOURCE pass|fail [MESSAGE [ALSO]]): MESSAGE in the first error,
# ALSO anywhere in the diagnostic (cmake/compile_check.cmake).
function(concerto_compile_check name source expect)
  set(extra)
  if(ARGC GREATER 4)
    set(extra "-DALSO=${ARGV4}")
  endif()
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} "-DFLAGS=${concerto_check_flags}"
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/${source} -DEXPECT=${expect} "-DMESSAGE=${ARGV3}" ${extra}
                   -P ${PROJECT_SOURCE_DIR}/cmake/compile_check.cmake)
  set_tests_properties(${name} PROPERTIES LABELS compile_check)
endfunction()

concerto_compile_check(compile_fail.frame_plus_scalar frame_plus_scalar_fail.cpp fail
                       "concerto: operator\\+ adds two scalars or two vectors of one size")
concerto_compile_check(compile_fail.frame_plus_scalar_twin frame_origins_sum_pass.cpp pass)
concerto_compile_check(compile_fail.rotation_minus_rotation rotation_minus_rotation_fail.cpp fail
                       "concerto: operator- subtracts two scalars or two vectors of one size")
concerto_compile_check(compile_fail.rotation_minus_rotation_twin rotation_difference_pass.cpp pass)
concerto_compile_check(compile_fail.frame_times_scalar frame_times_scalar_fail.cpp fail
                       "concerto: operator\\* takes a scalar and a scalar or vector")
concerto_compile_check(compile_fail.frame_times_scalar_twin frame_times_point_pass.cpp pass)
concerto_compile_check(compile_fail.joint_of_feature_group joint_of_feature_group_fail.cpp fail
                       "concerto: joint\\(\\) reads a JointGroup")
concerto_compile_check(compile_fail.joint_of_feature_group_twin feature_of_feature_group_pass.cpp pass)
concerto_compile_check(compile_fail.group_outside_space group_outside_space_fail.cpp fail
                       "concerto: the group is not in this context's variable space")
concerto_compile_check(compile_fail.group_outside_space_twin group_inside_space_pass.cpp pass)

# The composition patterns' type rules (DESIGN.md section 1).
concerto_compile_check(compile_fail.master_slave_type_iii_master master_slave_type_iii_master_fail.cpp fail
                       "concerto: master_slave needs a master of Type I or II")
concerto_compile_check(compile_fail.master_slave_type_ii_slave master_slave_type_ii_slave_fail.cpp fail
                       "concerto: master_slave needs a slave of Type I")
concerto_compile_check(compile_fail.master_slave_twin master_slave_pass.cpp pass)
concerto_compile_check(compile_fail.peers_type_ii peers_type_ii_fail.cpp fail
                       "concerto: peers couples two skills of Type I")
concerto_compile_check(compile_fail.peers_twin peers_pass.cpp pass)
concerto_compile_check(compile_fail.weight_scaling_reactive_not_iii weight_scaling_reactive_not_iii_fail.cpp fail
                       "concerto: weight_scaling scales a Type III skill")
concerto_compile_check(compile_fail.weight_scaling_primary_iii weight_scaling_primary_iii_fail.cpp fail
                       "concerto: weight_scaling needs a first skill of Type I or II")
concerto_compile_check(compile_fail.weight_scaling_twin weight_scaling_pass.cpp pass)

# The state machines' rules: transitions and couplings name existing states, the QP holds
# the machine's rows.
concerto_compile_check(compile_fail.fsm_transition_to_missing_state fsm_transition_to_missing_state_fail.cpp fail
                       "concerto: a transition enters a state that is not in its region")
concerto_compile_check(compile_fail.fsm_transition_to_missing_state_twin fsm_transition_to_existing_state_pass.cpp pass)
concerto_compile_check(compile_fail.fsm_coupling_missing_state fsm_coupling_missing_state_fail.cpp fail
                       "concerto: a coupling names a region or a state that does not exist")
concerto_compile_check(compile_fail.fsm_coupling_missing_state_twin fsm_coupling_existing_state_pass.cpp pass)
concerto_compile_check(compile_fail.fsm_capacity_too_small fsm_capacity_too_small_fail.cpp fail
                       "concerto: the QP capacity is too small for the state machine")
concerto_compile_check(compile_fail.fsm_capacity_sufficient fsm_capacity_sufficient_pass.cpp pass)

# A skill reads only inputs a robot of the controller provides (a force sensor cannot be
# silently absent), found from its expressions' input leaves through the declared Operands,
# so a user's own skill and a composition's activation are covered too. The diagnostic names
# the skill, the slot and the robots through SkillInputIsProvided's arguments.
set(concerto_wrench_rule "concerto: a skill reads an input slot that no robot of the controller provides")
concerto_compile_check(compile_fail.wrench_slot_missing wrench_slot_missing_fail.cpp fail "${concerto_wrench_rule}"
  "SkillInputIsProvided<concerto::skill::GuardedMotion<concerto::expr::JointGroup<0, 7>, 0>, concerto::expr::InputSlot<0, 3>, concerto::control::Robot<concerto::expr::JointGroup<0, 7>, -1> ?>")
concerto_compile_check(compile_fail.wrench_slot_missing_twin wrench_slot_provided_pass.cpp pass)
concerto_compile_check(compile_fail.wrench_slot_user_skill wrench_slot_user_skill_fail.cpp fail "${concerto_wrench_rule}"
  "SkillInputIsProvided<concerto::compile_check::PressWithSensor, concerto::expr::InputSlot<8, 6>, concerto::control::Robot<concerto::expr::JointGroup<0, 7>, 0> ?>")
concerto_compile_check(compile_fail.wrench_slot_activation wrench_slot_activation_fail.cpp fail "${concerto_wrench_rule}"
  "concerto::expr::InputSlot<6, 3>")
concerto_compile_check(compile_fail.wrench_slot_user_skill_twin wrench_slot_user_skill_pass.cpp pass)
concerto_compile_check(compile_fail.skill_without_operands skill_without_operands_fail.cpp fail
                       "concerto: a state's skill declares what it evaluates")
concerto_compile_check(compile_fail.node_without_operands node_without_operands_fail.cpp fail
                       "concerto: a skill, a constraint, a monitor and an expression node declare what they evaluate")
