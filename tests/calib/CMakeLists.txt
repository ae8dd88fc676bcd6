# Tests of the calib module are added here.
