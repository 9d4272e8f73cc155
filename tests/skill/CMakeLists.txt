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
