# Compile-fail tests: each source must fail to compile with the named static_assert text
# (so a typo or an unrelated error cannot pass), and its twin must compile.
get_target_property(concerto_eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(concerto_check_flags -std=c++20 -I${PROJECT_SOURCE_DIR}/include -I${PROJECT_SOURCE_DIR}/board
    -I${PROJECT_SOURCE_DIR}/board/robots/include)
foreach(dir IN LISTS concerto_eigen_dirs)
  list(APPEND concerto_check_flags -isystem ${dir})
endforeach()

# concerto_compile_check(NAME SOURCE pass|fail [MESSAGE [ALSO]] [MAX_LINE n] [MAX_BYTES n]):
# MESSAGE in the first error, ALSO anywhere in the diagnostic, the first error within the
# diagnostic's first MAX_LINE lines, at most MAX_BYTES bytes in all (cmake/compile_check.cmake).
function(concerto_compile_check name source expect)
  cmake_parse_arguments(PARSE_ARGV 3 check "" "MAX_LINE;MAX_BYTES" "")
  set(extra)
  list(LENGTH check_UNPARSED_ARGUMENTS positional)
  if(positional GREATER 1)
    list(GET check_UNPARSED_ARGUMENTS 1 also)
    list(APPEND extra "-DALSO=${also}")
  endif()
  set(message "")
  if(positional GREATER 0)
    list(GET check_UNPARSED_ARGUMENTS 0 message)
  endif()
  foreach(bound IN ITEMS MAX_LINE MAX_BYTES)
    if(DEFINED check_${bound})
      list(APPEND extra "-D${bound}=${check_${bound}}")
    endif()
  endforeach()
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} "-DFLAGS=${concerto_check_flags}"
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/${source} -DEXPECT=${expect} "-DMESSAGE=${message}" ${extra}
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
# the skill, the slot and the robots through SkillInputIsProvided's arguments, within the
# diagnostic's first 10 lines.
set(concerto_wrench_rule "concerto: a skill reads an input slot that no robot of the controller provides")
concerto_compile_check(compile_fail.wrench_slot_missing wrench_slot_missing_fail.cpp fail "${concerto_wrench_rule}"
  "SkillInputIsProvided<concerto::skill::GuardedMotion<concerto::expr::JointGroup<0, 7>, 0>, concerto::expr::InputSlot<0, 3>, concerto::control::Robot<concerto::expr::JointGroup<0, 7>, -1> ?>" MAX_LINE 10 MAX_BYTES 20000)
concerto_compile_check(compile_fail.wrench_slot_missing_twin wrench_slot_provided_pass.cpp pass)
concerto_compile_check(compile_fail.wrench_slot_user_skill wrench_slot_user_skill_fail.cpp fail "${concerto_wrench_rule}"
  "SkillInputIsProvided<concerto::compile_check::PressWithSensor, concerto::expr::InputSlot<8, 6>, concerto::control::Robot<concerto::expr::JointGroup<0, 7>, 0> ?>" MAX_LINE 10 MAX_BYTES 20000)
concerto_compile_check(compile_fail.wrench_slot_activation wrench_slot_activation_fail.cpp fail "${concerto_wrench_rule}"
  "concerto::expr::InputSlot<6, 3>" MAX_LINE 10 MAX_BYTES 20000)
concerto_compile_check(compile_fail.wrench_slot_user_skill_twin wrench_slot_user_skill_pass.cpp pass)
concerto_compile_check(compile_fail.node_without_operands node_without_operands_fail.cpp fail
                       "concerto: a skill, a constraint, a monitor and an expression node declare what they evaluate")

# The skill protocol (include/concerto/skill/README.md): a skill missing any member does not
# compile, the member's rule first (within the diagnostic's first 10 lines with GCC 12 and
# clang 14) and the skill named through SkillProtocol's argument. The machine and the
# controller check every skill, a composition's skills before the composition, ahead of
# anything else they instantiate (skill::ProtocolOfEach): a skill in a state, a master-slave's
# slave, a peer, a skill two compositions deep and a skill named only through a controller
# are all reported from the same few lines.
function(concerto_protocol_check member rule)
  string(REPLACE "_" ";" words "${member}")
  set(skill "SkillWithout")
  foreach(word IN LISTS words)
    string(SUBSTRING "${word}" 0 1 first)
    string(TOUPPER "${first}" first)
    string(SUBSTRING "${word}" 1 -1 rest)
    string(APPEND skill "${first}${rest}")
  endforeach()
  concerto_compile_check(compile_fail.skill_without_${member} skill_without_${member}_fail.cpp fail
                         "concerto: ${rule}" "SkillProtocol<(concerto::compile_check::)?${skill}>"
                         MAX_LINE 10 MAX_BYTES 20000)
endfunction()
concerto_protocol_check(type "a skill declares static constexpr skill::SkillType kType")
concerto_protocol_check(rows "a skill declares static constexpr int kRows")
concerto_protocol_check(operands "a skill declares what it evaluates, using Operands")
concerto_protocol_check(weights "a skill has a member skill::SkillWeights weights")
concerto_protocol_check(task_rows "a skill has template .* bool write_task_rows")
concerto_protocol_check(progress_rows "a skill has template .* bool write_progress_rows")
concerto_protocol_check(activate "a skill has template <class Context> void activate")
concerto_protocol_check(step "a skill has template <class Context> void step")
concerto_protocol_check(progress "a skill has double progress.. const")
concerto_protocol_check(progress_rate "a skill has double progress_rate.. const")
concerto_protocol_check(nominal_progress_rate "a skill has double nominal_progress_rate.. const")
# A Type I slave of a master-slave composition in a state.
concerto_protocol_check(progress_tracking "a Type I skill has template .* bool write_progress_tracking")
concerto_compile_check(compile_fail.skill_in_peers_without_progress_tracking skill_in_peers_without_progress_tracking_fail.cpp fail
  "concerto: a Type I skill has template .* bool write_progress_tracking"
  "SkillProtocol<(concerto::compile_check::)?PeerWithoutProgressTracking>" MAX_LINE 10 MAX_BYTES 20000)
concerto_compile_check(compile_fail.skill_in_nested_composition_without_step skill_in_nested_composition_without_step_fail.cpp fail
  "concerto: a skill has template <class Context> void step"
  "SkillProtocol<(concerto::compile_check::)?SlaveWithoutStep>" MAX_LINE 10 MAX_BYTES 20000)
concerto_compile_check(compile_fail.skill_in_controller_without_weights skill_in_controller_without_weights_fail.cpp fail
  "concerto: a skill has a member skill::SkillWeights weights"
  "SkillProtocol<(concerto::compile_check::)?SkillWithoutWeights>" MAX_LINE 10 MAX_BYTES 20000)
concerto_compile_check(compile_fail.complete_skill_twin complete_skill_pass.cpp pass)

# A controller's configuration (control/configuration_rules.hpp): robots on distinct joint
# groups of the space, wrench slots inside the inputs and disjoint, every skill's groups in
# the space. Each with one cycle instantiated: the rule first, the robots or the skill and
# group named, and a short diagnostic (a stray feature group printed 131 KB before).
concerto_compile_check(compile_fail.wrench_slots_overlap wrench_slots_overlap_fail.cpp fail
  "concerto: two robots' wrench slots overlap"
  "WrenchSlotsAreDisjoint<concerto::control::Robot<concerto::expr::JointGroup<0, 7>, 0>, concerto::control::Robot<concerto::expr::JointGroup<1, 7>, 3> ?>"
  MAX_LINE 10 MAX_BYTES 20000)
concerto_compile_check(compile_fail.wrench_slot_beyond_inputs wrench_slot_beyond_inputs_fail.cpp fail
  "concerto: a robot's wrench slot .* lies outside the context's inputs"
  "WrenchSlotFitsInputs<16, concerto::control::Robot<concerto::expr::JointGroup<1, 7>, 12> ?>"
  MAX_LINE 10 MAX_BYTES 20000)
set(concerto_group_rule "concerto: a skill's variable group .* is not in the controller's variable space")
concerto_compile_check(compile_fail.feature_group_outside_space feature_group_outside_space_fail.cpp fail
  "${concerto_group_rule}"
  "SkillGroupIsInSpace<concerto::skill::JointMotion<concerto::expr::JointGroup<0, 7>, concerto::expr::FeatureGroup<5, 1> ?>, concerto::expr::FeatureGroup<5, 1>, "
  MAX_LINE 10 MAX_BYTES 20000)
concerto_compile_check(compile_fail.joint_group_outside_space joint_group_outside_space_fail.cpp fail
  "${concerto_group_rule}"
  "SkillGroupIsInSpace<concerto::skill::Hold<concerto::expr::JointGroup<3, 6> ?>, concerto::expr::JointGroup<3, 6>, "
  MAX_LINE 10 MAX_BYTES 20000)
concerto_compile_check(compile_fail.robot_outside_space robot_outside_space_fail.cpp fail
  "concerto: a robot's joint group is not in the controller's variable space"
  "RobotGroupIsInSpace<concerto::control::Robot<concerto::expr::JointGroup<3, 6>(, -1)? ?>, "
  MAX_LINE 10 MAX_BYTES 20000)
concerto_compile_check(compile_fail.two_robots_one_group two_robots_one_group_fail.cpp fail
  "concerto: two robots of a controller drive one joint group"
  "RobotsDriveDistinctGroups<concerto::control::Robot<concerto::expr::JointGroup<0, 7>(, -1)? ?>, concerto::control::Robot<concerto::expr::JointGroup<0, 7>(, -1)? ?> ?>"
  MAX_LINE 10 MAX_BYTES 20000)
concerto_compile_check(compile_fail.cell_configuration_twin cell_configuration_pass.cpp pass)

# Who writes a robot's data (control/controlled_robot.hpp): the controller alone its command
# and its own state, through const accessors, so writing either from outside is an error on
# that very statement (the compilers' own words for writing through a const reference: GCC 12
# "assignment of read-only location", clang 14 "cannot assign to return value because function
# 'operator[]' returns a const value"); the twin writes the configuration and the inputs and
# reads both.
set(concerto_const_write "(assignment of read-only location|cannot assign to return value because function 'operator\\[\\]' returns a const value)")
concerto_compile_check(compile_fail.robot_command_write robot_command_write_fail.cpp fail "${concerto_const_write}"
  "robot_output<1>\\(\\)\\.command\\.position\\[3\\] = 0\\.5;" MAX_LINE 3 MAX_BYTES 20000)
concerto_compile_check(compile_fail.robot_q_cmd_write robot_q_cmd_write_fail.cpp fail "${concerto_const_write}"
  "robot_control_state<0>\\(\\)\\.q_cmd\\[2\\] = 0\\.5;" MAX_LINE 3 MAX_BYTES 20000)
concerto_compile_check(compile_fail.robot_output_read_twin robot_output_read_pass.cpp pass)
