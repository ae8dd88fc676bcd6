# Tests of the vision module are added here.
