# skill tests
# Motion profiles of the Type I motion skills: the Cartesian chi profile and its
# progress command, and the synchronized joint-space profile.
concerto_add_test(concerto_skill_trapezoidal_profile_test trapezoidal_profile_test.cpp)
concerto_add_test(concerto_skill_synchronized_joint_profile_test synchronized_joint_profile_test.cpp)
# The composition patterns on minimal feature-variable skills.
concerto_add_test(concerto_skill_composition_test composition_test.cpp)
# The skill library in the simple simulation (joints integrate the commanded velocity).
concerto_add_test(concerto_skill_cartesian_motion_test cartesian_motion_test.cpp)
concerto_add_test(concerto_skill_joint_motion_test joint_motion_test.cpp)
concerto_add_test(concerto_skill_guarded_motion_test guarded_motion_test.cpp)
concerto_add_test(concerto_skill_force_insertion_test force_insertion_test.cpp)
concerto_add_test(concerto_skill_nested_composition_test nested_composition_test.cpp)
target_link_libraries(concerto_skill_nested_composition_test PRIVATE concerto_allocation_counter)
concerto_add_test(concerto_skill_collision_avoidance_test collision_avoidance_test.cpp)
concerto_add_test(concerto_skill_coupled_motions_test coupled_motions_test.cpp)
# The skill guide's worked example (include/concerto/skill/README.md quotes keep_height.hpp)
# in a controller cycle.
concerto_add_test(concerto_skill_keep_height_test keep_height_test.cpp)
target_compile_definitions(concerto_skill_keep_height_test PRIVATE CONCERTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The skills' control point with a tool set: the TCP by default, the flange when configured.
concerto_add_test(concerto_skill_control_point_test control_point_test.cpp)
