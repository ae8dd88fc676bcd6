# Tests of the fgc module are added here.
