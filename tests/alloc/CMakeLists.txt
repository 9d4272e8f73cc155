# filled in by the alloc work
