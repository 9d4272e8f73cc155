# filled in by the compile_fail work
