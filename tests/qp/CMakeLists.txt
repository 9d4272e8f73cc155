# QP solver tests
