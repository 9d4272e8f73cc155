# filled in by the kinematics work
