# filled in by the expr work
